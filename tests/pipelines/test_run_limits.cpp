// Values that are each well-formed but imply an impossible run are refused by
// validation (pipelines/config/run_limits.hpp), each just past its limit, and
// accepted just inside it: the limits are where the physics puts them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "pipelines/config/config_error.hpp"
#include "pipelines/config/run_config.hpp"
#include "pipelines/config/run_limits.hpp"
#include "solver/materials/linear_elastic.hpp"

using namespace granfem;
using namespace granfem::config;
using nlohmann::json;

namespace {

// The tiny test scene (4 steel grains of 0.07 in^2) with `overlay` merged in.
json tiny_with(const std::string& overlay) {
  std::ifstream in(std::string(GRANFEM_TEST_DATA_DIR) + "/pipelines/tiny.json");
  json base = json::parse(in);
  base.merge_patch(json::parse(overlay));
  return base;
}

// The ConfigError's message ("" if the config is accepted).
std::string error_of(const std::string& overlay) {
  try {
    read_run_config(tiny_with(overlay));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string with_number(const char* pattern, double v) {
  char buf[256];
  std::snprintf(buf, sizeof buf, pattern, v);
  return buf;
}

// The tiny scene's grain: 0.07 in^2, its equal-area diameter and the P-wave
// speed of its steel (plane strain), as the limits define them.
const double grain_area = 0.07 * 0.0254 * 0.0254;
const double diameter = std::sqrt(4 * grain_area / pi);
double steel_speed() {
  LinearElastic m;
  m.E = 210e9;
  m.nu = 0.294;
  m.rho = 7850;
  return dilatational_wave_speed(m, PlaneMode::plane_strain);
}

}  // namespace

TEST(RunLimits, EndTimeBeyondTheStepCounterIsRefused) {
  // Step bound: dt_safety (0.9) x d / c; the run's count t_end / dt must
  // stay <= 2^53. 1% either side of the limit decides.
  const double t_limit = max_run_steps * 0.9 * diameter / steel_speed();
  EXPECT_EQ(error_of(with_number(R"({"solver": {"t_end": %.17g}})", 0.99 * t_limit)), "");
  EXPECT_EQ(error_of(with_number(R"({"solver": {"t_end": %.17g}})", 1.01 * t_limit)).substr(0, 43),
            "config error: /solver/t_end = 1.04311e+10: ");
  EXPECT_EQ(error_of(R"({"solver": {"t_end": 1e30}})"),
            "config error: /solver/t_end = 1e+30: needs at least 8.7213e+35 steps (the step is at most 1.14662e-06 s); "
            "allowed: at most 9.0072e+15 steps (2^53, the step times' precision) [s]");
}

TEST(RunLimits, DtFixedSetsTheStepBound) {
  // dt_fixed = 1 s: 1e16 s is 1e16 steps > 2^53 = 9.007e15, 9e15 s is not.
  EXPECT_EQ(error_of(R"({"solver": {"dt_fixed": 1, "t_end": 9e15}})"), "");
  EXPECT_NE(error_of(R"({"solver": {"dt_fixed": 1, "t_end": 1e16}})"), "");
}

TEST(RunLimits, MaterialWithAStepBelowTheFloorIsRefused) {
  // d / c >= 1e-12 s, and c^2 ~ E: E at the floor is 210 GPa (d / (1e-12 s c_steel))^2.
  const double e_limit = 210e9 * std::pow(diameter / (min_material_step * steel_speed()), 2);
  EXPECT_EQ(error_of(with_number(R"({"materials": {"steel": {"E": %.17g}}})", 0.98 * e_limit)), "");
  EXPECT_NE(error_of(with_number(R"({"materials": {"steel": {"E": %.17g}}})", 1.02 * e_limit)), "");
  EXPECT_EQ(error_of(R"({"materials": {"steel": {"E": 1e300}}})"),
            "config error: /materials/steel/E = 1e+300: its stable step is below 5.83829e-151 s (element length <= "
            "0.00758294 m over the P-wave speed 1.29883e+148 m/s); allowed: a material whose step is >= 1e-12 s");
}

TEST(RunLimits, MaterialWithAnInfiniteWaveSpeedIsRefused) {
  // 2.8e11 Pa / 1e-300 kg/m^3 overflows: c = inf; the density is to blame.
  EXPECT_EQ(error_of(R"({"materials": {"steel": {"rho": 1e-300}}})"),
            "config error: /materials/steel/rho = 1e-300: the P-wave speed sqrt((lambda + 2 mu) / rho) is inf m/s, "
            "not a finite positive number (E = 2.1e+11 Pa, nu = 0.294, rho = 1e-300 kg/m^3)");
}

TEST(RunLimits, CellTooLongForTheGrainsIsRefused) {
  // 1e6 grain diameters = 7582.9 m.
  EXPECT_EQ(error_of(with_number(R"({"scene": {"cell": {"length": %.17g}}})", 0.99e6 * diameter)), "");
  EXPECT_EQ(error_of(with_number(R"({"scene": {"cell": {"length": %.17g}}})", 1.01e6 * diameter)).substr(0, 48),
            "config error: /scene/cell/length = 7658.77: must");
  EXPECT_EQ(error_of(R"({"scene": {"cell": {"length": 1e308}}})"),
            "config error: /scene/cell/length = 1e+308: must be <= 1e+06 grain diameters (7582.94 m; /scene/grain_area "
            "gives d = 0.00758294 m): beyond it the grains cannot be meshed at double precision [m]");
  EXPECT_EQ(error_of(R"({"scene": {"cell": {"gap": 1e308}}})").substr(0, 50),
            "config error: /scene/cell/gap = 1e+308: must be <=");
}

TEST(RunLimits, CellAreaBeyondTheGrainCountLimitIsRefused) {
  // A 1 m gap (132 d) and a length of 1e7 grain areas / 1 m = 451.6 m (6e4 d):
  // each extent is within 1e6 d, the area is what decides.
  const double l_limit = max_cell_grain_areas * grain_area / 1.0;
  EXPECT_EQ(error_of(with_number(R"({"scene": {"cell": {"gap": 1, "length": %.17g}}})", 0.99 * l_limit)), "");
  EXPECT_EQ(error_of(with_number(R"({"scene": {"cell": {"gap": 1, "length": %.17g}}})", 1.01 * l_limit)),
            "config error: /scene/cell/length = 456.128: the cell (length x /scene/cell/gap = 456.128 m^2) must be <= "
            "1e+07 grain areas (451.612 m^2) [m]");
}

TEST(RunLimits, GrainAreaOutsideTheMeshableRangeIsRefused) {
  EXPECT_EQ(error_of(R"({"scene": {"grain_area": 1e-300}})"),
            "config error: /scene/grain_area = 1e-300: must be in [1e-18, 1e+06] [m^2]");
  EXPECT_EQ(error_of(R"({"scene": {"grain_area": 1e7}})"),
            "config error: /scene/grain_area = 1e+07: must be in [1e-18, 1e+06] [m^2]");
}

TEST(RunLimits, ElementSizeBelowAHundredthOfTheGrainIsRefused) {
  // d / 100 = 7.583e-5 m.
  EXPECT_EQ(error_of(with_number(R"({"scene": {"grains": [{"shape": "rectangle", "element_size": %.17g}]}})",
                                 1.01 * diameter / 100)),
            "");
  EXPECT_EQ(error_of(R"({"scene": {"grains": [{"shape": "rectangle", "element_size": 1e-7}]}})"),
            "config error: /scene/grains/0/element_size = 1e-07: must be 0 (automatic) or >= 7.58294e-05 (the grain's "
            "equal-area diameter / 100) [m]");
  EXPECT_EQ(error_of(R"({"scene": {"cell": {"bottom": {"kind": "deformable", "element_size": 1e-12}}}})").substr(0, 62),
            "config error: /scene/cell/bottom/element_size = 1e-12: must be");
}
