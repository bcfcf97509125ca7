#include "solver/core/errors.hpp"

#include <sstream>

#include <cstdio>

namespace granfem {

std::string StabilityError::format(Step step, Real time, const std::string& what) {
  char head[96];
  std::snprintf(head, sizeof head, "step %lld, t = %.6e s: ", static_cast<long long>(step), time);
  return head + what;
}

std::string format_number(Real v, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace granfem
