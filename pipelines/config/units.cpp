// The unit table (see units.hpp). Factors are exact definitions: 1 in =
// 0.0254 m (international inch, 1959); 1 psi = 1 lbf/in^2 = 6894.757293168 Pa
// (NIST SP 811, appendix B.8); 1 lbf = 4.4482216152605 N.
#include "pipelines/config/units.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace granfem::config {
namespace {

struct UnitRow {
  Quantity q;
  const char* symbol;
  Real to_si;  // SI value = given value * to_si
};

constexpr Real inch = 0.0254;            // [m]
constexpr Real psi = 6894.757293168361;  // [Pa]
constexpr Real lbf = 4.4482216152605;    // [N]

// The only list of unit symbols (one row per accepted spelling).
constexpr UnitRow unit_table[] = {
    {Quantity::length, "m", 1},
    {Quantity::length, "mm", 1e-3},
    {Quantity::length, "um", 1e-6},
    {Quantity::length, "cm", 1e-2},
    {Quantity::length, "in", inch},
    {Quantity::area, "m^2", 1},
    {Quantity::area, "mm^2", 1e-6},
    {Quantity::area, "cm^2", 1e-4},
    {Quantity::area, "in^2", inch* inch},
    {Quantity::velocity, "m/s", 1},
    {Quantity::velocity, "mm/s", 1e-3},
    {Quantity::velocity, "in/s", inch},
    {Quantity::stress, "Pa", 1},
    {Quantity::stress, "kPa", 1e3},
    {Quantity::stress, "MPa", 1e6},
    {Quantity::stress, "GPa", 1e9},
    {Quantity::stress, "psi", psi},
    {Quantity::stress, "ksi", 1e3 * psi},
    {Quantity::stress, "Msi", 1e6 * psi},
    {Quantity::density, "kg/m^3", 1},
    {Quantity::density, "g/cm^3", 1e3},
    {Quantity::density, "lbf*s^2/in^4", lbf / (inch * inch * inch * inch)},
    {Quantity::time, "s", 1},
    {Quantity::time, "ms", 1e-3},
    {Quantity::time, "us", 1e-6},
    {Quantity::time, "ns", 1e-9},
    {Quantity::frequency, "1/s", 1},
    {Quantity::frequency, "Hz", 1},
    {Quantity::force_per_length, "N/m", 1},
    {Quantity::force_per_length, "lbf/in", lbf / inch},
};

}  // namespace

std::string_view si_symbol(Quantity q) {
  switch (q) {
    case Quantity::none:
      return "-";
    case Quantity::length:
      return "m";
    case Quantity::area:
      return "m^2";
    case Quantity::velocity:
      return "m/s";
    case Quantity::stress:
      return "Pa";
    case Quantity::density:
      return "kg/m^3";
    case Quantity::time:
      return "s";
    case Quantity::frequency:
      return "1/s";
    case Quantity::force_per_length:
      return "N/m";
  }
  return "?";
}

std::string_view quantity_name(Quantity q) {
  switch (q) {
    case Quantity::none:
      return "dimensionless";
    case Quantity::length:
      return "length";
    case Quantity::area:
      return "area";
    case Quantity::velocity:
      return "velocity";
    case Quantity::stress:
      return "stress";
    case Quantity::density:
      return "density";
    case Quantity::time:
      return "time";
    case Quantity::frequency:
      return "frequency";
    case Quantity::force_per_length:
      return "force per length";
  }
  return "?";
}

std::vector<std::string> unit_symbols(Quantity q) {
  std::vector<std::string> out;
  for (const auto& r : unit_table)
    if (r.q == q) out.emplace_back(r.symbol);
  return out;
}

std::optional<Real> parse_quantity(std::string_view text, Quantity q) {
  // Number: strtod on a NUL-terminated copy (from_chars for double needs GCC 11+
  // and accepts no leading '+'; strtod is locale-dependent only in the decimal
  // point, and granfem never calls setlocale).
  const std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v)) return std::nullopt;
  std::string_view rest(end);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  while (!rest.empty() && rest.back() == ' ') rest.remove_suffix(1);
  if (rest.empty()) return q == Quantity::none ? std::optional<Real>(v) : std::nullopt;
  for (const auto& r : unit_table)
    if (r.q == q && rest == r.symbol) return v * r.to_si;
  return std::nullopt;
}

DisplayUnit display_unit(DisplayUnits d, Quantity q) {
  if (d == DisplayUnits::inch) {
    if (q == Quantity::stress) return {"psi", 1 / psi};
    if (q == Quantity::length) return {"in", 1 / inch};
    if (q == Quantity::velocity) return {"in/s", 1 / inch};
    if (q == Quantity::area) return {"in^2", 1 / (inch * inch)};
  }
  return {std::string(si_symbol(q)), 1};
}

}  // namespace granfem::config
