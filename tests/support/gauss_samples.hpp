// Gaussian samples from a fixed seed for statistics tests: Box-Muller on the
// 64-bit Mersenne twister, whose sequence the C++ standard fixes, so the same
// numbers on every machine.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

namespace granfem::test_support {

struct Gauss {
  std::mt19937_64 rng;
  explicit Gauss(std::uint64_t seed) : rng(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
};

}  // namespace granfem::test_support
