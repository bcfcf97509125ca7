// The unit table: physical values in a config are either a number in SI or a
// string "value unit" ("12 in", "0.7 in/s", "210 GPa", "7850 kg/m^3",
// "0.07 in^2", "5 s", "1 ms"). Conversion to SI happens once, here, at parsing
// (docs/ARCHITECTURE.md, Contracts: SI inside). Only units of the expected quantity are
// accepted, so "12 s" for a length is an error, not a silent 12 m.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem::config {

// The physical quantities a config value can be; `none` = dimensionless.
enum class Quantity { none, length, area, velocity, stress, density, time, frequency, force_per_length };

// The SI unit's symbol used in messages and the key table, e.g. "Pa", "m/s", "-".
std::string_view si_symbol(Quantity q);
// A one-line description: "length", "time", ...
std::string_view quantity_name(Quantity q);
// The unit symbols accepted for a quantity, in table order (for messages).
std::vector<std::string> unit_symbols(Quantity q);

// Parses "value unit" for quantity q. [in] text, e.g. "0.7 in/s". [out] the
// value in SI, or nullopt when the text is not a number followed by one of
// q's units (the caller names the JSON pointer in its error).
std::optional<Real> parse_quantity(std::string_view text, Quantity q);

// Display units (top-level "display_units"): which unit labels use.
enum class DisplayUnits { si, inch };
struct DisplayUnit {
  std::string symbol;  // e.g. "psi"
  Real per_si = 1;     // display value = SI value * per_si
};
// Stress in Pa or psi, length in m or in, velocity in m/s or in/s.
DisplayUnit display_unit(DisplayUnits d, Quantity q);

}  // namespace granfem::config
