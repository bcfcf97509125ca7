// A full file system and an unwritable output folder fail cleanly: exit 1, a
// message naming the file that could not be written, nothing half-written
// left behind (every checkpoint and frame on disk is the same bytes as the
// reference run's), and report.json saying why where it could be written.
// The full disk is a small tmpfs the test mounts (root only: skipped, saying
// why, otherwise).
#include <unistd.h>

#include <regex>

#include "cli_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

const char* run_config = R"({"solver": {"t_end": "5 ms", "threads": 1},
    "outputs": {"plots": false, "histories": {"every": "0.05 ms", "grains": [0]},
                "vtu": {"every": "0.5 ms"}, "checkpoints": {"every": "0.5 ms"}}})";

// Mounts a tmpfs of `size` on `dir` for its lifetime.
struct TmpfsMount {
  fs::path dir;
  bool mounted = false;
  TmpfsMount(const fs::path& d, const std::string& size) : dir(d) {
    fs::create_directories(dir);
    mounted = std::system(("mount -t tmpfs -o size=" + size + " tmpfs " + dir.string() + " 2>/dev/null").c_str()) == 0;
  }
  ~TmpfsMount() {
    if (mounted) std::system(("umount " + dir.string()).c_str());
  }
};

}  // namespace

TEST(CliDiskFull, FullFileSystemFailsCleanlyNamingTheFile) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root (run the suite as root to test a full disk)";
  TempDir d;
  const fs::path cfg = d.write("r.json", tiny_with(run_config));
  const fs::path ref = d.path / "ref";
  ASSERT_EQ(granfem("run " + cfg.string() + " --out " + ref.string() + " --quiet", d.path / "log_ref").code, 0);
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(ref))
    if (e.is_regular_file()) total += e.file_size();

  // Room for about a third of what the run writes (~0.5 MB).
  TmpfsMount m(d.path / "small", std::to_string(total / 3 / 4096 * 4096));
  if (!m.mounted) GTEST_SKIP() << "mount -t tmpfs failed (no CAP_SYS_ADMIN in this container)";
  const fs::path run = m.dir / "run";
  const Result r = granfem("run " + cfg.string() + " --out " + run.string() + " --quiet", d.path / "log");
  EXPECT_EQ(r.code, 1) << r.err;
  // The message names a file of the run and the reason.
  const std::regex names(run.string() + R"(/\S+: (write failed: )?No space left on device)");
  EXPECT_TRUE(std::regex_search(r.err, names)) << r.err;
  // Nothing half-written: no temporary file left, every checkpoint and frame
  // the same bytes as the reference run's.
  int kept = 0;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), run);
    EXPECT_NE(e.path().extension(), ".tmp") << rel;
    const std::string ext = e.path().extension();
    if (ext == ".ckpt" || ext == ".gfr" || ext == ".vtu") {
      EXPECT_EQ(read_text(e.path()), read_text(ref / rel)) << rel;
      ++kept;
    }
  }
  EXPECT_GT(kept, 0);  // the run wrote some before the disk filled (else the test proves little)
  // report.json: either written, saying why, or its failure said on stderr.
  if (fs::exists(run / "report.json"))
    EXPECT_NE(read_json(run / "report.json")["status"].get<std::string>().find("No space left on device"),
              std::string::npos);
  else
    EXPECT_NE(r.err.find("cannot write report.json"), std::string::npos) << r.err;
}

TEST(CliDiskFull, UnwritableOutputFolderIsReportedInReportJson) {
  TempDir d;
  const fs::path cfg = d.write("r.json", tiny_with(run_config));
  const fs::path run = d.path / "run";
  d.write("run/checkpoints", "a file where the checkpoints folder should be");  // root cannot be locked out by modes
  const Result r = granfem("run " + cfg.string() + " --out " + run.string() + " --quiet", d.path / "log");
  EXPECT_EQ(r.code, 1) << r.err;
  const std::string status = read_json(run / "report.json")["status"];
  EXPECT_NE(status.find((run / "checkpoints").string()), std::string::npos) << status;
  EXPECT_EQ(read_text(run / "checkpoints"), "a file where the checkpoints folder should be");
}
