# One GoogleTest executable per test file, so that one suite's compile error
# never hides another's results. Folders by kind of test (docs/CONVENTIONS.md, Tests).
find_package(GTest REQUIRED)
include(GoogleTest)

function(granfem_add_test_folder folder libs)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    set(target test_${folder}_${name})
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE ${libs} GTest::gtest GTest::gtest_main)
    # Tests are no layer: their helpers are named from the root ("tests/...").
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(${target} PRIVATE
      GRANFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GRANFEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
      GRANFEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120
      PROPERTIES ENVIRONMENT "DISPLAY=" LABELS ${folder})
  endforeach()
endfunction()

granfem_add_test_folder(unit granfem_solver)
granfem_add_test_folder(verification granfem_solver)
granfem_add_test_folder(regression granfem_pipelines)
granfem_add_test_folder(render granfem_render)
granfem_add_test_folder(pipelines granfem_pipelines)
add_subdirectory(layers)
add_subdirectory(fuzz)
