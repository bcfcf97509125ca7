// The nightly through a real Slurm cluster: a single node (slurmctld, slurmd
// and munged on this machine) started by scripts/slurm_local.sh in a
// temporary folder. A night of one config and a two-value sweep is one job
// array of three tasks, its outputs the bytes of `--scheduler local` (timing
// fields aside), a second night re-solves nothing, and a failing run is named
// with a non-zero exit code. Where the cluster cannot start the test fails
// with the script's reason: it never skips.
#include <cstdlib>
#include <regex>
#include <set>

#include "cli_helpers.hpp"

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
  ~SlurmCluster() {
    const std::string cmd = std::string(GRANFEM_SOURCE_DIR) + "/scripts/slurm_local.sh stop " + dir.string();
    [[maybe_unused]] const int rc = std::system(cmd.c_str());
  }
};

// report.json and solve.json with their timing fields removed: every key that
// measures time ("*seconds*", "ns_per_element_step") differs between any two
// runs; everything else must not.
json without_timings(json j) {
  if (j.is_object()) {
    json o = json::object();
    for (auto& [k, v] : j.items())
      if (k.find("seconds") == std::string::npos && k != "ns_per_element_step") o[k] = without_timings(v);
    return o;
  }
  if (j.is_array())
    for (auto& v : j) v = without_timings(v);
  return j;
}

// Every file under `a` (bookkeeping in .nightly aside) has the same bytes
// under `b`; JSON files that hold times or the output folder's name are
// compared with those taken out.
void expect_same_outputs(const fs::path& a, const fs::path& b) {
  std::set<std::string> fa, fb;
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file() && fs::relative(e.path(), a).generic_string().rfind(".nightly", 0) != 0)
      fa.insert(fs::relative(e.path(), a).generic_string());
  for (const auto& e : fs::recursive_directory_iterator(b))
    if (e.is_regular_file() && fs::relative(e.path(), b).generic_string().rfind(".nightly", 0) != 0)
      fb.insert(fs::relative(e.path(), b).generic_string());
  EXPECT_EQ(fa, fb);
  for (const auto& f : fa) {
    if (!fb.count(f)) continue;
    const std::string name = fs::path(f).filename().string();
    if (name == "index.html") continue;  // the page shows the timings: a view of the files compared here
    if (name == "report.json" || name == "solve.json") {
      EXPECT_EQ(without_timings(read_json(a / f)), without_timings(read_json(b / f))) << f;
    } else if (name == "nightly.json" || name == "sweep.json") {
      // They name the output folder (a or b): equal once it is replaced.
      const std::string ta = std::regex_replace(read_text(a / f), std::regex(a.string()), "OUT");
      const std::string tb = std::regex_replace(read_text(b / f), std::regex(b.string()), "OUT");
      EXPECT_EQ(ta, tb) << f;
    } else {
      EXPECT_TRUE(read_text(a / f) == read_text(b / f)) << f << " differs";
    }
  }
}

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

  // A run that fails (a requested step far above the stable one): named, and
  // the night's exit code is 1; the other runs stay current.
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
}
