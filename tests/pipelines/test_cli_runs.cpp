// Runs through the real CLI on the tiny scene (tests/data/pipelines/tiny.json,
// 4 grains, 256 elements): the plan's skipping proven by counters, every
// requested output written by a --steps smoke run, report.json's contract,
// sweeps, nightly caching, and --resume after a killed run.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "cli_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

// Rows of a CSV (lines minus the header).
std::size_t csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += line.empty() ? 0 : 1;
  return n > 0 ? n - 1 : 0;
}

bool skipped(const json& report, const std::string& what) {
  for (const auto& s : report["stages"]["skipped"])
    if (s["what"] == what) return true;
  return false;
}

}  // namespace

TEST(CliRuns, HistoriesOnlyRunRecordsNoFramesCreatesNoGlContextAndEvaluatesVonMisesOnlyAtSamples) {
  TempDir d;
  const fs::path cfg = d.write("h.json", tiny_with(R"({"outputs": {"plots": false, "histories": {
      "every": "0.002 ms", "grains": [1], "von_mises": [{"element": 3}, {"grain_max": 1}, {"point": ["0.6 in", "0.3 in"]}]}}})"));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 300 --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(out / "report.json");
  ASSERT_EQ(rep["status"], "ok");
  const json& c = rep["counters"];
  EXPECT_EQ(c["frames_recorded"], 0);
  EXPECT_EQ(c["gl_contexts_created"], 0);
  EXPECT_EQ(c["encoders_opened"], 0);
  EXPECT_FALSE(fs::exists(out / "frames"));
  // Von Mises: exactly (samples) x (elements the samples look at): element 3
  // (1), grain 1's maximum (64), the element nearest a point (1) = 66 per
  // sample; the whole field (256 per evaluation) never.
  const std::size_t samples = csv_rows(out / "histories/von_mises.csv");
  ASSERT_GT(samples, 2u);
  EXPECT_EQ(c["history_von_mises_cost_per_sample"], 66);
  EXPECT_EQ(c["von_mises_evaluations"].get<std::int64_t>(), static_cast<std::int64_t>(66 * samples));
  // 300 steps, a sample every round(2e-6 s / dt) steps from step 0, and the last step.
  const double dt = rep["solver"]["dt"];
  const auto every = static_cast<std::size_t>(std::llround(2e-6 / dt));
  EXPECT_EQ(samples, 300 / every + 1 + (300 % every ? 1 : 0));
  for (const char* what : {"frames", "GL context", "movie encoder", "contact pair forces", "von Mises field"})
    EXPECT_TRUE(skipped(rep, what)) << what;
}

TEST(CliRuns, SmokeRunWritesEveryRequestedOutputAndTheReportContract) {
  TempDir d;
  const fs::path cfg = d.write("all.json", tiny_with(R"({"outputs": {
      "fringes": {"times": ["0.001 ms"]}, "force_chains": {}, "movie": {"frames": 4, "fps": 4},
      "histories": {"every": "0.002 ms", "grains": [0]}, "profiles": {"bins": 4}, "vtu": {},
      "checkpoints": {"every": "0.005 ms"}}})"));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 120 --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(out / "report.json");
  EXPECT_EQ(rep["status"], "ok");
  EXPECT_EQ(rep["granfem_version"], GRANFEM_VERSION);  // the project's one version
  // report.json's contract keys (docs/ARCHITECTURE.md, Contracts).
  for (const char* k : {"particles", "elements", "nodes", "solid_fraction"}) EXPECT_TRUE(rep["scene"].contains(k)) << k;
  for (const char* k : {"steps", "dt", "t_end", "wall_seconds", "ns_per_element_step"})
    EXPECT_TRUE(rep["solver"].contains(k)) << k;
  for (const char* k : {"kinetic", "internal", "hourglass", "contact", "friction_dissipated", "damping_dissipated",
                        "external_work", "balance_error"})
    EXPECT_TRUE(rep["energy"].contains(k)) << k;
  for (const char* k : {"max_penetration", "max_active_pairs"}) EXPECT_TRUE(rep["contact"].contains(k)) << k;
  EXPECT_TRUE(rep["stages"].contains("skipped"));
  EXPECT_EQ(rep["scene"]["particles"], 4);
  EXPECT_EQ(rep["scene"]["elements"], 256);
  EXPECT_EQ(rep["solver"]["steps"], 120);
  // Every listed output exists, and each kind asked for is there.
  bool png = false, chains = false, mp4 = false, vtu = false, pvd = false, ckpt = false, prof = false;
  for (const auto& o : rep["outputs"]) {
    const std::string p = o;
    EXPECT_TRUE(fs::exists(out / p)) << p;
    png |= p.rfind("fringes/", 0) == 0;
    chains |= p.rfind("force_chains/", 0) == 0;
    mp4 |= p == "movie.mp4";
    vtu |= p.size() > 4 && p.substr(p.size() - 4) == ".vtu";
    pvd |= p == "vtu/series.pvd";
    ckpt |= p.rfind("checkpoints/", 0) == 0;
    prof |= p == "profiles/profiles.csv";
  }
  EXPECT_TRUE(png && chains && mp4 && vtu && pvd && ckpt && prof);
  EXPECT_TRUE(fs::exists(out / "histories/energy.png"));
  EXPECT_TRUE(fs::exists(out / "profiles/velocity_profile.png"));
  // The CSV header names quantity and unit.
  const std::string energy = read_text(out / "histories/energy.csv");
  EXPECT_EQ(energy.substr(0, energy.find('\n')),
            "time [s],step [-],kinetic [J/m],internal [J/m],hourglass [J/m],contact [J/m],friction_dissipated [J/m],"
            "damping_dissipated [J/m],deactivation [J/m],external_work [J/m],balance_error [-]");
  EXPECT_EQ(rep["counters"]["gl_contexts_created"], 1);  // one context for the whole run
  EXPECT_EQ(rep["counters"]["encoders_opened"], 1);
  // No temporary file is left behind (every write is tmp + rename).
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(CliRuns, FailedRunStillLeavesReportWithTheError) {
  TempDir d;
  // A grain id beyond the scene's bodies is only known once the scene is built.
  const fs::path cfg = d.write("f.json", tiny_with(R"({"scene": {"packing": {"count": 0, "solid_fraction": 0.1},
                                                           "initial_velocity": {"mode": "rest"}},
      "outputs": {"histories": {"grains": [999]}}})"));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 10 --quiet", d.path / "log");
  EXPECT_EQ(r.code, 1) << r.err;
  const json rep = read_json(out / "report.json");
  // 0.1 of the 1.2 in x 0.6 in cell is 1.03 grains of 0.07 in^2: one grain.
  EXPECT_EQ(rep["scene"]["particles"], 1);
  EXPECT_EQ(rep["status"], "/outputs/histories/grains/0 = 999: must be a body id < 1 (the scene's body count)");
}

TEST(CliRuns, SweepGivesOneFolderPerValueAndOverlayFigures) {
  TempDir d;
  const fs::path cfg = d.write("s.json", tiny_with(R"({
      "sweep": {"key": ["/contact/friction/grain-grain", "/contact/friction/grain-wall"], "values": [0, 0.5], "name": "mu"},
      "outputs": {"histories": {"every": "0.002 ms"}, "profiles": {"bins": 4}}})"));
  const fs::path out = d.path / "out";
  const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 60 --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"mu=0", "mu=0.5"}) {
    EXPECT_EQ(read_json(out / f / "report.json")["status"], "ok") << f;
    const json c = read_json(out / f / "config.json");
    EXPECT_EQ(c["contact"]["friction"]["grain-wall"], c["contact"]["friction"]["grain-grain"]);
    EXPECT_FALSE(c.contains("sweep"));
  }
  EXPECT_EQ(read_json(out / "mu=0.5/config.json")["contact"]["friction"]["grain-grain"], 0.5);
  const json sweep = read_json(out / "sweep.json");
  EXPECT_EQ(sweep["runs"].size(), 2u);
  EXPECT_TRUE(fs::exists(out / "sweep_velocity_profile.png"));
  EXPECT_TRUE(fs::exists(out / "sweep_kinetic_energy.png"));
}

TEST(CliRuns, NightlyReSolvesNothingTheSecondTimeAndReRendersOnlyAfterARenderChange) {
  TempDir d;
  const std::string outputs =
      R"({"outputs": {"fringes": {"times": []}, "histories": {"every": "0.002 ms"}, "plots": false}})";
  d.write("cfg/_base.json", tiny_with(outputs));
  d.write("cfg/a.json", R"({"extends": "_base.json", "description": "a"})");
  d.write("cfg/sub/b.json", R"({"extends": "../_base.json", "description": "b", "scene": {"packing": {"seed": 3}}})");
  const fs::path out = d.path / "night";
  const std::string cmd = "nightly " + (d.path / "cfg").string() + " --out " + out.string() + " --steps 40 --quiet";

  Result r = granfem(cmd, d.path / "log1");
  ASSERT_EQ(r.code, 0) << r.err;
  json n = read_json(out / "nightly.json");
  EXPECT_EQ(n["configs"].size(), 2u);  // _base.json is a base, not a run
  EXPECT_EQ(n["granfem_version"], GRANFEM_VERSION);
  EXPECT_EQ(n["solved"], 2);
  EXPECT_TRUE(fs::exists(out / "a/report.json"));
  EXPECT_TRUE(fs::exists(out / "sub/b/report.json"));
  const std::string fringe_a = read_text(out / "a/fringes/fringe_000000040.png");
  ASSERT_FALSE(fringe_a.empty());

  r = granfem(cmd, d.path / "log2");
  ASSERT_EQ(r.code, 0) << r.err;
  n = read_json(out / "nightly.json");
  EXPECT_EQ(n["solved"], 0);
  EXPECT_EQ(n["solve_skipped"], 2);
  EXPECT_EQ(n["rendered"], 0);
  EXPECT_NE(r.err.find("a: ok; re-solve skipped: solver key"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("re-render skipped: render key"), std::string::npos) << r.err;

  // Only a render setting of a changes: a re-renders without re-solving; b is untouched.
  d.write("cfg/a.json", R"({"extends": "_base.json", "description": "a", "render": {"colormap": "viridis"}})");
  r = granfem(cmd, d.path / "log3");
  ASSERT_EQ(r.code, 0) << r.err;
  n = read_json(out / "nightly.json");
  EXPECT_EQ(n["solved"], 0);
  EXPECT_EQ(n["rendered"], 1);
  EXPECT_NE(r.err.find("a: ok; re-solve skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("re-rendered (render settings changed), solver results reused"), std::string::npos) << r.err;
  EXPECT_NE(read_text(out / "a/fringes/fringe_000000040.png"), fringe_a);  // new colour map, new image

  // A solver setting changes: that config re-solves.
  d.write("cfg/a.json",
          R"({"extends": "_base.json", "description": "a", "contact": {"friction": {"grain-grain": 0.5}}})");
  r = granfem(cmd, d.path / "log4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_json(out / "nightly.json")["solved"], 1);
  EXPECT_NE(r.err.find("solved: solver-relevant settings or granfem version changed"), std::string::npos) << r.err;
}

TEST(CliRuns, ResumeAfterAKilledRunMatchesTheUninterruptedRunBitForBit) {
  TempDir d;
  // 5 ms of the tiny scene (~76,000 steps at 1 thread) with a checkpoint every
  // 0.5 ms: long enough that the kill lands mid-run (checked below).
  const fs::path cfg = d.write("r.json", tiny_with(R"({"solver": {"t_end": "5 ms", "threads": 1},
      "outputs": {"plots": false, "histories": {"every": "0.05 ms", "grains": [0], "von_mises": [{"grain_max": 2}]},
                  "profiles": {"from": "0.2 ms", "every": "0.1 ms", "bins": 6},
                  "vtu": {"every": "2.5 ms"}, "checkpoints": {"every": "0.5 ms"}}})"));
  const fs::path ref = d.path / "ref", run = d.path / "run";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + ref.string() + " --quiet", d.path / "log_ref").code, 0);

  // Kill it as soon as its second checkpoint is on disk.
  bool have = false;
  const int status = granfem_test::signal_at_checkpoint({"run", cfg.string(), "--out", run.string(), "--quiet"},
                                                        run / "checkpoints", "checkpoint_000010000", SIGKILL, have);
  // Validity precondition: the run was really interrupted.
  ASSERT_TRUE(have) << "no checkpoint appeared";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed: the test proves nothing";
  ASSERT_FALSE(fs::exists(run / "report.json"));

  const Result r = granfem("run " + cfg.string() + " --out " + run.string() + " --resume --quiet", d.path / "log_run");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(run / "report.json");
  // A real restart, proven by counters: it continued from the checkpoint's
  // step and solved only the steps after it (none before was solved again).
  const std::int64_t from = rep["solver"]["resumed_from_step"].get<std::int64_t>();
  EXPECT_GT(from, 0);
  EXPECT_EQ(rep["solver"]["resume"]["restored_from_step"].get<std::int64_t>(), from);
  EXPECT_EQ(rep["solver"]["resume"]["steps_replayed"].get<std::int64_t>(), 0);
  EXPECT_EQ(rep["solver"]["resume"]["steps_solved"].get<std::int64_t>(),
            rep["solver"]["steps"].get<std::int64_t>() - from);
  EXPECT_EQ(rep["solver"]["steps"], read_json(ref / "report.json")["solver"]["steps"]);
  // ... and the uninterrupted run solved all of them itself.
  EXPECT_EQ(read_json(ref / "report.json")["solver"]["resume"]["steps_solved"], rep["solver"]["steps"]);
  for (const char* f : {"histories/energy.csv", "histories/von_mises.csv", "histories/grain_kinetic_energy.csv",
                        "profiles/profiles.csv", "vtu/series.pvd"})
    EXPECT_TRUE(!read_text(ref / f).empty() && read_text(run / f) == read_text(ref / f))
        << f;  // bitwise (17-digit CSVs)
  // The final state: the last VTU and the last checkpoint, byte for byte.
  const json rref = read_json(ref / "report.json");
  EXPECT_EQ(rep["energy"], rref["energy"]);
  EXPECT_EQ(rep["outputs"], rref["outputs"]);  // restored outputs list + the new ones, in run order
  int compared = 0;
  for (const auto& o : rref["outputs"]) {
    const std::string p = o;
    if (p.rfind("checkpoints/", 0) == 0 || p.rfind("vtu/", 0) == 0) {
      EXPECT_EQ(read_text(run / p), read_text(ref / p)) << p;
      ++compared;
    }
  }
  EXPECT_GE(compared, 10 + 2);  // 10 checkpoints (every 0.5 ms of 5 ms) and 2 VTU files at least
}

// Jumps between contacts (solver.activity.jumps) skip the steps in
// which no grain is active, and must change nothing else: the histories,
// sampled on the same steps, are the same bytes as without jumps (17-digit
// CSVs), in fewer steps taken. The tiny scene's two grains launched at 1 m/s
// collide with each other and the walls ~100 times in 20 ms, sleeping between.
TEST(CliRuns, JumpsBetweenContactsGiveTheSameHistoriesBitForBitInFewerSteps) {
  TempDir d;
  const std::string base =
      R"({"scene": {"initial_velocity": {"mode": "k_grains", "count": 2, "vx": "1 m/s", "vy": "0.3 m/s"}},
      "outputs": {"plots": false, "histories": {"every": "0.05 ms", "grains": [0], "von_mises": [{"grain_max": 0}]}},
      "solver": {"t_end": "20 ms", "threads": 1, "activity": {"enabled": true, "jumps": )";
  const fs::path with = d.write("with.json", tiny_with(base + "true}}}"));
  const fs::path without = d.write("without.json", tiny_with(base + "false}}}"));
  ASSERT_EQ(granfem("run " + with.string() + " --out " + (d.path / "with").string() + " --quiet", d.path / "l1").code,
            0);
  ASSERT_EQ(
      granfem("run " + without.string() + " --out " + (d.path / "without").string() + " --quiet", d.path / "l2").code,
      0);
  const json a = read_json(d.path / "with" / "report.json"), b = read_json(d.path / "without" / "report.json");
  // Preconditions: grains slept and woke (collisions happened), and jumps happened.
  ASSERT_GT(b["counters"]["wakes"].get<int>(), 10);
  ASSERT_GT(a["counters"]["jumps"].get<int>(), 0);
  EXPECT_EQ(b["counters"]["jumps"], 0);
  EXPECT_EQ(a["solver"]["steps"], b["solver"]["steps"]);
  // Fewer steps taken: the grains sleep most of the time (measured 68,223 of 260,873).
  EXPECT_LT(a["counters"]["steps_taken"].get<std::int64_t>(), b["solver"]["steps"].get<std::int64_t>() / 2);
  EXPECT_EQ(a["counters"]["wakes"], b["counters"]["wakes"]);
  for (const char* f : {"histories/energy.csv", "histories/von_mises.csv", "histories/grain_kinetic_energy.csv"})
    EXPECT_TRUE(!read_text(d.path / "without" / f).empty() &&
                read_text(d.path / "with" / f) == read_text(d.path / "without" / f))
        << f;
  EXPECT_EQ(a["energy"], b["energy"]);
}

TEST(CliRuns, MassScalingKindAndAddedMassAreInTheReport) {
  // Selective and uniform scaling to 2e-7 s (the tiny scene's natural step is
  // ~7.7e-8 s): the step is the target (the contact bound uses the scaled
  // masses), the kind and the added mass are reported. Added mass: uniform
  // (2e-7 / (0.9 x stable))^2 - 1 ~ 5.8; selective the same less the rigid
  // modes' share, trace(M P) / trace(M) ~ 2 % (tests/unit/test_selective_mass_scaling.cpp).
  for (const std::string kind : {"selective", "uniform"}) {
    TempDir d;
    const fs::path cfg = d.write(
        "m.json", tiny_with(R"({"solver": {"mass_scaling": {"kind": ")" + kind + R"(", "dt_target": "2e-7 s"}}})"));
    const fs::path out = d.path / "out";
    const Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --steps 10 --quiet", d.path / "log");
    ASSERT_EQ(r.code, 0) << r.err;
    const json rep = read_json(out / "report.json");
    EXPECT_EQ(rep["status"], "ok");
    EXPECT_EQ(rep["solver"]["mass_scaling"], kind);
    EXPECT_NEAR(rep["solver"]["dt"].get<double>(), 2e-7, 1e-12 * 2e-7);
    const double added = rep["solver"]["added_mass_fraction"].get<double>();
    EXPECT_GT(added, 3.0) << kind;
    EXPECT_LT(added, 10.0) << kind;
  }
}

// --resume refuses, loudly, a checkpoint it cannot continue bitwise: one of
// another config (solver key), a replay-era (version 1) file; and resuming a
// finished run restores its last checkpoint and solves only the steps after it.
TEST(CliRuns, ResumeRefusesACheckpointOfAnotherConfigOrTheOldFormat) {
  TempDir d;
  const fs::path cfg =
      d.write("c.json", tiny_with(R"({"outputs": {"plots": false, "checkpoints": {"every": "0.002 ms"}}})"));
  const fs::path run = d.path / "run";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + run.string() + " --steps 120 --quiet", d.path / "log1").code,
            0);
  const json first = read_json(run / "report.json");
  const std::int64_t steps = first["solver"]["steps"];
  ASSERT_EQ(steps, 120);

  // The run is complete: a resume restores its last checkpoint (before the
  // last step: checkpoints fall on their interval only), solves the steps
  // after it and ends with the same ledger, bit for bit.
  Result r =
      granfem("run " + cfg.string() + " --out " + run.string() + " --steps 120 --resume --quiet", d.path / "log2");
  ASSERT_EQ(r.code, 0) << r.err;
  json rep = read_json(run / "report.json");
  const std::int64_t from = rep["solver"]["resume"]["restored_from_step"];
  EXPECT_GT(from, 0);
  EXPECT_EQ(rep["solver"]["resume"]["steps_solved"].get<std::int64_t>(), steps - from);
  EXPECT_EQ(rep["solver"]["resume"]["steps_replayed"], 0);
  EXPECT_EQ(rep["energy"], first["energy"]);

  // Another config (a solver setting changed) in the same folder: refused.
  const fs::path other =
      d.write("o.json", tiny_with(R"({"outputs": {"plots": false, "checkpoints": {"every": "0.002 ms"}},
      "contact": {"friction": {"grain-grain": 0.5}}})"));
  r = granfem("run " + other.string() + " --out " + run.string() + " --steps 120 --resume --quiet", d.path / "log3");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(read_json(run / "report.json")["status"].get<std::string>().find("checkpoint of another config"),
            std::string::npos)
      << read_json(run / "report.json")["status"];

  // A version-1 file (the replay era, no solver state): refused, saying so.
  fs::path latest;
  for (const auto& e : fs::directory_iterator(run / "checkpoints"))
    if (e.path().filename() > latest.filename()) latest = e.path();
  std::string bytes = read_text(latest);
  ASSERT_EQ(bytes.substr(0, 8), "GFEMCKP2");
  bytes[7] = '1';
  { std::ofstream(latest, std::ios::binary) << bytes; }
  r = granfem("run " + cfg.string() + " --out " + run.string() + " --steps 120 --resume --quiet", d.path / "log4");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(read_json(run / "report.json")["status"].get<std::string>().find("version-1 checkpoint"), std::string::npos)
      << read_json(run / "report.json")["status"];
}

// A checkpoint written at two threads resumes at one to the bytes of the
// uninterrupted two-thread run: every sum of the step is taken over pieces
// of work that do not depend on the thread count, whichever thread took them.
// The scene is dense enough in work for the parallel loops to take their
// team (40 grains, 2,560 elements, all active: above the 2,048-element
// floor); the reference's report proves that they did.
TEST(CliRuns, ACheckpointWrittenAtTwoThreadsResumesAtOneToTheSameBytes) {
  TempDir d;
  const fs::path cfg = d.write("r.json", tiny_with(R"({
      "scene": {"cell": {"length": "6 in", "gap": "1.7 in"}, "packing": {"count": 40, "seed": 3},
                "initial_velocity": {"count": 12}},
      "solver": {"t_end": "1 ms", "activity": {"enabled": false}},
      "outputs": {"plots": false, "histories": {"every": "0.02 ms", "grains": [0], "von_mises": [{"grain_max": 1}]},
                  "checkpoints": {"every": "0.25 ms"}}})"));
  const fs::path ref = d.path / "ref", run = d.path / "run";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + ref.string() + " --threads 2 --quiet", d.path / "log_ref").code,
            0);
  const json rref = read_json(ref / "report.json");
  ASSERT_EQ(rref["solver"]["threads"], 2);
  ASSERT_GT(rref["solver"]["parallel_loops"]["team_calls"].get<std::int64_t>(), 0) << "no team: the test proves nothing";

  bool sent = false;
  const int status = granfem_test::signal_at_checkpoint(
      {"run", cfg.string(), "--out", run.string(), "--threads", "2", "--quiet"}, run / "checkpoints", "checkpoint_",
      SIGTERM, sent);
  ASSERT_TRUE(sent) << "no checkpoint appeared";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3) << "the run was not interrupted: the test proves nothing";

  const Result r =
      granfem("run " + cfg.string() + " --out " + run.string() + " --threads 1 --resume --quiet", d.path / "log_run");
  ASSERT_EQ(r.code, 0) << r.err;
  const json rep = read_json(run / "report.json");
  EXPECT_EQ(rep["solver"]["threads"], 1);
  EXPECT_GT(rep["solver"]["resume"]["restored_from_step"].get<std::int64_t>(), 0);
  EXPECT_EQ(rep["energy"], rref["energy"]);
  for (const char* f : {"histories/energy.csv", "histories/von_mises.csv", "histories/grain_kinetic_energy.csv",
                        "histories/cell_kinetic_energy.csv"})
    EXPECT_TRUE(!read_text(ref / f).empty() && read_text(run / f) == read_text(ref / f)) << f;  // 17-digit CSVs
  int compared = 0;
  for (const auto& o : rref["outputs"]) {
    const std::string p = o;
    if (p.rfind("checkpoints/", 0) != 0) continue;
    EXPECT_EQ(read_text(run / p), read_text(ref / p)) << p;
    ++compared;
  }
  EXPECT_EQ(compared, 4);  // every 0.25 ms of 1 ms
}
