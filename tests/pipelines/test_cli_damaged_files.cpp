// Damaged files never stop a run and are never read as if whole: a truncated
// newest checkpoint is skipped (named) for the newest intact one, with the
// same final bytes; a truncated frame makes the cache miss, says so, and the
// run is solved again to the same frame bytes and rendered; a damaged cache
// stamp (solve.json, render.json) is regenerated, saying so.
#include "cli_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

void truncate_to_half(const fs::path& p) {
  const std::string bytes = read_text(p);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
}

}  // namespace

TEST(CliDamagedFiles, TruncatedNewestCheckpointResumesFromThePreviousOne) {
  TempDir d;
  // 5 ms of the tiny scene, a checkpoint every 0.5 ms.
  const fs::path cfg = d.write("r.json", tiny_with(R"({"solver": {"t_end": "5 ms", "threads": 1},
      "outputs": {"plots": false, "histories": {"every": "0.05 ms", "grains": [0]},
                  "vtu": {"every": "2.5 ms"}, "checkpoints": {"every": "0.5 ms"}}})"));
  const fs::path ref = d.path / "ref", run = d.path / "run";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + ref.string() + " --quiet", d.path / "log_ref").code, 0);
  fs::copy(ref, run, fs::copy_options::recursive);
  std::vector<fs::path> ckpts;
  for (const auto& e : fs::directory_iterator(run / "checkpoints")) ckpts.push_back(e.path());
  std::sort(ckpts.begin(), ckpts.end());
  ASSERT_GE(ckpts.size(), 3u);  // every 0.5 ms of 5 ms, none at step 0 (9)
  truncate_to_half(ckpts.back());

  const Result r = granfem("run " + cfg.string() + " --out " + run.string() + " --resume --quiet", d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("--resume: skipped a damaged checkpoint (" + ckpts.back().string() + ": truncated checkpoint"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("resuming from " + ckpts[ckpts.size() - 2].string()), std::string::npos) << r.err;
  const json rep = read_json(run / "report.json");
  const std::int64_t from = rep["solver"]["resumed_from_step"];
  EXPECT_EQ(ckpts[ckpts.size() - 2].filename().string(),
            "checkpoint_" + std::string(9 - std::to_string(from).size(), '0') + std::to_string(from) + ".ckpt");
  ASSERT_EQ(rep["solver"]["resume"]["skipped_damaged"].size(), 1u);
  const json rref = read_json(ref / "report.json");
  EXPECT_EQ(rep["solver"]["steps"], rref["solver"]["steps"]);
  EXPECT_EQ(rep["outputs"], rref["outputs"]);
  for (const auto& o : rref["outputs"]) {
    const std::string p = o;
    if (p != "report.json") {
      EXPECT_EQ(read_text(run / p), read_text(ref / p)) << p;  // the rewritten one too
    }
  }
}

TEST(CliDamagedFiles, TruncatedFrameIsDetectedAndRegenerated) {
  TempDir d;
  const fs::path cfg = d.write("f.json", tiny_with(R"({"solver": {"t_end": "0.05 ms"},
      "outputs": {"plots": false, "fringes": {"times": ["0.02 ms"]}, "vtu": {"every": "0.025 ms"}}})"));
  const fs::path out = d.path / "out";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + out.string() + " --quiet", d.path / "log1").code, 0);
  const json frames = read_json(out / "report.json")["outputs"];
  std::vector<std::string> gfr;
  for (const auto& o : frames)
    if (o.get<std::string>().rfind("frames/frame_", 0) == 0) gfr.push_back(o);
  ASSERT_GE(gfr.size(), 2u);
  const std::string whole = read_text(out / gfr[0]);
  truncate_to_half(out / gfr[0]);
  // A new render setting: the render stage must read the frames; the solver
  // cache check finds the truncated one first.
  const fs::path cfg2 = d.write("f.json", tiny_with(R"({"solver": {"t_end": "0.05 ms"}, "render": {"width": 300},
      "outputs": {"plots": false, "fringes": {"times": ["0.02 ms"]}, "vtu": {"every": "0.025 ms"}}})"));
  const Result r = granfem("run " + cfg2.string() + " --out " + out.string() + " --quiet", d.path / "log2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("solved again: frame file " + (out / gfr[0]).string() + ": truncated"), std::string::npos)
      << r.err;
  const json rep = read_json(out / "report.json");
  EXPECT_EQ(rep["stages"]["render"], "rendered");
  EXPECT_EQ(read_text(out / gfr[0]), whole);  // regenerated, the same bytes
}

TEST(CliDamagedFiles, DamagedCacheStampsAreRegenerated) {
  TempDir d;
  const fs::path cfg = d.write("s.json", tiny_with(R"({"solver": {"t_end": "0.05 ms"},
      "outputs": {"plots": false, "fringes": {"times": ["0.02 ms"]}}})"));
  const fs::path out = d.path / "out";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + out.string() + " --quiet", d.path / "log1").code, 0);
  // Cut solve.json short: not JSON any more.
  truncate_to_half(out / "solve.json");
  Result r = granfem("run " + cfg.string() + " --out " + out.string() + " --quiet", d.path / "log2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("solved again: solve.json is damaged ("), std::string::npos) << r.err;
  EXPECT_EQ(read_json(out / "solve.json")["status"], "ok");  // regenerated
  // render.json without its outputs list; the solver cache is current.
  std::ofstream(out / "render.json") << R"({"key": "x"})";
  r = granfem("run " + cfg.string() + " --out " + out.string() + " --quiet", d.path / "log3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("re-solve skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("re-rendered: render.json is damaged (no outputs list)"), std::string::npos) << r.err;
  EXPECT_TRUE(read_json(out / "render.json")["outputs"].is_array());
}
