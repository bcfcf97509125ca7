// Typed, always-on errors (deal.II AssertThrow, MFEM_VERIFY) and the
// compiled-out internal assertion GRANFEM_ASSERT (deal.II Assert, MFEM_ASSERT).
//
// A StabilityError names the step, the time, the entity (element, body, node)
// and the quantity, e.g.
//   "step 81234, t = 8.1e-03 s: element 517 (body 12) inverted, J = -3.2e-04".
#pragma once
#include <stdexcept>
#include <string>

#include "solver/core/types.hpp"

namespace granfem {

// A number for a message or a report note: `precision` significant digits,
// as an ostream prints it (4.516e-05, 0.0889).
std::string format_number(Real v, int precision = 4);

// Any granfem failure that is not a programming error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input that got past the pipeline's validation (e.g. a scene spec built in
// code): the scene cannot be built.
class SceneError : public Error {
 public:
  using Error::Error;
};

// The run became unstable or unphysical; the message says where and what.
class StabilityError : public Error {
 public:
  StabilityError(Step step, Real time, std::string what) : Error(format(step, time, what)), step_(step), time_(time) {}
  Step step() const { return step_; }
  Real time() const { return time_; }

 private:
  static std::string format(Step step, Real time, const std::string& what);
  Step step_;
  Real time_;
};

}  // namespace granfem

#ifdef NDEBUG
#define GRANFEM_ASSERT(cond, msg) ((void)0)
#else
#define GRANFEM_ASSERT(cond, msg)                                                                           \
  do {                                                                                                      \
    if (!(cond)) throw ::granfem::Error(std::string("internal assertion failed: ") + #cond + ": " + (msg)); \
  } while (0)
#endif
