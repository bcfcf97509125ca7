// --scheduler local --jobs N: independent runs side by side, each a process
// of its own (pipelines/nightly/local_scheduler). The night's bytes are those
// of one run after another, and a signal to the nightly reaches every running
// run once (each stops with a checkpoint) while no other run starts.
#include <csignal>

#include "nightly_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

TEST(NightlyJobs, TwoSideBySideGiveTheBytesOfOneAfterAnother) {
  TempDir d;
  // Two plain configs and a two-value sweep: four runs, with a fringe
  // image, histories and their plots, and the sweep's overlay figures.
  const std::string outputs =
      R"({"outputs": {"fringes": {"times": []}, "histories": {"every": "0.002 ms"}, "plots": true}})";
  d.write("cfg/_base.json", tiny_with(outputs));
  d.write("cfg/a.json", R"({"extends": "_base.json", "description": "a"})");
  d.write("cfg/b.json", R"({"extends": "_base.json", "description": "b", "scene": {"packing": {"seed": 3}}})");
  d.write("cfg/c.json", R"({"extends": "_base.json", "description": "c",
      "sweep": {"key": "/contact/friction/grain-grain", "values": [0.25, 0.5], "name": "mu"}})");
  const fs::path one = d.path / "one", two = d.path / "two";
  const std::string args = (d.path / "cfg").string() + " --steps 300 --quiet";
  Result r = granfem("nightly " + args + " --out " + one.string() + " --jobs 1", d.path / "log1");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("side by side"), std::string::npos) << r.err;  // in this process
  r = granfem("nightly " + args + " --out " + two.string() + " --jobs 2", d.path / "log2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("granfem nightly: 4 run(s), up to 2 side by side (--jobs)"), std::string::npos) << r.err;
  EXPECT_EQ(read_json(two / "nightly.json")["solved"], 4);
  expect_same_outputs(one, two);
}

TEST(NightlyJobs, ASignalReachesEveryRunningRunOnceAndNoOtherRunStarts) {
  TempDir d;
  d.write("cfg/a.json", tiny_with(kRunToInterrupt));
  d.write("cfg/b.json", tiny_with(kRunToInterrupt));
  d.write("cfg/c.json", tiny_with(kRunToInterrupt));
  const fs::path out = d.path / "night";
  const pid_t night = start_granfem({"nightly", (d.path / "cfg").string(), "--out", out.string(), "--quiet", "--jobs",
                                     "2"},
                                    d.path / "log");
  // a and b run side by side; c waits for one of them.
  const bool running = wait_until(
      [&] { return has_checkpoint(out / "a/checkpoints") && has_checkpoint(out / "b/checkpoints"); }, 120);
  if (running) ::kill(night, SIGINT);
  const int code = exit_code_of(night);
  const std::string err = read_text(d.path / "log");
  ASSERT_TRUE(running) << err;
  EXPECT_EQ(code, 3) << err;
  const json n = read_json(out / "nightly.json");
  EXPECT_EQ(n["interrupted"]["signal"], "SIGINT");
  EXPECT_EQ(n["interrupted"]["runs"], json::array({"a", "b"}));
  EXPECT_EQ(n["interrupted"]["runs_not_started"], json::array({"c"}));
  // Each stopped with its checkpoint: one signal each (a second one would
  // have ended it at once, without a report).
  for (const char* run : {"a", "b"}) {
    const json rep = read_json(out / run / "report.json");
    EXPECT_EQ(rep["status"], "interrupted") << run;
    EXPECT_EQ(rep["interrupted"]["signal"], "SIGINT") << run;
    EXPECT_TRUE(fs::exists(out / run / rep["interrupted"]["checkpoint"].get<std::string>())) << run;
  }
  EXPECT_FALSE(fs::exists(out / "c"));
}
