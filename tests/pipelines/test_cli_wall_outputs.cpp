// Wall loads through the real CLI (outputs.histories.walls): the tiny scene's
// 4 grains thrown at its bottom wall at 5 m/s. walls.csv holds, per wall,
// the force the grains exert and the stresses over the cell length; every
// sample of a smooth rigid wall obeys what each of its contacts obeys (compression,
// sigma >= 0, and Coulomb, |tau| <= mu sigma); report.json's window means are
// those of the CSV's samples in the window; the steadiness section flags the
// decaying kinetic energy. With a deformable bottom wall its strip's face
// reaction is listed as a wall load too.
#include <chrono>
#include <cmath>
#include <csignal>
#include <thread>

#include "cli_helpers.hpp"
#include "pipelines/output/csv_table.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

const char* thrown = R"({"scene": {"initial_velocity": {"mode": "all", "vx": 0, "vy": "-5 m/s"}},
    "solver": {"t_end": "1.5 ms"},
    "outputs": {"plots": false, "histories": {"every": "0.005 ms", "walls": true}}})";

}  // namespace

TEST(CliWallOutputs, RigidWallStressesObeyCompressionAndCoulombAndTheReportAveragesTheCsv) {
  TempDir d;
  // A smooth bottom wall: on a rough one an asperity's contact normal leans
  // along the wall, and the wall's tau may exceed mu sigma (its purpose).
  json c = json::parse(tiny_with(thrown));
  c["scene"]["cell"]["bottom"]["roughness"] = 0;
  const fs::path cfg = d.write("walls.json", c.dump());
  const fs::path out = d.path / "out";
  const Result r = granfem_test::granfem("run " + cfg.string() + " --out " + out.string() + " --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(out / "report.json");
  ASSERT_EQ(rep["status"], "ok");
  const granfem::output::CsvTable t = granfem::output::read_csv(out / "histories" / "walls.csv");
  ASSERT_EQ(t.columns().size(), 9u);  // time + (fn, ft, sigma, tau) x (bottom, top)
  EXPECT_EQ(t.columns()[3].quantity, "sigma_bottom");
  EXPECT_EQ(t.columns()[3].unit, "Pa");
  EXPECT_EQ(t.columns()[8].quantity, "tau_top");
  const double L = 1.2 * 0.0254;  // the cell length [m]
  const double mu = 0.25;         // grain-wall friction of the tiny scene
  int loaded = 0;
  for (std::size_t i = 0; i < t.n_rows(); ++i)
    for (std::size_t c : {1u, 5u}) {
      const double fn = t.at(i, c), ft = t.at(i, c + 1), sigma = t.at(i, c + 2), tau = t.at(i, c + 3);
      EXPECT_GE(fn, 0) << "row " << i;  // every contact pushes the grains off the wall
      // Coulomb per contact, so for the sum; 1e-12 relative: the sums' rounding.
      EXPECT_LE(std::abs(ft), mu * fn * (1 + 1e-12) + 1e-300) << "row " << i;
      // The stress is the force over the wall length (unit thickness); the
      // CSV's 17 digits round-trip, so the division is exact to 1 ulp.
      EXPECT_NEAR(sigma, fn / L, 1e-15 * std::abs(fn / L));
      EXPECT_NEAR(tau, ft / L, 1e-15 * std::abs(ft / L));
      loaded += fn > 0;
    }
  // Validity: the grains did hit a wall during the sampled run.
  ASSERT_GT(loaded, 3);

  // The report's window: samples at t >= half the run, in 10 blocks; its
  // means are those of the CSV's samples there (first n mod 10 dropped).
  const json& w = rep["walls"];
  const double from = w["window"]["from"].get<double>();
  EXPECT_NEAR(from, 0.5 * rep["solver"]["time_reached"].get<double>(), 1e-18);
  std::vector<double> sig;
  for (std::size_t i = 0; i < t.n_rows(); ++i)
    if (t.at(i, 0) >= from) sig.push_back(t.at(i, 3));
  ASSERT_EQ(w["window"]["blocks"], 10);
  const std::size_t used = sig.size() / 10 * 10;
  ASSERT_EQ(w["window"]["samples"].get<std::size_t>(), used);
  double s = 0;
  for (std::size_t i = sig.size() - used; i < sig.size(); ++i) s += sig[i];
  ASSERT_EQ(w["walls"][0]["wall"], "bottom");
  EXPECT_NEAR(w["walls"][0]["sigma"]["mean"].get<double>(), s / used, 1e-12 * std::abs(s / used));
  EXPECT_FALSE(w["walls"][0]["deformable"].get<bool>());
  EXPECT_NEAR(w["walls"][0]["length"].get<double>(), L, 1e-18);
  // The thrown grains lose energy in their impacts: not steady.
  EXPECT_FALSE(rep["steadiness"]["levelled_off"].get<bool>());
  EXPECT_TRUE(rep["steadiness"].contains("warning"));
}

// A rigid wall's rows are its mean load over each sampling interval, so the
// load integrated over the rows, sum fn_k (t_k - t_k-1), is the wall's impulse
// up to the last sample whatever the sampling: ten times coarser sampling
// gives the same integral (instantaneous samples would miss the impacts
// between coarse samples).
TEST(CliWallOutputs, RigidWallRowsAreIntervalMeansWhoseIntegralDoesNotDependOnTheSampling) {
  TempDir d;
  const auto integral = [&](const char* every, const std::string& name, std::size_t& rows, double& last) {
    json c = json::parse(tiny_with(thrown));
    c["outputs"]["histories"]["every"] = every;
    const fs::path out = d.path / name;
    const Result r = granfem_test::granfem(
        "run " + d.write(name + ".json", c.dump()).string() + " --out " + out.string() + " --quiet", d.path / "log");
    EXPECT_EQ(r.code, 0) << r.err;
    const granfem::output::CsvTable t = granfem::output::read_csv(out / "histories" / "walls.csv");
    rows = t.n_rows();
    double s = 0;
    for (std::size_t i = 1; i < t.n_rows(); ++i) s += t.at(i, 1) * (t.at(i, 0) - t.at(i - 1, 0));
    last = t.at(t.n_rows() - 1, 0);
    return s;
  };
  std::size_t fine_rows = 0, coarse_rows = 0;
  double fine_last = 0, coarse_last = 0;
  const double fine = integral("0.005 ms", "fine", fine_rows, fine_last);
  const double coarse = integral("0.05 ms", "coarse", coarse_rows, coarse_last);
  ASSERT_EQ(fine_last, coarse_last);  // both end with a sample at the first step past t_end
  std::printf("bottom wall impulse: %.15e (%zu rows), %.15e (%zu rows) N s/m\n", fine, fine_rows, coarse, coarse_rows);
  ASSERT_GT(fine_rows, 5 * coarse_rows);
  // Validity: the grains hit the bottom wall (5 m/s towards it).
  ASSERT_GT(fine, 0);
  // Telescoping sums of the same impulse: equal to the rounding of ~300 terms
  // and of the CSV's 17 digits, 1e-12.
  EXPECT_NEAR(coarse, fine, 1e-12 * fine);
}

TEST(CliWallOutputs, DeformableBottomWallReportsItsFaceReaction) {
  TempDir d;
  json cfg = json::parse(tiny_with(thrown));
  cfg["scene"]["cell"]["bottom"]["kind"] = "deformable";
  const fs::path p = d.write("walls.json", cfg.dump());
  const fs::path out = d.path / "out";
  const Result r = granfem_test::granfem("run " + p.string() + " --out " + out.string() + " --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(out / "report.json");
  ASSERT_EQ(rep["status"], "ok");
  const json& walls = rep["walls"]["walls"];
  ASSERT_EQ(walls.size(), 2u);  // the rigid top wall, then the strip
  EXPECT_EQ(walls[0]["wall"], "top");
  EXPECT_EQ(walls[1]["wall"], "bottom");
  EXPECT_TRUE(walls[1]["deformable"].get<bool>());
  const granfem::output::CsvTable t = granfem::output::read_csv(out / "histories" / "walls.csv");
  double peak = 0;
  for (std::size_t i = 0; i < t.n_rows(); ++i) peak = std::max(peak, t.at(i, 5));
  // The strip is hit (the grains start 5 m/s towards it): its face carries
  // a compressive reaction at some sample.
  EXPECT_GT(peak, 0);
}

TEST(CliWallOutputs, SteadyCouetteValidationConfigRunsWithTouchingAsperities) {
  TempDir d;
  const fs::path out = d.path / "out";
  const std::string cfg = std::string(GRANFEM_SOURCE_DIR) + "/configs/validation/couette_steady.json";
  const Result r =
      granfem_test::granfem("run " + cfg + " --out " + out.string() + " --steps 3000 --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(out / "report.json");
  ASSERT_EQ(rep["status"], "ok");
  EXPECT_EQ(rep["scene"]["particles"], 72);
  // Solid fraction 0.50 as the validation cell (grain area / cell area; the
  // packing places all 72 grains of exactly that area: 1e-3 is the config's
  // 5-digit cell dimensions).
  EXPECT_NEAR(rep["scene"]["solid_fraction"].get<double>(), 0.50, 1e-3);
  // Touching: 22 asperities of radius d/2 tile the 6.7527 in period, pitch
  // 6.7527 / 22 in over d = 0.29854 in: 1.0281 (never below 1: no overlap).
  for (const char* w : {"bottom", "top"}) {
    const double ratio = rep["scene"]["asperities"][w]["pitch_over_asperity_diameter"].get<double>();
    EXPECT_NEAR(ratio, 6.7527 / 22 / 0.29854, 1e-4) << w;
    EXPECT_GE(ratio, 1.0) << w;
  }
  // e = 0.9 for both pairs, calibrated at the top wall's 1 m/s (the
  // calibration's tolerance, 1e-3).
  ASSERT_EQ(rep["contact"]["restitution"].size(), 2u);
  for (const auto& p : rep["contact"]["restitution"]) {
    EXPECT_NEAR(p["e"].get<double>(), 0.9, 1e-3) << p.dump();
    EXPECT_EQ(p["speed"].get<double>(), 1.0);
  }
  // Full FEM, the reference: no reduced model is within the fidelity
  // ladder's tolerance on this cell (bench/results/couette.md).
  EXPECT_EQ(rep["solver"]["fidelity"]["grains"]["fem"], 72);
  // U t / H: the top wall's 1 m/s over the gap 1.4927 in, at the time reached
  // (one rounding of each factor: 1e-15 relative).
  const double t = rep["solver"]["time_reached"].get<double>();
  EXPECT_NEAR(rep["solver"]["shear"]["strain_units"].get<double>(), t / (1.4927 * 0.0254), 1e-15 * t / 0.0379);
}

TEST(CliWallOutputs, TouchingAsperitiesWithARoughnessAreRefused) {
  TempDir d;
  const fs::path cfg =
      d.write("bad.json", tiny_with(R"({"scene": {"cell": {"bottom": {"touching_asperities": true}}}})"));
  const Result r = granfem_test::granfem("validate " + cfg.string(), d.path / "log");
  EXPECT_EQ(r.code, 2) << r.err;
  // tiny.json's bottom wall has roughness 1: refused, naming the key.
  EXPECT_NE(r.err.find("/scene/cell/bottom/touching_asperities"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("roughness must be 0"), std::string::npos) << r.err;
}

// --resume with wall loads and grain-centre profiles (the profile section's
// version 2 carries the per-sample grain records): killed after its second
// checkpoint and resumed, the run writes the uninterrupted run's bytes.
TEST(CliWallOutputs, ResumeKeepsWallLoadsAndGrainProfilesBitForBit) {
  TempDir d;
  const fs::path cfg = d.write("r.json", tiny_with(R"({"solver": {"t_end": "5 ms", "threads": 1},
      "outputs": {"plots": false, "histories": {"every": "0.05 ms", "walls": true},
                  "profiles": {"from": "0.2 ms", "every": "0.1 ms", "bins": 6, "by_grain_centre": true},
                  "checkpoints": {"every": "0.5 ms"}}})"));
  const fs::path ref = d.path / "ref", run = d.path / "run";
  ASSERT_EQ(
      granfem_test::granfem("run " + cfg.string() + " --out " + ref.string() + " --quiet", d.path / "log_ref").code, 0);
  // Kill it as soon as its second checkpoint is on disk.
  bool have = false;
  const int status = granfem_test::signal_at_checkpoint({"run", cfg.string(), "--out", run.string(), "--quiet"},
                                                        run / "checkpoints", "checkpoint_000010000", SIGKILL, have);
  ASSERT_TRUE(have) << "no checkpoint appeared";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed: the test proves nothing";
  const Result r =
      granfem_test::granfem("run " + cfg.string() + " --out " + run.string() + " --resume --quiet", d.path / "log_run");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(run / "report.json"), rref = read_json(ref / "report.json");
  EXPECT_GT(rep["solver"]["resumed_from_step"].get<std::int64_t>(), 0);  // a real restart
  for (const char* f : {"histories/walls.csv", "profiles/profiles.csv", "profiles/profiles_grains.csv"})
    EXPECT_TRUE(!read_text(ref / f).empty() && read_text(run / f) == read_text(ref / f)) << f;
  EXPECT_EQ(rep["walls"], rref["walls"]);
  EXPECT_EQ(rep["steadiness"], rref["steadiness"]);
}
