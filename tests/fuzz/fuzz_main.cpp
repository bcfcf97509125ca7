// libFuzzer's entry for one target (clang -fsanitize=fuzzer; cmake/fuzz.cmake
// builds one executable per reader, GRANFEM_FUZZ_ENTRY naming its function in
// fuzz_entries.hpp). Refusals are normal outcomes; findings abort or crash.
#include "tests/fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)granfem::fuzz::GRANFEM_FUZZ_ENTRY(data, size);
  return 0;
}
