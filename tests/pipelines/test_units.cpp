// The unit table: conversions are exact definitions (1 in = 0.0254 m,
// 1 psi = 6894.757293168 Pa), a unit of the wrong quantity is refused.
#include <gtest/gtest.h>

#include "pipelines/config/units.hpp"

using namespace granfem::config;

// Relative 1e-15: a product of two doubles is exact to half an ulp (1.1e-16);
// a few roundings stay far below 1e-15.
constexpr double rel = 1e-15;

TEST(Units, PaperValuesConvertToSI) {
  EXPECT_NEAR(*parse_quantity("12 in", Quantity::length), 0.3048, 0.3048 * rel);
  EXPECT_NEAR(*parse_quantity("1.7 in", Quantity::length), 0.04318, 0.04318 * rel);
  EXPECT_NEAR(*parse_quantity("0.7 in/s", Quantity::velocity), 0.01778, 0.01778 * rel);
  EXPECT_NEAR(*parse_quantity("210 GPa", Quantity::stress), 210e9, 210e9 * rel);
  EXPECT_NEAR(*parse_quantity("7850 kg/m^3", Quantity::density), 7850, 7850 * rel);
  // 0.07 in^2 = 4.516e-5 m^2 (docs/ARCHITECTURE.md reference numbers, 4 digits there).
  EXPECT_NEAR(*parse_quantity("0.07 in^2", Quantity::area), 0.07 * 0.0254 * 0.0254, 4.5e-5 * rel);
  EXPECT_NEAR(*parse_quantity("5 s", Quantity::time), 5.0, 5 * rel);
  EXPECT_NEAR(*parse_quantity("1 ms", Quantity::time), 1e-3, 1e-3 * rel);
  EXPECT_NEAR(*parse_quantity("1 psi", Quantity::stress), 6894.757293168361, 6894.76 * rel);
}

TEST(Units, WrongQuantityOrGarbageIsRefused) {
  EXPECT_FALSE(parse_quantity("12 s", Quantity::length));
  EXPECT_FALSE(parse_quantity("12", Quantity::length));  // a string needs a unit
  EXPECT_FALSE(parse_quantity("in", Quantity::length));
  EXPECT_FALSE(parse_quantity("12 inches", Quantity::length));
  EXPECT_FALSE(parse_quantity("nan m", Quantity::length));
  EXPECT_TRUE(parse_quantity(" 12 in ", Quantity::length));  // spaces around are fine
}

TEST(Units, DisplayUnitsPickPsiAndInches) {
  EXPECT_EQ(display_unit(DisplayUnits::inch, Quantity::stress).symbol, "psi");
  EXPECT_EQ(display_unit(DisplayUnits::si, Quantity::stress).symbol, "Pa");
  EXPECT_NEAR(display_unit(DisplayUnits::inch, Quantity::length).per_si, 1 / 0.0254, 1e-12);
}
