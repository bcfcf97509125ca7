# build/granfem-bench: every benchmark prints its figure of merit as JSON.
file(GLOB GRANFEM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(granfem-bench ${GRANFEM_BENCH_SOURCES})
target_link_libraries(granfem-bench PRIVATE granfem_pipelines granfem_solver granfem_render)
# Benchmarks are no layer: their helpers are named from the root ("bench/...").
target_include_directories(granfem-bench PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(granfem-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
