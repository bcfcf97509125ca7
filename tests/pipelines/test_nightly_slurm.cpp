// The nightly through a real Slurm cluster: a single node (slurmctld, slurmd
// and munged on this machine) started by scripts/slurm_local.sh in a
// temporary folder. A night of one config and a two-value sweep is one job
// array of three tasks, its outputs the bytes of `--scheduler local` (timing
// fields aside), a second night re-solves nothing, and a failing run is named
// with a non-zero exit code. Where the cluster cannot start the test fails
// with the script's reason: it never skips. A task whose node fails is
// retried once and resumes to the same bytes, one past its time limit is
// retried once, resuming from its checkpoint; a signal to a nightly waiting
// on Slurm cancels the array and names the runs it stopped.
#include <unistd.h>

#include <cstdlib>
#include <functional>

#include "nightly_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

// A cluster for the lifetime of the object; stopped (daemons killed) on exit.
struct SlurmCluster {
  fs::path dir;
  std::string conf;
  std::string start_log;
  bool up = false;
  explicit SlurmCluster(const fs::path& d) : dir(d) {
    const fs::path log = d.parent_path() / "slurm_start.log";
    const std::string cmd = std::string(GRANFEM_SOURCE_DIR) + "/scripts/slurm_local.sh start " + d.string() + " > " +
                            log.string() + " 2>&1";
    up = std::system(cmd.c_str()) == 0;
    start_log = read_text(log);
    conf = (d / "slurm.conf").string();
    if (up) ::setenv("SLURM_CONF", conf.c_str(), 1);
  }
  // This machine's node name (slurm_local.sh: `hostname -s`).
  static std::string node() {
    char h[256] = {};
    ::gethostname(h, sizeof h - 1);
    const std::string s = h;
    return s.substr(0, s.find('.'));
  }
  ~SlurmCluster() {
    const std::string cmd = std::string(GRANFEM_SOURCE_DIR) + "/scripts/slurm_local.sh stop " + dir.string();
    [[maybe_unused]] const int rc = std::system(cmd.c_str());
  }
};

}  // namespace

TEST(NightlySlurm, OneJobArrayOfThreeTasksGivesTheLocalBytesReSolvesNothingTheSecondTimeAndNamesAFailedRun) {
  TempDir d;
  const SlurmCluster cluster(d.path / "cluster");
  ASSERT_TRUE(cluster.up) << "the single-node Slurm cluster did not start: " << cluster.start_log;

  // One plain config and one two-value friction sweep: three runs, 300 steps
  // each, with a fringe image, histories and their plots.
  const std::string outputs =
      R"({"outputs": {"fringes": {"times": []}, "histories": {"every": "0.002 ms"}, "plots": true}})";
  d.write("cfg/_base.json", tiny_with(outputs));
  d.write("cfg/a.json", R"({"extends": "_base.json", "description": "a"})");
  d.write("cfg/b.json", R"({"extends": "_base.json", "description": "b", "scene": {"packing": {"seed": 3}},
      "sweep": {"key": "/contact/friction/grain-grain", "values": [0.25, 0.5], "name": "mu"}})");
  const fs::path local = d.path / "local", slurm = d.path / "slurm";
  const std::string args = (d.path / "cfg").string() + " --steps 300 --quiet";

  Result r = granfem("nightly " + args + " --out " + local.string(), d.path / "log_local");
  ASSERT_EQ(r.code, 0) << r.err;
  r = granfem("nightly " + args + " --out " + slurm.string() + " --scheduler slurm", d.path / "log_slurm");
  ASSERT_EQ(r.code, 0) << r.err;
  // One array, three tasks, each with its log.
  const json job = read_json(slurm / ".nightly/slurm/job.json");
  ASSERT_EQ(job["job_ids"].size(), 1u) << job.dump();
  EXPECT_EQ(job["indices"][0], json::array({0, 1, 2}));
  EXPECT_FALSE(job["retried"].get<bool>());
  EXPECT_NE(r.err.find("'--array=0,1,2'"), std::string::npos) << r.err;
  const std::string id = job["job_ids"][0];
  for (int i = 0; i < 3; ++i) {
    const fs::path log = slurm / ".nightly/slurm" / (id + "_" + std::to_string(i) + ".log");
    ASSERT_TRUE(fs::exists(log)) << log;
    EXPECT_NE(read_text(log).find(": ok; solved: no cached results"), std::string::npos) << read_text(log);
  }
  const json n = read_json(slurm / "nightly.json");
  EXPECT_EQ(n["solved"], 3);
  EXPECT_EQ(n["rendered"], 3);
  expect_same_outputs(local, slurm);

  // The second night, submitted without waiting and gathered later: every
  // run's cache is current on the shared folder, nothing is solved or drawn.
  r = granfem("nightly " + args + " --out " + slurm.string() + " --scheduler slurm --no-wait", d.path / "log_2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("granfem nightly --collect"), std::string::npos) << r.err;
  r = granfem("nightly --collect " + slurm.string(), d.path / "log_2c");
  ASSERT_EQ(r.code, 0) << r.err;
  const json n2 = read_json(slurm / "nightly.json");
  EXPECT_EQ(n2["solved"], 0);
  EXPECT_EQ(n2["solve_skipped"], 3);
  EXPECT_EQ(n2["rendered"], 0);

  // A run that fails by itself (a requested step far above the stable one):
  // named, the night's exit code is 1, not retried (its task left a result:
  // the run ended, not its node); the other runs stay current.
  d.write("cfg/c.json", R"({"extends": "_base.json", "description": "c", "solver": {"dt_fixed": "1 s"}})");
  r = granfem("nightly " + args + " --out " + slurm.string() + " --scheduler slurm", d.path / "log_3");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("granfem nightly: 1 run(s) failed: c\n"), std::string::npos) << r.err;
  const json n3 = read_json(slurm / "nightly.json");
  ASSERT_EQ(n3["configs"].size(), 3u);
  EXPECT_EQ(n3["configs"][2]["status"], "failed");
  EXPECT_NE(n3["configs"][2]["runs"][0]["status"].get<std::string>().find("exceeds the stable step"),
            std::string::npos);
  EXPECT_EQ(n3["configs"][0]["status"], "ok");
  EXPECT_EQ(n3["solved"], 0);
  const json job3 = read_json(slurm / ".nightly/slurm/job.json");
  EXPECT_EQ(job3["job_ids"].size(), 1u) << job3.dump();
  EXPECT_FALSE(job3["retried"].get<bool>());
  EXPECT_EQ(r.err.find("submitting them once more"), std::string::npos) << r.err;
}

// A night of one long run through Slurm whose task is made to end outside
// its run once its first checkpoint is on disk (end_task, given the task's
// job id), until Slurm shows `state` (at most wait_seconds); then
// after_state(the nightly's pid), if given, before the nightly's end. [out] code: the nightly's exit code;
// err: its log. Returns whether the task ran and ended so.
bool night_with_a_task_ended(const TempDir& d, const fs::path& out,
                             const std::function<void(const std::string&)>& end_task, const std::string& state,
                             int& code, std::string& err, int wait_seconds = 90,
                             const std::function<void(pid_t)>& after_state = nullptr) {
  const pid_t night =
      start_granfem({"nightly", (d.path / "cfg").string(), "--out", out.string(), "--scheduler", "slurm", "--quiet"},
                    d.path / "log_slurm");
  const bool running = wait_until([&] { return has_checkpoint(out / "long/checkpoints"); }, 120);
  if (running) end_task(read_json(out / ".nightly/slurm/job.json")["job_ids"][0].get<std::string>() + "_0");
  const bool ended =
      running &&
      wait_until([&] { return shell_output("scontrol -o show job").find("JobState=" + state) != std::string::npos; },
                 wait_seconds);
  if (shell_output("sinfo -h -n " + SlurmCluster::node() + " -o %T").find("down") != std::string::npos)
    shell_output("scontrol update NodeName=" + SlurmCluster::node() + " State=RESUME");
  if (ended && after_state) after_state(night);
  code = exit_code_of(night);
  err = read_text(d.path / "log_slurm");
  if (!ended) err += "\nscontrol: " + shell_output("scontrol -o show job");
  return ended;
}

// What every retried night shows: two arrays, the night's and the retry's,
// the retry resuming the run to its end.
void expect_retried_once_and_resumed(const fs::path& out, const std::string& err) {
  const json job = read_json(out / ".nightly/slurm/job.json");
  ASSERT_EQ(job["job_ids"].size(), 2u) << job.dump();
  EXPECT_TRUE(job["retried"].get<bool>());
  EXPECT_EQ(job["indices"][1], json::array({0}));
  EXPECT_NE(err.find("1 task(s) ended outside their run (node failure, time limit): submitting them once more"),
            std::string::npos)
      << err;
  const std::string retry_log = read_text(out / ".nightly/slurm" / (job["job_ids"][1].get<std::string>() + "_0.log"));
  EXPECT_NE(retry_log.find("long: ok; solved (--resume)"), std::string::npos) << retry_log;
  const json n = read_json(out / "nightly.json");
  EXPECT_EQ(n["configs"][0]["status"], "ok");
  EXPECT_EQ(n["solved"], 1);
  EXPECT_GT(read_json(out / "long/report.json")["solver"]["resumed_from_step"].get<long long>(), 0);
}

TEST(NightlySlurm, ATaskWhoseNodeFailsIsRetriedOnceAndResumesToTheBytesOfTheLocalNight) {
  TempDir d;
  const SlurmCluster cluster(d.path / "cluster");
  ASSERT_TRUE(cluster.up) << "the single-node Slurm cluster did not start: " << cluster.start_log;
  d.write("cfg/long.json", tiny_with(kLongRun));
  const fs::path local = d.path / "local", slurm = d.path / "slurm";
  Result r =
      granfem("nightly " + (d.path / "cfg").string() + " --out " + local.string() + " --quiet", d.path / "log_local");
  ASSERT_EQ(r.code, 0) << r.err;

  // The node fails under the running task (its first checkpoint is on disk):
  // `scontrol update State=DOWN` is what slurmctld does to a node that stops
  // answering, and the task ends NODE_FAIL, its run stopped mid-way. The node
  // comes back (slurm_local.sh's ReturnToService=2 returns it once slurmd
  // registers; RESUME where it is still down) for the retry to run on.
  int code = 0;
  const bool failed = night_with_a_task_ended(
      d, slurm,
      [](const std::string&) {
        shell_output("scontrol update NodeName=" + SlurmCluster::node() + " State=DOWN Reason=granfem-test");
      },
      "NODE_FAIL", code, r.err);
  ASSERT_TRUE(failed) << "the task did not end NODE_FAIL: " << r.err;
  ASSERT_EQ(code, 0) << r.err;
  expect_retried_once_and_resumed(slurm, r.err);
  // The resumed run wrote the bytes of the uninterrupted one (checkpoints,
  // histories, report and solve stamp, the resume bookkeeping aside). At
  // most one file more: the checkpoint the first attempt wrote at the step
  // Slurm's SIGTERM stopped it, between two scheduled ones; none when the
  // first attempt ended without writing one (once in six runs on the idle
  // VM; the retry then resumes from the last scheduled checkpoint, which
  // expect_retried_once_and_resumed has checked).
  std::vector<fs::path> extra;
  for (const auto& e : fs::directory_iterator(slurm / "long/checkpoints"))
    if (!fs::exists(local / "long/checkpoints" / e.path().filename())) extra.push_back(e.path());
  ASSERT_LE(extra.size(), 1u);
  for (const fs::path& p : extra) {
    EXPECT_EQ(p.extension(), ".ckpt");
    fs::remove(p);
  }
  expect_same_outputs(local, slurm, true);
}

// A task that outlives its time limit: Slurm ends it TIMEOUT (SIGTERM, then
// KillWait later SIGKILL: the run writes its checkpoint on the first), and
// the night submits it once more, resuming. The limit is lowered under the
// running task to Slurm's smallest, one minute (`scontrol update
// TimeLimit=1`, as an operator would; slurmctld enforces limits on a periodic
// check, up to about 30 s late), for a run of over 3 minutes alone: it is past
// its limit before it can end at any load. Once the retry has resumed and
// written a checkpoint of its own the night is stopped (SIGTERM: the path
// the signal test checks), so the test does not wait out the run.
TEST(NightlySlurm, ATaskPastItsTimeLimitIsRetriedOnceResumingFromItsCheckpoint) {
  TempDir d;
  const SlurmCluster cluster(d.path / "cluster");
  ASSERT_TRUE(cluster.up) << "the single-node Slurm cluster did not start: " << cluster.start_log;
  d.write("cfg/long.json", tiny_with(R"({"solver": {"t_end": "3000 ms", "threads": 1},
      "outputs": {"plots": false, "histories": {"every": "0.05 ms"}, "checkpoints": {"every": "1 ms"}}})"));
  const fs::path out = d.path / "slurm", job_file = out / ".nightly/slurm/job.json";
  const auto checkpoints = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(out / "long/checkpoints")) n += e.path().extension() == ".ckpt";
    return n;
  };
  std::size_t at_timeout = 0;
  bool resumed = false;
  int code = 0;
  std::string err;
  const bool timed_out = night_with_a_task_ended(
      d, out, [](const std::string& task) { shell_output("scontrol update JobId=" + task + " TimeLimit=1"); },
      "TIMEOUT", code, err, 180,
      [&](pid_t night) {
        // The retry: a second array, its run past the first attempt's checkpoints.
        at_timeout = checkpoints();
        resumed =
            wait_until([&] { return read_json(job_file)["job_ids"].size() == 2 && checkpoints() > at_timeout; }, 120);
        ::kill(night, SIGTERM);
      });
  ASSERT_TRUE(timed_out) << "the task did not end TIMEOUT: " << err;
  ASSERT_TRUE(resumed) << "no retry wrote a checkpoint: " << err;
  EXPECT_EQ(code, 3) << err;  // stopped by the test's SIGTERM
  const json job = read_json(job_file);
  EXPECT_TRUE(job["retried"].get<bool>());
  EXPECT_EQ(job["indices"][1], json::array({0}));
  EXPECT_NE(err.find("1 task(s) ended outside their run (node failure, time limit): submitting them once more"),
            std::string::npos)
      << err;
  // The first attempt: Slurm cancelled it for its limit and the run stopped on
  // its SIGTERM with a checkpoint; the retry resumed from the checkpoints
  // (stopped in turn by the night's cancel, "interrupted" again).
  const auto log_of = [&](std::size_t k) {
    return read_text(out / ".nightly/slurm" / (job["job_ids"][k].get<std::string>() + "_0.log"));
  };
  EXPECT_NE(log_of(0).find("DUE TO TIME LIMIT"), std::string::npos) << log_of(0);
  EXPECT_NE(log_of(0).find("long: interrupted; solved: no cached results"), std::string::npos) << log_of(0);
  EXPECT_NE(log_of(1).find("long: interrupted; solved (--resume)"), std::string::npos) << log_of(1);
}

TEST(NightlySlurm, ASignalToTheNightlyCancelsTheArrayAndNamesTheRunsItStoppedAndThoseItKeptFromStarting) {
  TempDir d;
  const SlurmCluster cluster(d.path / "cluster");
  ASSERT_TRUE(cluster.up) << "the single-node Slurm cluster did not start: " << cluster.start_log;
  d.write("cfg/a.json", tiny_with(kRunToInterrupt));
  d.write("cfg/b.json", tiny_with(kRunToInterrupt));
  const fs::path out = d.path / "night";
  // Each task asks for every core of the node: a runs, b waits for it.
  const std::string cores = std::to_string(::sysconf(_SC_NPROCESSORS_ONLN));
  const pid_t night = start_granfem({"nightly", (d.path / "cfg").string(), "--out", out.string(), "--scheduler",
                                     "slurm", "--cpus-per-task", cores, "--quiet"},
                                    d.path / "log");
  const bool running = wait_until([&] { return has_checkpoint(out / "a/checkpoints"); }, 120);
  if (running) ::kill(night, SIGTERM);
  const int code = exit_code_of(night);
  const std::string err = read_text(d.path / "log");
  ASSERT_TRUE(running) << err;
  EXPECT_EQ(code, 3) << err;  // run::exit_interrupted
  EXPECT_NE(err.find("granfem nightly: SIGTERM: cancelled Slurm job(s)"), std::string::npos) << err;
  const json job = read_json(out / ".nightly/slurm/job.json");
  // No task of the array is left queued or running.
  EXPECT_EQ(shell_output("squeue -h -j " + job["job_ids"][0].get<std::string>()), "");
  const json n = read_json(out / "nightly.json");
  EXPECT_EQ(n["interrupted"]["signal"], "SIGTERM");
  EXPECT_EQ(n["interrupted"]["runs"], json::array({"a"}));
  EXPECT_EQ(n["interrupted"]["runs_not_started"], json::array({"b"}));
  ASSERT_EQ(n["interrupted"]["not_started"].size(), 1u);
  EXPECT_EQ(fs::path(n["interrupted"]["not_started"][0].get<std::string>()).filename(), "b.json");
  EXPECT_EQ(n["configs"][0]["status"], "interrupted");
  // a stopped with a checkpoint (Slurm passed SIGTERM on): --resume continues it.
  const json rep = read_json(out / "a/report.json");
  EXPECT_EQ(rep["status"], "interrupted");
  EXPECT_EQ(rep["interrupted"]["signal"], "SIGTERM");
  EXPECT_FALSE(fs::exists(out / "b/report.json"));
  // The page says so at the top.
  const std::string page = read_text(out / "index.html");
  EXPECT_NE(page.find("id=\"interrupted\""), std::string::npos);
  EXPECT_NE(page.find("<li class=\"interrupted-run\">a</li>"), std::string::npos);
  EXPECT_NE(page.find("<li class=\"not-started-run\">b</li>"), std::string::npos);
}
