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

// Profiles with a deformable bottom wall: the strip's inner face is the
// bottom wall line (the gap is the cell's, 0 .. 0.6 in), its speed is U, and
// only the grains are binned. The strip (d/2 thick, the whole cell long)
// binned into the lowest bin would add its own area there (solid fraction
// > 1) and its mass moving at U to the lowest velocity bin.
TEST(CliDeformableWall, ProfilesBinTheGrainsBetweenTheStripFaceAndTheTopWall) {
  TempDir d;
  const fs::path cfg = d.write("p.json", tiny_with(R"({"scene": {"cell": {"bottom": {"roughness": 0,
      "kind": "deformable"}}}, "outputs": {"plots": false, "histories": {"enabled": false},
      "profiles": {"every": "0.002 ms", "bins": 6}}})"));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 200 --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "profiles" / "profiles.csv");
  std::string line;
  std::getline(in, line);  // header
  double area_fraction = 0, y_last = 0;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ls(line);
    std::string f[5];
    for (auto& v : f) std::getline(ls, v, ',');
    y_last = std::stod(f[1]);
    area_fraction += std::stod(f[4]);
    EXPECT_LE(std::stod(f[4]), 1.0) << line;  // never more than full (the strip is not binned)
    ++rows;
  }
  ASSERT_EQ(rows, 6);
  // Bin centres span the gap: the last at (5.5 / 6) x 0.6 in.
  EXPECT_NEAR(y_last, 5.5 / 6 * 0.6 * 0.0254, 1e-9);
  // Mean solid fraction over the bins = the grains' area fraction,
  // 4 x 0.07 in^2 / (1.2 x 0.6 in^2) = 0.389 (binning by element centroid
  // is exact in the sum; 1 % covers the grains' elastic area change).
  EXPECT_NEAR(area_fraction / rows, 4 * 0.07 / (1.2 * 0.6), 0.01 * 0.389);
}
