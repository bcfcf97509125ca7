// A number in a printf format ("%.3e") for a message: the stability and
// settings errors name their figures this way.
#pragma once
#include <cstdio>
#include <string>

namespace granfem {

inline std::string format_printf(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace granfem
