// Bad input through the real CLI: each gets its documented message on
// stderr, exit code 2, and NOTHING is written (the output folder is not even
// created). Messages by exact text (docs/CONVENTIONS.md, Configs).
#include "cli_helpers.hpp"

using namespace granfem_test;

namespace {

// Runs `granfem run` (and `granfem validate` when asked: each start of the
// CLI costs ~1 s of dynamic loading, VTK and Gmsh) on a config and checks
// exit 2, the message, and that the output folder does not exist afterwards.
void expect_refused(const TempDir& d, const std::string& config_text, const std::string& message,
                    bool also_validate = false, const std::string& file = "bad.json") {
  const fs::path cfg = d.write(file, config_text);
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string(), d.path / "log.txt");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err, message + "\n");
  EXPECT_FALSE(fs::exists(out)) << "a refused config wrote " << out;
  if (!also_validate) return;
  const Result v = granfem("validate " + cfg.string(), d.path / "log.txt");
  EXPECT_EQ(v.code, 2);
  EXPECT_EQ(v.err, message + "\n");
}

}  // namespace

TEST(CliBadInput, UnknownKey) {
  TempDir d;
  expect_refused(
      d, tiny_with(R"({"solver": {"t_edn": 1}})"),
      "config error: /solver/t_edn = 1: unknown key (allowed: activity, bulk_viscosity, damping_alpha, dt_fixed, "
      "dt_safety, energy_alarm, energy_check_interval, fidelity, hourglass_coefficient, mass_scaling, mass_scaling_dt, t_end, "
      "threads)",
      true);
}

TEST(CliBadInput, WrongType) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"scene": {"packing": {"count": "four"}}})"),
                 "config error: /scene/packing/count = \"four\": must be an integer");
}

TEST(CliBadInput, NegativeDensity) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"materials": {"steel": {"rho": "-7850 kg/m^3"}}})"),
                 "config error: /materials/steel/rho = -7850: must be > 0 [kg/m^3]");
}

TEST(CliBadInput, NegativeFriction) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"contact": {"friction": {"grain-wall": -0.25}}})"),
                 "config error: /contact/friction/grain-wall = -0.25: must be >= 0 [-]");
}

TEST(CliBadInput, RoughnessOutsideZeroOne) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"scene": {"cell": {"bottom": {"roughness": 2}}}})"),
                 "config error: /scene/cell/bottom/roughness = 2: must be in [0, 1] [-]");
}

TEST(CliBadInput, SafetyFactorAboveOne) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"solver": {"dt_safety": 1.01}})"),
                 "config error: /solver/dt_safety = 1.01: must be in (0, 1] [-]");
}

TEST(CliBadInput, EndTimeNotPositive) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"solver": {"t_end": "0 s"}})"), "config error: /solver/t_end = 0: must be > 0 [s]");
}

TEST(CliBadInput, OutputPathOutsideOutputFolder) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"outputs": {"movie": {"file": "../../evil.mp4"}}})"),
                 "config error: /outputs/movie/file = \"../../evil.mp4\": must be a relative path inside the "
                 "output folder (not absolute, no \"..\")");
  expect_refused(d, tiny_with(R"({"outputs": {"vtu": {"folder": "/etc/granfem"}}})"),
                 "config error: /outputs/vtu/folder = \"/etc/granfem\": must be a relative path inside the "
                 "output folder (not absolute, no \"..\")");
}

TEST(CliBadInput, MalformedJsonNamesLineAndColumn) {
  TempDir d;
  // The comma after "count": 4 is missing: nlohmann stops at the end of the
  // unexpected token "seed", line 3, column 33 (its closing quote).
  const std::string text = "{\n  \"scene\": {\n    \"packing\": {\"count\": 4 \"seed\": 1}\n  }\n}\n";
  const fs::path cfg = d.write("bad.json", text);
  const Result r = granfem("run " + cfg.string() + " --out " + (d.path / "out").string(), d.path / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, r.err.find(": malformed")), "config error: " + cfg.string() + ":3:33") << r.err;
  EXPECT_NE(r.err.find("malformed JSON: syntax error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path / "out"));
}

TEST(CliBadInput, MissingOutlineFile) {
  TempDir d;
  // outline_file is relative to the config file: the message shows it resolved.
  expect_refused(d, tiny_with(R"({"scene": {"grains": [{"shape": "outline", "outline_file": "shapes/star.txt"}]}})"),
                 "config error: /scene/grains/0/outline_file = \"" + (d.path / "shapes/star.txt").string() +
                     "\": file not found or unreadable",
                 true);
}

TEST(CliBadInput, BadSetOverrideIsValidatedLikeTheFile) {
  TempDir d;
  const fs::path cfg = d.write("ok.json", tiny_with("{}"));
  const Result r =
      granfem("run " + cfg.string() + " --out " + (d.path / "out").string() + " --set scene.cell.top.roughness=-1",
              d.path / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "config error: /scene/cell/top/roughness = -1: must be in [0, 1] [-]\n");
  EXPECT_FALSE(fs::exists(d.path / "out"));
  // The valid config validates (the refusals above are not the tiny scene's fault).
  EXPECT_EQ(granfem("validate " + cfg.string(), d.path / "log.txt").code, 0);
}

TEST(CliBadInput, UnknownCommandLineOptionIsBadInput) {
  TempDir d;
  const fs::path cfg = d.write("ok.json", tiny_with("{}"));
  EXPECT_EQ(granfem("run " + cfg.string() + " --frobnicate", d.path / "log.txt").code, 2);
  EXPECT_EQ(granfem("--help", d.path / "log.txt").code, 0);
}

// Deformable walls (solver/scene/deformable_wall.hpp): a bad kind, a negative
// thickness, an unknown material, and a closed cell's deformable wall moving
// along x are refused naming the path.
TEST(CliBadInput, DeformableWallBadValues) {
  TempDir d;
  expect_refused(d, tiny_with(R"({"scene": {"cell": {"bottom": {"roughness": 0, "kind": "soft"}}}})"),
                 "config error: /scene/cell/bottom/kind = \"soft\": must be one of rigid, deformable", true);
  expect_refused(
      d, tiny_with(R"({"scene": {"cell": {"bottom": {"roughness": 0, "kind": "deformable", "thickness": -1}}}})"),
      "config error: /scene/cell/bottom/thickness = -1: must be >= 0 [m]");
  expect_refused(
      d, tiny_with(R"({"scene": {"cell": {"periodic_x": false, "bottom": {"kind": "deformable"}}}})"),
      "config error: /scene/cell/bottom/vx = \"0.7 in/s\": a deformable wall in a closed cell (periodic_x false) "
      "must have vx = 0 (the strip would run into a side wall)");
  expect_refused(d, tiny_with(R"({"scene": {"cell": {"top": {"kind": "deformable", "material": "rubber"}}}})"),
                 "config error: /scene/cell/top/material = \"rubber\": must be one of steel");
}
