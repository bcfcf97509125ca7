# Fuzz build (make fuzz, in build-fuzz/): clang from Debian (clang-14; its
# libFuzzer runtime is in libclang-rt-14-dev, scripts/install_deps.sh).
# Every library is compiled with the fuzzer's coverage instrumentation
# (-fsanitize=fuzzer-no-link) and ASan + UBSan, so that a fault anywhere in
# granfem's code under an input is found, not only in the reader itself; the
# fuzz executables (tests/fuzz/CMakeLists.txt) add libFuzzer's main.
# UBSan aborts on the first report (-fno-sanitize-recover), as in
# cmake/sanitize.cmake. -O1 -g: readable stacks, a quick compile.
option(GRANFEM_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(GRANFEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRANFEM_FUZZ needs clang (make fuzz configures with clang++-14)")
  endif()
  set(GRANFEM_FUZZ_FLAGS
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${GRANFEM_FUZZ_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
endif()
