# Fuzzing (tests/fuzz/README.md): one entry per reader (fuzz_entries.hpp),
# linked into the regression test in every build, and with GRANFEM_FUZZ
# (make fuzz, clang, build-fuzz/) into one libFuzzer executable per reader.
# VTK's data objects for the frame entry (the renderer's frame checks);
# MPI's C component first, as in render/CMakeLists.txt (Debian's VTK 9.1).
find_package(MPI COMPONENTS C)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel)

add_library(granfem_fuzz_entries STATIC
  fuzz_support.cpp run_setup.cpp config_entry.cpp frame_entry.cpp checkpoint_entry.cpp outline_entry.cpp)
target_include_directories(granfem_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(granfem_fuzz_entries PUBLIC granfem_pipelines PRIVATE VTK::CommonCore VTK::CommonDataModel)
target_compile_definitions(granfem_fuzz_entries PRIVATE GRANFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(test_fuzz_regressions test_fuzz_regressions.cpp)
target_link_libraries(test_fuzz_regressions PRIVATE granfem_fuzz_entries GTest::gtest GTest::gtest_main)
target_compile_definitions(test_fuzz_regressions PRIVATE GRANFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_regressions DISCOVERY_TIMEOUT 120 PROPERTIES ENVIRONMENT "DISPLAY=" LABELS fuzz)

if(GRANFEM_FUZZ)
  foreach(target config frame checkpoint outline)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_link_libraries(fuzz_${target} PRIVATE granfem_fuzz_entries)
    target_compile_definitions(fuzz_${target} PRIVATE GRANFEM_FUZZ_ENTRY=${target}_input)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
endif()
