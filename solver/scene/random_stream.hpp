// Deterministic random numbers for scene building: the same seed gives the
// same scene with any standard library. std::mt19937_64's output sequence is
// fixed by the C++ standard ([rand.eng.mers], 10000th output 9981545732273789042),
// but the std distributions are implementation-defined, so the mappings from
// raw 64-bit words to numbers are written here.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>

#include "solver/core/types.hpp"

namespace granfem {

class RandomStream {
 public:
  // One independent stream per (seed, purpose): the seed is mixed with the
  // stream id by splitmix64 (Steele, Lea & Flood, OOPSLA 2014) so that e.g.
  // the velocity picks do not shift when the packing draws more numbers.
  RandomStream(std::uint64_t seed, std::uint64_t stream) : engine_(splitmix64(seed ^ splitmix64(stream))) {}

  std::uint64_t next() { return engine_(); }

  // Uniform in [0, 1): the top 53 bits as a double's mantissa.
  Real uniform01() { return static_cast<Real>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [a, b).
  Real uniform(Real a, Real b) { return a + (b - a) * uniform01(); }
  // Uniform integer in [0, n), n > 0, without modulo bias (rejection of the
  // incomplete last block of 2^64 mod n words).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t x;
    do {
      x = next();
    } while (x >= limit);
    return x % n;
  }
  // Standard normal by Box-Muller (one of the pair; the other is discarded so
  // that each call consumes exactly two words).
  Real normal() {
    const Real u1 = 1.0 - uniform01();  // (0, 1]: log is finite
    const Real u2 = uniform01();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * pi * u2);
  }

  static std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
  }

 private:
  std::mt19937_64 engine_;
};

// Stream ids of the scene builder.
enum RandomStreamId : std::uint64_t {
  stream_kinds = 1,       // which grain gets which kind
  stream_packing = 2,     // positions and orientations
  stream_velocities = 3,  // which grains move, and gaussian velocities
};

}  // namespace granfem
