// SIGTERM and SIGINT end a run gracefully (pipelines/run/interrupt.hpp): the
// step in progress is finished, a checkpoint and report.json ("interrupted")
// are written, the exit code is 3, and --resume continues from that
// checkpoint to the same bytes as the uninterrupted run. The nightly stops
// with the run the signal reached and says which runs it interrupted.
#include <signal.h>

#include <chrono>
#include <thread>

#include "cli_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

// 5 ms of the tiny scene (~65,000 steps at 1 thread) with a checkpoint every
// 0.5 ms: the signal, sent once the first checkpoint is on disk, lands mid-run.
const char* long_run = R"({"solver": {"t_end": "5 ms", "threads": 1},
    "outputs": {"plots": false, "histories": {"every": "0.05 ms", "grains": [0], "von_mises": [{"grain_max": 2}]},
                "profiles": {"from": "0.2 ms", "every": "0.1 ms", "bins": 6},
                "vtu": {"every": "2.5 ms"}, "checkpoints": {"every": "0.5 ms"}}})";

// Starts `granfem ARGS...` as a child, sends `sig` as soon as a checkpoint
// exists under `watch`, and returns the child's wait status.
int run_and_signal(const std::vector<std::string>& args, const fs::path& watch, int sig, bool& sent) {
  return signal_at_checkpoint(args, watch, "", sig, sent);
}

}  // namespace

TEST(CliInterrupt, SigtermWritesACheckpointAndResumeGivesTheSameBytes) {
  TempDir d;
  const fs::path cfg = d.write("r.json", tiny_with(long_run));
  const fs::path ref = d.path / "ref", run = d.path / "run";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + ref.string() + " --quiet", d.path / "log_ref").code, 0);

  bool sent = false;
  const int status =
      run_and_signal({"run", cfg.string(), "--out", run.string(), "--quiet"}, run / "checkpoints", SIGTERM, sent);
  ASSERT_TRUE(sent) << "no checkpoint appeared";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping gracefully";
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const json rep = read_json(run / "report.json");
  EXPECT_EQ(rep["status"], "interrupted");
  EXPECT_EQ(rep["interrupted"]["signal"], "SIGTERM");
  const std::int64_t step = rep["interrupted"]["step"];
  const std::int64_t last = read_json(ref / "report.json")["solver"]["steps"];
  // Validity precondition: stopped mid-run (neither at the start nor at the end).
  ASSERT_GT(step, 0);
  ASSERT_LT(step, last) << "the run finished before the signal: the test proves nothing";
  const std::string ckpt = rep["interrupted"]["checkpoint"];
  EXPECT_TRUE(fs::exists(run / ckpt)) << ckpt;
  // How far it got and how the balance stood there: the solver's time and
  // the ledger of its last energy pass, a balance error at most the
  // uninterrupted run's alarm (it did not stop on one).
  EXPECT_EQ(rep["solver"]["steps"].get<std::int64_t>(), step);
  ASSERT_TRUE(rep["energy"].is_object()) << rep.dump();
  EXPECT_TRUE(rep["energy"]["balance_error"].is_number()) << rep["energy"].dump();
  EXPECT_LT(rep["energy"]["balance_error"].get<double>(), 0.05);
  const auto& outs = rep["outputs"];
  EXPECT_NE(std::find(outs.begin(), outs.end(), ckpt), outs.end()) << "report.json does not list " << ckpt;
  for (const auto& o : outs) EXPECT_TRUE(fs::exists(run / o.get<std::string>())) << o;
  EXPECT_EQ(read_json(run / "solve.json")["status"].get<std::string>().rfind("interrupted by SIGTERM at step ", 0), 0u);

  const Result r = granfem("run " + cfg.string() + " --out " + run.string() + " --resume --quiet", d.path / "log_run");
  ASSERT_EQ(r.code, 0) << r.err;
  const json res = read_json(run / "report.json");
  EXPECT_EQ(res["solver"]["resumed_from_step"].get<std::int64_t>(), step);  // from the signal's checkpoint
  EXPECT_EQ(res["solver"]["resume"]["steps_solved"].get<std::int64_t>(), last - step);
  const json rref = read_json(ref / "report.json");
  EXPECT_EQ(res["energy"], rref["energy"]);
  EXPECT_EQ(res["outputs"], rref["outputs"]);
  int compared = 0;
  for (const auto& o : rref["outputs"]) {
    const std::string p = o;
    if (p == "report.json") continue;  // wall-clock times
    EXPECT_EQ(read_text(run / p), read_text(ref / p)) << p;
    ++compared;
  }
  EXPECT_GE(compared, 10 + 2 + 4);  // 10 checkpoints, 2 VTU files, histories and profiles at least
}

// One run after another (--jobs 1; side by side: test_nightly_jobs).
TEST(CliInterrupt, NightlyStopsAndRecordsTheInterruptedRun) {
  TempDir d;
  d.write("configs/a.json", tiny_with(long_run));
  d.write("configs/b.json", tiny_with(R"({"solver": {"t_end": "0.1 ms"}})"));
  const fs::path out = d.path / "out";
  bool sent = false;
  const int status = run_and_signal({"nightly", (d.path / "configs").string(), "--out", out.string(), "--quiet", "--jobs", "1"},
                                    out / "a" / "checkpoints", SIGINT, sent);
  ASSERT_TRUE(sent) << "no checkpoint appeared";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const json n = read_json(out / "nightly.json");
  EXPECT_EQ(n["interrupted"]["signal"], "SIGINT");
  EXPECT_EQ(n["interrupted"]["runs"], json::array({"a"}));
  ASSERT_EQ(n["interrupted"]["not_started"].size(), 1u);
  EXPECT_EQ(fs::path(n["interrupted"]["not_started"][0].get<std::string>()).filename(), "b.json");
  EXPECT_EQ(n["configs"][0]["status"], "interrupted");
  EXPECT_EQ(n["solved"], 0);  // the interrupted run is neither solved nor a cache hit
  EXPECT_EQ(n["solve_skipped"], 0);
  EXPECT_EQ(read_json(out / "a" / "report.json")["status"], "interrupted");
  EXPECT_FALSE(fs::exists(out / "b"));
}
