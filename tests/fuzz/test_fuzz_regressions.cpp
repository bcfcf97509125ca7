// Every committed fuzz input (tests/fuzz/corpus/<target>/: the seeds, and
// the inputs the fuzzers found, each named for what it found) through the
// same entry point as its fuzz target, in every build: a crash, a sanitizer
// report (make test-sanitize) or a bare library exception (the entry aborts)
// fails the test. The inputs of past findings must also end in granfem's own
// refusal, naming what is wrong (checked per file below).
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <functional>
#include <iterator>
#include <map>

#include <gtest/gtest.h>

#include "tests/fuzz/fuzz_entries.hpp"

namespace fs = std::filesystem;
using Entry = std::function<std::string(const std::uint8_t*, std::size_t)>;

namespace {

const fs::path corpus = fs::path(GRANFEM_SOURCE_DIR) / "tests" / "fuzz" / "corpus";

std::string feed(const Entry& entry, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

// Feeds every file of corpus/<target>; returns how many there were.
int feed_all(const std::string& target, const Entry& entry) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(corpus / target)) {
    SCOPED_TRACE(e.path().string());
    const std::string refusal = feed(entry, e.path());
    std::printf("%s: %s\n", e.path().filename().c_str(), refusal.empty() ? "accepted" : refusal.c_str());
    ++n;
  }
  return n;
}

}  // namespace

// Each target has seeds in the tree: an empty folder would make these pass
// without feeding anything.
TEST(FuzzCorpus, ConfigInputsEndInARunOrARefusal) { EXPECT_GT(feed_all("config", granfem::fuzz::config_input), 0); }
TEST(FuzzCorpus, FrameInputsEndInAFrameOrARefusal) { EXPECT_GT(feed_all("frame", granfem::fuzz::frame_input), 0); }
TEST(FuzzCorpus, CheckpointInputsEndInARestoreOrARefusal) {
  EXPECT_GT(feed_all("checkpoint", granfem::fuzz::checkpoint_input), 0);
}

// The run seeds must be what this granfem reads whole: a seed it refuses (a
// new checkpoint layout or version, another config's key) starts every
// mutation on the refusal path, and the readers' insides go unfuzzed. When
// this fails, `make fuzz` has written fresh ones (build-fuzz/seed_run/) to
// commit in their place.
TEST(FuzzCorpus, RunSeedsAreReadWholeByThisVersion) {
  EXPECT_EQ(feed(granfem::fuzz::checkpoint_input, corpus / "checkpoint" / "seed_run_step130.ckpt"), "");
  EXPECT_EQ(feed(granfem::fuzz::frame_input, corpus / "frame" / "seed_run_step130.gfr"), "");
}
TEST(FuzzCorpus, OutlineInputsEndInARunOrARefusal) { EXPECT_GT(feed_all("outline", granfem::fuzz::outline_input), 0); }

// Findings, each input in the corpus under the name of what it found.

// fuzz_config: an "extends" name longer than NAME_MAX made std::filesystem
// throw filesystem_error ("status: File name too long"), a bare library text;
// now a ConfigError naming /extends and the system's reason.
TEST(FuzzFindings, ExtendsNameTooLongIsAConfigErrorNamingExtends) {
  const std::string refusal = feed(granfem::fuzz::config_input, corpus / "config" / "finding_extends_name_too_long.json");
  EXPECT_NE(refusal.find("/extends = \"../_paper_baser & Lovell"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("(File name too long)"), std::string::npos) << refusal;
}

// fuzz_checkpoint: an intact checkpoint (the seed run's step 65, with an
// empty contact-history array) made StateReader::get_vector call memcpy with
// a null pointer (undefined even for 0 bytes; UBSan's nonnull-attribute
// check, make test-sanitize). It restores: the key is that of
// tests/fuzz/checkpoint_config.json at this granfem version (a new version
// refuses it as another config's, and the seeds are made again by make fuzz).
TEST(FuzzFindings, CheckpointWithAnEmptyArrayRestores) {
  const std::string refusal =
      feed(granfem::fuzz::checkpoint_input, corpus / "checkpoint" / "finding_empty_array_memcpy_null.ckpt");
  EXPECT_EQ(refusal, "");
}

// fuzz_outline: a 400:1 sliver triangle made Gmsh throw inside its OpenMP
// region (std::terminate: `granfem validate` aborted), and a 400:1 spike took
// Gmsh 5.5 s to mesh into triangles validation then refused. Both are now
// refused before Gmsh, by the outline's compactness, naming the grain kind.
TEST(FuzzFindings, SliverAndSpikeOutlinesAreRefusedBeforeMeshing) {
  for (const char* name : {"finding_sliver_gmsh_terminate.txt", "finding_spike_slow_mesh.txt"}) {
    const std::string refusal = feed(granfem::fuzz::outline_input, corpus / "outline" / name);
    EXPECT_NE(refusal.find("/scene/grains/0: its mesh cannot be run: grain kind 0 (outline): outline is too thin"),
              std::string::npos)
        << name << ": " << refusal;
  }
}
