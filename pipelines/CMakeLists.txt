# granfem_pipelines: configs (JSON), the plan, the run, outputs, report.json,
# caching, nightly; and the CLI build/granfem (pipelines/main.cpp).
# nlohmann-json and CLI11 are used here and nowhere below (docs/ARCHITECTURE.md, Layers).
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG QUIET)   # header-only; Debian ships CLI/CLI.hpp

file(GLOB_RECURSE GRANFEM_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER GRANFEM_PIPELINE_SOURCES EXCLUDE REGEX ".*/pipelines/main\\.cpp$")
add_library(granfem_pipelines STATIC ${GRANFEM_PIPELINE_SOURCES})
granfem_layer_include_root(granfem_pipelines pipelines)
target_link_libraries(granfem_pipelines PUBLIC granfem_solver granfem_render nlohmann_json::nlohmann_json)
# The version enters the solver cache key: a new granfem re-solves.
target_compile_definitions(granfem_pipelines PUBLIC GRANFEM_VERSION="${PROJECT_VERSION}")

add_executable(granfem ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(granfem PRIVATE granfem_pipelines)
if(TARGET CLI11::CLI11)
  target_link_libraries(granfem PRIVATE CLI11::CLI11)
endif()
set_target_properties(granfem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# render/ exports GL entry points from every executable that links it (see
# render/CMakeLists.txt); ENABLE_EXPORTS keeps them visible in the CLI too.
set_target_properties(granfem PROPERTIES ENABLE_EXPORTS ON)
