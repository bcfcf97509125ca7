// Impossible runs through the real CLI: the values the limits refuse exit 2
// with their pointer and write nothing; extreme values of every number of the
// tiny scene never end a run on a bare library exception text, never crash.
#include <regex>

#include "cli_helpers.hpp"

using namespace granfem_test;

namespace {

void expect_refused(const TempDir& d, const std::string& overlay, const std::string& prefix) {
  const fs::path cfg = d.write("bad.json", tiny_with(overlay));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 30", d.path / "log.txt");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.substr(0, prefix.size()), prefix);
  EXPECT_FALSE(fs::exists(out)) << "a refused config wrote " << out;
}

}  // namespace

TEST(CliRunLimits, ImpossibleRunsExitTwoWithTheirPointer) {
  TempDir d;
  expect_refused(d, R"({"solver": {"t_end": 1e30}})", "config error: /solver/t_end = 1e+30: needs at least");
  expect_refused(d, R"({"materials": {"steel": {"E": 1e300}}})",
                 "config error: /materials/steel/E = 1e+300: its stable step is below");
  expect_refused(d, R"({"scene": {"cell": {"length": 1e308}}})",
                 "config error: /scene/cell/length = 1e+308: must be <= 1e+06 grain diameters");
  expect_refused(d, R"({"scene": {"grain_area": 1e-300}})",
                 "config error: /scene/grain_area = 1e-300: must be in [1e-18, 1e+06] [m^2]");
  // A 10 degree diamond: its rhombic elements' angles are below the quality
  // limit (the scene builder's own refusal, now before anything is written).
  expect_refused(d, R"({"scene": {"grains": [{"shape": "diamond", "diamond_angle": 0.17}]}})",
                 "config error: /scene/grains/0: its mesh cannot be run: mesh quality: grain kind 0 (diamond): "
                 "element 0 has minimum angle 9.74 deg < limit 15 deg");
}

// Each number of the tiny scene set to 1e308 and to 1e-300 (~1 s a run): the
// run is refused (2), runs (0) or fails (1) with a report whose status says
// what went wrong in granfem's words; a bare standard-library text (what
// an unchecked size gives: "vector::_M_fill_insert", "cannot create
// std::vector larger than max_size()", "std::bad_alloc") is a defect.
TEST(CliRunLimits, ExtremeValuesNeverEndOnABareLibraryText) {
  TempDir d;
  const std::regex bare(R"((^|: )(vector|basic_string|map|deque|std)::|cannot create std::|^std::bad_|^bad_alloc)");
  const char* keys[] = {R"({"scene": {"cell": {"length": V}}})",
                        R"({"scene": {"cell": {"gap": V}}})",
                        R"({"scene": {"grain_area": V}})",
                        R"({"scene": {"thickness": V}})",
                        R"({"scene": {"cell": {"bottom": {"vx": V}}}})",
                        R"({"scene": {"initial_velocity": {"vx": V}}})",
                        R"({"materials": {"steel": {"E": V}}})",
                        R"({"materials": {"steel": {"rho": V}}})",
                        R"({"contact": {"friction": {"grain-grain": V}}})",
                        R"({"solver": {"t_end": V}})",
                        R"({"solver": {"dt_fixed": V}})",
                        R"({"scene": {"grains": [{"shape": "rectangle", "element_size": V}]}})"};
  int runs = 0, refused = 0;
  for (const char* k : keys)
    for (const char* v : {"1e308", "1e-300"}) {
      std::string overlay = k;
      overlay.replace(overlay.find('V'), 1, v);
      const fs::path cfg = d.write("x.json", tiny_with(overlay));
      const fs::path out = d.path / "out";
      fs::remove_all(out);
      const Result r =
          granfem("run " + cfg.string() + " --out " + out.string() + " --steps 5 --quiet", d.path / "log.txt");
      ASSERT_TRUE(r.code == 0 || r.code == 1 || r.code == 2) << overlay << ": exit " << r.code << "\n" << r.err;
      EXPECT_FALSE(std::regex_search(r.err, bare)) << overlay << ": " << r.err;
      if (r.code == 2) {
        ++refused;
        EXPECT_EQ(r.err.substr(0, 14), "config error: ") << overlay;
        EXPECT_FALSE(fs::exists(out)) << overlay;
        continue;
      }
      ++runs;
      const std::string status = read_json(out / "report.json").at("status");
      EXPECT_FALSE(std::regex_search(status, bare)) << overlay << ": " << status;
      EXPECT_EQ(r.code == 0, status == "ok") << overlay << ": " << status;
    }
  // Both outcomes occur (so both branches above are exercised).
  EXPECT_GT(runs, 0);
  EXPECT_GT(refused, 0);
}
