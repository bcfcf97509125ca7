// The benchmark registry: each bench/*.cpp registers one subcommand of
// build/granfem-bench with GRANFEM_BENCH(name, function, help). A benchmark
// prints one JSON object per measurement on stdout (its figure of merit,
// docs/CONVENTIONS.md, Benchmarks) and, given --out DIR, writes its results file there.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace granfem::bench {

using BenchMain = std::function<int(const std::vector<std::string>& args)>;

struct BenchEntry {
  std::string name;
  BenchMain run;
  std::string help;
};

std::vector<BenchEntry>& registry();

struct Registrar {
  Registrar(std::string name, BenchMain run, std::string help) {
    registry().push_back({std::move(name), std::move(run), std::move(help)});
  }
};

}  // namespace granfem::bench

#define GRANFEM_BENCH_CAT2(a, b) a##b
#define GRANFEM_BENCH_CAT(a, b) GRANFEM_BENCH_CAT2(a, b)
#define GRANFEM_BENCH(name, fn, help) \
  static ::granfem::bench::Registrar GRANFEM_BENCH_CAT(granfem_bench_, __LINE__)(name, fn, help)
