// Every bad input gets its documented message (exact text, docs/CONVENTIONS.md, Configs; nlohmann
// unit-diagnostics): the JSON pointer, the value and what is allowed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipelines/config/config_document.hpp"
#include "pipelines/config/config_error.hpp"
#include "pipelines/config/run_config.hpp"

using namespace granfem::config;
using nlohmann::json;

namespace {

// The message of the ConfigError that reading `doc` throws ("" if none).
std::string error_of(const json& doc) {
  try {
    read_run_config(doc);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigErrors, UnknownKeyNamesPathAndAllowedKeys) {
  EXPECT_EQ(
      error_of(json::parse(R"({"solver": {"t_ned": 1}})")),
      "config error: /solver/t_ned = 1: unknown key (allowed: activity, bulk_viscosity, damping_alpha, dt_fixed, "
      "dt_safety, energy_alarm, energy_check_interval, fidelity, hourglass_coefficient, mass_scaling, mass_scaling_dt, t_end, "
      "threads)");
  EXPECT_EQ(error_of(json::parse(R"({"scnee": {}})")).substr(0, 47), "config error: /scnee = {}: unknown key (allowed");
}

TEST(ConfigErrors, MassScalingNeedsATargetAndOneForm) {
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"mass_scaling": {"kind": "selective"}}})")),
            "config error: /solver/mass_scaling/dt_target = 0: must be > 0 [s] when /solver/mass_scaling/kind is "
            "not none");
  EXPECT_EQ(error_of(json::parse(
                R"({"solver": {"mass_scaling_dt": 1e-7, "mass_scaling": {"kind": "uniform", "dt_target": 1e-7}}})")),
            "config error: /solver/mass_scaling_dt = 1e-07: set either it or /solver/mass_scaling, not both");
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"mass_scaling": {"kind": "partial"}}})")),
            "config error: /solver/mass_scaling/kind = \"partial\": must be one of none, uniform, selective");
}

TEST(ConfigErrors, WrongTypeNamesWhatIsAllowed) {
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"t_end": true}})")),
            "config error: /solver/t_end = true: must be a number [s] or a string with a time unit "
            "(s, ms, us, ns)");
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"cell": {"length": "12 s"}}})")),
            "config error: /scene/cell/length = \"12 s\": must be a number [m] or a string with a "
            "length unit (m, mm, um, cm, in)");
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"packing": {"count": 2.5}}})")),
            "config error: /scene/packing/count = 2.5: must be an integer");
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"cell": []}})")), "config error: /scene/cell = []: must be an object");
}

TEST(ConfigErrors, NegativeModulusAndDensity) {
  EXPECT_EQ(error_of(json::parse(R"({"materials": {"steel": {"E": "-210 GPa"}}})")),
            "config error: /materials/steel/E = -2.1e+11: must be > 0 [Pa]");
  EXPECT_EQ(error_of(json::parse(R"({"materials": {"steel": {"rho": -7850}}})")),
            "config error: /materials/steel/rho = -7850: must be > 0 [kg/m^3]");
}

TEST(ConfigErrors, NegativeFriction) {
  EXPECT_EQ(error_of(json::parse(R"({"contact": {"friction": {"grain-grain": -0.1}}})")),
            "config error: /contact/friction/grain-grain = -0.1: must be >= 0 [-]");
  EXPECT_EQ(error_of(json::parse(R"({"contact": {"friction": {"grain-sand": 0.1}}})")),
            "config error: /contact/friction/grain-sand = 0.1: the key must be \"<group>-<group>\" with "
            "groups from: grain, wall");
}

TEST(ConfigErrors, RoughnessOutsideZeroOne) {
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"cell": {"bottom": {"roughness": 1.5}}}})")),
            "config error: /scene/cell/bottom/roughness = 1.5: must be in [0, 1] [-]");
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"cell": {"top": {"roughness": -0.5}}}})")),
            "config error: /scene/cell/top/roughness = -0.5: must be in [0, 1] [-]");
}

TEST(ConfigErrors, SafetyFactorAboveOneAndEndTime) {
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"dt_safety": 1.2}})")),
            "config error: /solver/dt_safety = 1.2: must be in (0, 1] [-]");
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"t_end": 0}})")), "config error: /solver/t_end = 0: must be > 0 [s]");
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"t_end": "-1 ms"}})")),
            "config error: /solver/t_end = -0.001: must be > 0 [s]");
}

TEST(ConfigErrors, OutputPathOutsideOutputFolder) {
  EXPECT_EQ(error_of(json::parse(R"({"outputs": {"movie": {"file": "../movie.mp4"}}})")),
            "config error: /outputs/movie/file = \"../movie.mp4\": must be a relative path inside the "
            "output folder (not absolute, no \"..\")");
  EXPECT_EQ(error_of(json::parse(R"({"outputs": {"histories": {"folder": "/tmp/h"}}})")),
            "config error: /outputs/histories/folder = \"/tmp/h\": must be a relative path inside the "
            "output folder (not absolute, no \"..\")");
}

TEST(ConfigErrors, UnknownKeywordListsTheValidOnes) {
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"grains": [{"element": "quad8"}]}})")),
            "config error: /scene/grains/0/element = \"quad8\": must be one of quad4_1pt, quad4_full, tri3");
  EXPECT_EQ(error_of(json::parse(R"({"materials": {"steel": {"model": "plastic"}}})")),
            "config error: /materials/steel/model = \"plastic\": must be one of linear_elastic");
  EXPECT_EQ(error_of(json::parse(R"({"scene": {"grains": [{"shape": "hexagon"}]}})")),
            "config error: /scene/grains/0/shape = \"hexagon\": must be one of round, diamond, triangle, "
            "rectangle, polygon, outline");
}

TEST(ConfigErrors, MissingOutlineFile) {
  EXPECT_EQ(
      error_of(json::parse(R"({"scene": {"grains": [{"shape": "outline", "outline_file": "no/such/star.txt"}]}})")),
      "config error: /scene/grains/0/outline_file = \"no/such/star.txt\": file not found or unreadable");
}

TEST(ConfigErrors, MalformedJsonNamesFileLineAndColumn) {
  const auto path = std::filesystem::temp_directory_path() / "granfem_test_malformed.json";
  {
    std::ofstream f(path);
    f << "{\n  \"solver\": {\n    \"t_end\": 1e-3,\n  }\n}\n";  // trailing comma: line 4, column 3
  }
  try {
    load_config(path);
    FAIL() << "malformed JSON accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.substr(0, m.find(": malformed")), "config error: " + path.string() + ":4:3") << m;
    EXPECT_NE(m.find("malformed JSON: syntax error"), std::string::npos) << m;
  }
  std::filesystem::remove(path);
}

TEST(ConfigErrors, ValidDefaultsReadCleanly) {
  // The empty config is valid: every key has a default.
  EXPECT_EQ(error_of(json::object()), "");
  const RunConfig c = read_run_config(json::parse(R"({"solver": {"t_end": "2 ms"},
      "contact": {"friction": {"grain-grain": 0.25, "grain-wall": {"static": 0.5, "dynamic": 0.4}}}})"));
  EXPECT_DOUBLE_EQ(c.solver.t_end, 2e-3);
  ASSERT_EQ(c.contact.friction.size(), 2u);
  EXPECT_EQ(c.contact.friction[1].group_a, 0);
  EXPECT_EQ(c.contact.friction[1].group_b, 1);
  EXPECT_DOUBLE_EQ(c.contact.friction[1].law.mu_static, 0.5);
  EXPECT_DOUBLE_EQ(c.contact.friction[1].law.mu_dynamic, 0.4);
}

TEST(ConfigErrors, FidelityModelsModesAndShapes) {
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"fidelity": {"model": "dem"}}})")),
            "config error: /solver/fidelity/model = \"dem\": must be one of fem, modal, rigid");
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"fidelity": {"modes": 0}}})")),
            "config error: /solver/fidelity/modes = 0: must be in [1, 63]");
  EXPECT_EQ(error_of(json::parse(R"({"solver": {"fidelity": {"shapes": {"oval": {"model": "rigid"}}}}})")),
            "config error: /solver/fidelity/shapes/oval = {\"model\":\"rigid\"}: is not a grain shape (round, "
            "diamond, triangle, rectangle, polygon, outline)");
  const RunConfig c = read_run_config(
      json::parse(R"({"solver": {"fidelity": {"model": "modal", "modes": 12, "shapes": {"diamond": {"model": "fem"}}}}})"));
  EXPECT_EQ(c.solver.fidelity.choice_for("round").model, granfem::GrainModelKind::modal);
  EXPECT_EQ(c.solver.fidelity.choice_for("round").modes, 12);
  EXPECT_EQ(c.solver.fidelity.choice_for("diamond").model, granfem::GrainModelKind::fem);
}

TEST(ConfigErrors, RestitutionTargetGroupsAndGrains) {
  EXPECT_EQ(error_of(json::parse(R"({"contact": {"restitution": {"grain-grain": 0}}})")),
            "config error: /contact/restitution/grain-grain = 0: must be in (0, 1] [-]");
  EXPECT_EQ(error_of(json::parse(R"({"contact": {"restitution": {"grain-wall": 1.2}}})")),
            "config error: /contact/restitution/grain-wall = 1.2: must be in (0, 1] [-]");
  EXPECT_EQ(error_of(json::parse(R"({"contact": {"restitution": {"grain-sand": 0.9}}})")),
            "config error: /contact/restitution/grain-sand = 0.9: the key must be \"<group>-<group>\" with "
            "groups from: grain, wall");
  EXPECT_EQ(error_of(json::parse(R"({"contact": {"restitution": {"wall-wall": 0.9}}})")),
            "config error: /contact/restitution/wall-wall = 0.9: no grain kind is in group \"wall\" or \"wall\": "
            "restitution is calibrated on an impact of grains (grain-grain or grain-wall)");
  const RunConfig c = read_run_config(json::parse(R"({"contact": {"restitution": {"grain-wall": 0.9}}})"));
  ASSERT_EQ(c.restitution.size(), 1u);
  EXPECT_EQ(c.restitution[0].pair, "grain-wall");
  EXPECT_EQ(c.restitution[0].group_a, 0);
  EXPECT_EQ(c.restitution[0].group_b, 1);
  EXPECT_EQ(c.restitution[0].e, 0.9);
}
