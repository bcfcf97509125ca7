# Sanitizer build (make test-sanitize, in build-sanitize/): AddressSanitizer
# (out-of-bounds, use-after-free, leaks through LeakSanitizer) and
# UndefinedBehaviorSanitizer on every target, tests included.
# -fno-sanitize-recover=undefined makes the first undefined behaviour abort
# the process, so the test that met it fails instead of printing a line that
# nobody reads. Floating-point division by zero is not in -fsanitize=undefined
# (GCC): IEEE infinities are legal values the run-limit checks look for.
# -O1 -g: ASan's recommended level (frames stay readable); NDEBUG as in the
# Release build, so that the code under test is the shipped code.
option(GRANFEM_SANITIZE "Build everything with ASan + UBSan" OFF)
if(GRANFEM_SANITIZE)
  set(GRANFEM_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${GRANFEM_SANITIZE_FLAGS})
  add_link_options(${GRANFEM_SANITIZE_FLAGS})
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
  set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -g -DNDEBUG")
endif()
