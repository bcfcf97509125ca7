// contact.restitution through the CLI (pipelines/run/restitution_stage.hpp):
// the report gives per pair the target, the damping ratio found and the e
// measured at the reference speed and at a tenth of it; a re-solve (changed
// t_end) and a resumed run take the calibration from restitution.json and
// run no impact; a target out of reach is refused with exit 2 and the
// reachable range.
#include <gtest/gtest.h>

#include "cli_helpers.hpp"

namespace {

using namespace granfem_test;

// The tiny scene with both pairs calibrated; no images (nothing to render).
std::string tiny_restitution(const std::string& grain_grain, const std::string& t_end) {
  return tiny_with(R"({"contact": {"restitution": {"grain-grain": )" + grain_grain +
                   R"(, "grain-wall": 0.7}}, "solver": {"t_end": ")" + t_end +
                   R"("}, "outputs": {"fringes": {"enabled": false}, "force_chains": {"enabled": false},
                       "movie": {"enabled": false}, "histories": {"enabled": false},
                       "profiles": {"enabled": false}}})");
}

TEST(CliRestitution, ReportsTheCalibrationAndASecondRunRunsNoImpact) {
  TempDir t;
  const fs::path cfg = t.write("r.json", tiny_restitution("0.5", "0.05 ms"));
  const Result a =
      granfem("run " + cfg.string() + " --out " + (t.path / "out").string() + " --quiet", t.path / "a.log");
  ASSERT_EQ(a.code, 0) << a.err;
  const nlohmann::json ra = read_json(t.path / "out" / "report.json");
  const nlohmann::json& pairs = ra["contact"]["restitution"];
  ASSERT_EQ(pairs.size(), 2u) << ra.dump(2);
  int impacts = 0;
  for (const auto& p : pairs) {
    // The calibration's tolerance is 1e-3 on e (restitution_stage.cpp).
    EXPECT_NEAR(p["e"].get<double>(), p["target"].get<double>(), 1e-3) << p.dump();
    EXPECT_GT(p["damping_ratio"].get<double>(), 0.0) << p.dump();
    EXPECT_FALSE(p["cached"].get<bool>());
    // The bottom wall's 0.7 in/s is the reference speed; e at a tenth of it
    // is reported beside (the linear dashpot's e hardly depends on speed).
    EXPECT_DOUBLE_EQ(p["speed"].get<double>(), 0.7 * 0.0254);
    EXPECT_NEAR(p["e_low"].get<double>(), p["e"].get<double>(), 0.05) << p.dump();
    impacts += p["impacts"].get<int>();
  }
  EXPECT_EQ(pairs[0]["impact"], "grain-grain");
  EXPECT_EQ(pairs[1]["impact"], "grain-wall");
  EXPECT_EQ(ra["counters"]["restitution_impacts"].get<int>(), impacts);
  EXPECT_GT(impacts, 2);
  // A longer run re-solves (the solver key changed) but not the calibration.
  t.write("r.json", tiny_restitution("0.5", "0.06 ms"));
  const Result b =
      granfem("run " + cfg.string() + " --out " + (t.path / "out").string() + " --quiet", t.path / "b.log");
  ASSERT_EQ(b.code, 0) << b.err;
  const nlohmann::json rb = read_json(t.path / "out" / "report.json");
  EXPECT_NE(rb["solver"]["cache"].get<std::string>().find("solved"), std::string::npos);
  EXPECT_EQ(rb["counters"]["restitution_impacts"].get<int>(), 0);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(rb["contact"]["restitution"][k]["cached"].get<bool>());
    EXPECT_EQ(rb["contact"]["restitution"][k]["damping_ratio"], pairs[k]["damping_ratio"]);
  }
  EXPECT_GT(rb["solver"]["steps"].get<long long>(), ra["solver"]["steps"].get<long long>());
}

TEST(CliRestitution, TargetOutOfReachIsRefusedWithTheRange) {
  TempDir t;
  const fs::path cfg = t.write("r.json", tiny_restitution("0.05", "0.05 ms"));
  const Result a =
      granfem("run " + cfg.string() + " --out " + (t.path / "out").string() + " --quiet", t.path / "a.log");
  EXPECT_EQ(a.code, 2) << a.err;
  const std::string expected =
      "config error: /contact/restitution/grain-grain = 0.05: not reachable by a head-on grain-grain impact of these "
      "grains at 0.01778 m/s: the reachable range is [";
  EXPECT_NE(a.err.find(expected), std::string::npos) << a.err;
  const nlohmann::json r = read_json(t.path / "out" / "report.json");
  EXPECT_EQ(r["status"].get<std::string>().substr(0, expected.size()), expected);
}

// A run killed after its second checkpoint and resumed takes the
// calibration from restitution.json (no impact) and writes the
// uninterrupted run's energy history, bit for bit. (The body dashpot's kept
// forces in the solver's blob are proven by
// SolverState.RestartContinuesBitwiseWithTheBodyDashpot: a checkpoint here
// need not land in a contact.)
TEST(CliRestitution, ResumeReusesTheCalibrationAndGivesTheSameBytes) {
  TempDir d;
  const fs::path cfg = d.write("r.json", tiny_with(R"({"solver": {"t_end": "5 ms", "threads": 1},
      "contact": {"restitution": {"grain-grain": 0.5, "grain-wall": 0.5}},
      "scene": {"initial_velocity": {"mode": "all", "vx": "0.5 m/s", "vy": "-0.5 m/s"}},
      "outputs": {"plots": false, "histories": {"every": "0.05 ms", "energy": true},
                  "checkpoints": {"every": "0.5 ms"}}})"));
  const fs::path ref = d.path / "ref", run = d.path / "run";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + ref.string() + " --quiet", d.path / "log_ref").code, 0);
  bool have = false;
  const int status = signal_at_checkpoint({"run", cfg.string(), "--out", run.string(), "--quiet"}, run / "checkpoints",
                                          "checkpoint_000010000", SIGKILL, have);
  ASSERT_TRUE(have) << "no checkpoint appeared";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed: the test proves nothing";
  const Result r = granfem("run " + cfg.string() + " --out " + run.string() + " --resume --quiet", d.path / "log_run");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json rep = read_json(run / "report.json"), rref = read_json(ref / "report.json");
  EXPECT_GT(rep["solver"]["resumed_from_step"].get<std::int64_t>(), 0);  // a real restart
  EXPECT_EQ(rep["counters"]["restitution_impacts"], 0);                  // restitution.json was there
  // The grains did meet (the dashpot had something to do).
  EXPECT_GT(rref["energy"]["damping_dissipated"].get<double>(), 0.0);
  const std::string e_ref = read_text(ref / "histories/energy.csv");
  EXPECT_TRUE(!e_ref.empty() && read_text(run / "histories/energy.csv") == e_ref);
  EXPECT_EQ(rep["energy"], rref["energy"]);
}

// Grain kinds in one contact group share one damping ratio, calibrated on the
// groups' first kinds: the report gives e of every kind pair at that ratio
// and warns (stderr and report) when one is 0.02 or more off the target;
// kinds in contact groups of their own are calibrated pair by pair.
TEST(CliRestitution, MixedKindsReportEveryKindPairAndOwnGroupsCalibrateEach) {
  TempDir t;
  const std::string quiet = R"("solver": {"t_end": "0.02 ms"}, "outputs": {"fringes": {"enabled": false},
      "force_chains": {"enabled": false}, "movie": {"enabled": false}, "histories": {"enabled": false},
      "profiles": {"enabled": false}})";
  const fs::path shared = t.write("shared.json", tiny_with(R"({"scene": {"grains": [{"shape": "round", "weight": 1},
      {"shape": "diamond", "weight": 1}]}, "contact": {"restitution": {"grain-grain": 0.9, "grain-wall": 0.9}}, )" +
                                                           quiet + "}"));
  const Result a =
      granfem("run " + shared.string() + " --out " + (t.path / "a").string() + " --quiet", t.path / "a.log");
  ASSERT_EQ(a.code, 0) << a.err;
  const nlohmann::json ra = read_json(t.path / "a" / "report.json");
  const nlohmann::json& pa = ra["contact"]["restitution"];
  ASSERT_EQ(pa.size(), 2u);
  // grain-grain: round-round (calibrated), round-diamond, diamond-diamond;
  // grain-wall: round, diamond.
  ASSERT_EQ(pa[0]["kinds"].size(), 3u) << pa.dump(2);
  ASSERT_EQ(pa[1]["kinds"].size(), 2u) << pa.dump(2);
  for (const auto& p : pa) {
    EXPECT_EQ(p["calibrated_on"], p["kinds"][0]["kinds"]);
    EXPECT_NEAR(p["kinds"][0]["e"].get<double>(), 0.9, 1e-3);  // the calibration's tolerance
    // The diamonds at the round grains' ratio: measured 0.64 (diamond-diamond)
    // and 0.66 (diamond-wall), far from 0.9: warned.
    EXPECT_LT(p["e_range"][0].get<double>(), 0.8) << p.dump(2);
    ASSERT_TRUE(p.contains("warning")) << p.dump(2);
    EXPECT_NE(a.err.find(p["warning"].get<std::string>()), std::string::npos) << a.err;
  }
  EXPECT_EQ(pa[0]["kinds"][2]["kinds"], "1:diamond - 1:diamond");
  // Each kind in its own group: every pair reaches its target, and no warning.
  const fs::path own = t.write("own.json", tiny_with(R"({"scene": {"grains": [{"shape": "round", "weight": 1,
      "group": "round"}, {"shape": "diamond", "weight": 1, "group": "diamond"}]}, "contact": {"restitution":
      {"round-round": 0.8, "round-diamond": 0.8, "diamond-diamond": 0.8, "round-wall": 0.8, "diamond-wall": 0.8}}, )" +
                                                     quiet + "}"));
  const Result b = granfem("run " + own.string() + " --out " + (t.path / "b").string() + " --quiet", t.path / "b.log");
  ASSERT_EQ(b.code, 0) << b.err;
  const nlohmann::json rb = read_json(t.path / "b" / "report.json");
  const nlohmann::json& pb = rb["contact"]["restitution"];
  ASSERT_EQ(pb.size(), 5u);
  for (const auto& p : pb) {
    ASSERT_EQ(p["kinds"].size(), 1u) << p.dump(2);
    EXPECT_NEAR(p["e"].get<double>(), 0.8, 1e-3) << p.dump(2);
    EXPECT_FALSE(p.contains("warning")) << p.dump(2);
  }
  EXPECT_EQ(b.err.find("warning"), std::string::npos) << b.err;
}

}  // namespace
