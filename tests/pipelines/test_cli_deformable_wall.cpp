// A deformable (meshed) bottom wall through the real CLI on the tiny scene
// (tests/data/pipelines/tiny.json, 4 grains of 64 quads, 1.2 in periodic
// cell): the run ends ok and report.json's scene section names the strip
// with its element and node counts (smooth and rough); a rigid run lists none.
#include <cmath>

#include "cli_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

TEST(CliDeformableWall, TinyRunWithADeformableBottomWallReportsTheStrip) {
  TempDir d;
  const fs::path cfg = d.write("dw.json", tiny_with(R"({"scene": {"cell": {"bottom": {"roughness": 0,
      "kind": "deformable", "elements_through": 2}}}, "outputs": {"plots": false,
      "histories": {"every": "0.002 ms"}}})"));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 300 --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(out / "report.json");
  ASSERT_EQ(rep["status"], "ok");
  const json& dw = rep["scene"]["deformable_walls"];
  ASSERT_EQ(dw.size(), 1u);
  EXPECT_EQ(dw[0]["wall"], "bottom");
  // Expected counts, computed independently: elements along the wall = the
  // 1.2 in cell over the grain's boundary chord (2 R sin(pi/16) of the
  // 16-gon of area 0.07 in^2 = 8 R^2 sin(pi/8)), rounded.
  const double A = 0.07 * 0.0254 * 0.0254;
  const double R = std::sqrt(A / (8 * std::sin(M_PI / 8)));
  const long nx = std::lround(1.2 * 0.0254 / (2 * R * std::sin(M_PI / 16)));
  EXPECT_EQ(dw[0]["elements"], nx * 2);
  EXPECT_EQ(dw[0]["nodes"], (nx + 1) * 3);
  EXPECT_EQ(dw[0]["prescribed_nodes"], nx + 1);
  EXPECT_EQ(dw[0]["element"], "quad4_1pt");
  EXPECT_EQ(dw[0]["body"], 4);  // after the 4 grains
  EXPECT_EQ(rep["scene"]["particles"], 4);
  EXPECT_EQ(rep["scene"]["elements"], 4 * 64 + nx * 2);
  // The run is physical: 300 steps conserve energy to the explicit scheme's
  // bound used by every pipeline smoke run (1e-3 of the energy scale).
  EXPECT_LT(std::abs(rep["energy"]["balance_error"].get<double>()), 1e-3);

  // The tiny scene's own rough bottom wall (R = 1) made deformable: its two
  // asperities are meshed into the strip (Gmsh); the run ends ok and the
  // note names them.
  const fs::path cfg3 = d.write("rough.json", tiny_with(R"({"scene": {"cell": {"bottom": {"kind": "deformable"}}},
      "outputs": {"plots": false}})"));
  const fs::path out3 = d.path / "out3";
  const Result r3 =
      granfem("run " + cfg3.string() + " --out " + out3.string() + " --steps 100 --quiet", d.path / "log3");
  ASSERT_EQ(r3.code, 0) << r3.err;
  const json rep3 = read_json(out3 / "report.json");
  ASSERT_EQ(rep3["status"], "ok");
  ASSERT_EQ(rep3["scene"]["deformable_walls"].size(), 1u);
  EXPECT_GT(rep3["scene"]["deformable_walls"][0]["prescribed_nodes"].get<int>(), 2);
  bool noted = false;
  for (const auto& n : rep3["scene"]["notes"])
    noted = noted || n.get<std::string>().find("2 meshed half-disk asperities") != std::string::npos;
  EXPECT_TRUE(noted) << rep3["scene"]["notes"].dump();

  // The same scene with the default (rigid) walls lists no deformable wall.
  const fs::path cfg2 = d.write("rigid.json", tiny_with(R"({"outputs": {"plots": false}})"));
  const fs::path out2 = d.path / "out2";
  const Result r2 =
      granfem("run " + cfg2.string() + " --out " + out2.string() + " --steps 10 --quiet", d.path / "log2");
  ASSERT_EQ(r2.code, 0) << r2.err;
  const json rep2 = read_json(out2 / "report.json");
  EXPECT_TRUE(rep2["scene"]["deformable_walls"].empty());
  EXPECT_EQ(rep2["scene"]["elements"], 4 * 64);
}
