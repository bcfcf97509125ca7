// extends merges as documented (objects merge recursively, arrays and values
// replace), --set overrides with the same validation, a sweep expands to the
// right runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipelines/config/config_document.hpp"
#include "pipelines/config/config_error.hpp"
#include "pipelines/config/run_config.hpp"
#include "pipelines/run/prepare.hpp"

using namespace granfem::config;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("granfem_cfgdoc_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
};

}  // namespace

TEST(Extends, ObjectsMergeArraysAndValuesReplace) {
  TempDir d;
  d.write("base/base.json", R"({"description": "base", "solver": {"t_end": "1 ms", "dt_safety": 0.5},
      "scene": {"grains": [{"shape": "round"}, {"shape": "diamond"}], "packing": {"count": 10, "seed": 3}}})");
  const fs::path child = d.write("child.json", R"({"extends": "base/base.json",
      "solver": {"dt_safety": 0.8}, "scene": {"grains": [{"shape": "triangle"}], "packing": {"count": 12}}})");
  const json doc = load_config(child);
  EXPECT_FALSE(doc.contains("extends"));
  EXPECT_EQ(doc["description"], "base");         // inherited value
  EXPECT_EQ(doc["solver"]["t_end"], "1 ms");     // object merged: sibling key kept
  EXPECT_EQ(doc["solver"]["dt_safety"], 0.8);    // value replaced
  EXPECT_EQ(doc["scene"]["grains"].size(), 1u);  // array replaced, not merged
  EXPECT_EQ(doc["scene"]["grains"][0]["shape"], "triangle");
  EXPECT_EQ(doc["scene"]["packing"]["seed"], 3);  // nested object merged
  EXPECT_EQ(doc["scene"]["packing"]["count"], 12);
}

TEST(Extends, ChainsResolveRelativeToEachFileAndCyclesAreRefused) {
  TempDir d;
  d.write("a/a.json", R"({"solver": {"t_end": 1}})");
  d.write("a/b/b.json", R"({"extends": "../a.json", "solver": {"threads": 2}})");
  const fs::path c = d.write("c.json", R"({"extends": "a/b/b.json"})");
  const json doc = load_config(c);
  EXPECT_EQ(doc["solver"]["t_end"], 1);
  EXPECT_EQ(doc["solver"]["threads"], 2);

  d.write("x.json", R"({"extends": "y.json"})");
  d.write("y.json", R"({"extends": "x.json"})");
  try {
    load_config(d.path / "x.json");
    FAIL() << "extends cycle accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("extends cycle"), std::string::npos) << e.what();
  }
  d.write("z.json", R"({"extends": "missing.json"})");
  try {
    load_config(d.path / "z.json");
    FAIL() << "missing base accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 55), "config error: /extends = \"missing.json\": file not found");
  }
}

TEST(Set, OverridesWithTheSameValidation) {
  json doc = json::object();
  apply_set(doc, "solver.t_end=2 ms");                 // not JSON: a string
  apply_set(doc, "contact.friction.grain-grain=0.5");  // JSON number
  apply_set(doc, "render.edges=true");
  EXPECT_EQ(doc["solver"]["t_end"], "2 ms");
  EXPECT_EQ(doc["contact"]["friction"]["grain-grain"], 0.5);
  EXPECT_EQ(doc["render"]["edges"], true);
  const RunConfig c = read_run_config(doc);
  EXPECT_DOUBLE_EQ(c.solver.t_end, 2e-3);

  apply_set(doc, "solver.dt_safety=1.5");
  EXPECT_THROW(read_run_config(doc), ConfigError);
  apply_set(doc, "solver.dt_safety=0.5");
  apply_set(doc, "solver.dt_saftey=0.5");  // a typo is caught as an unknown key
  try {
    read_run_config(doc);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 52), "config error: /solver/dt_saftey = 0.5: unknown key (");
  }
  EXPECT_THROW(apply_set(doc, "no_equals_sign"), ConfigError);
  EXPECT_THROW(apply_set(doc, "a..b=1"), ConfigError);
}

TEST(Sweep, ExpandsToOneRunPerValueInItsOwnFolder) {
  const json doc = json::parse(R"({"sweep": {"key": "/contact/friction/grain-grain",
                                             "values": [0, 0.25, 0.5, 0.75], "name": "mu"}})");
  const auto runs = expand_sweep(doc);
  ASSERT_EQ(runs.size(), 4u);
  const char* folders[] = {"mu=0", "mu=0.25", "mu=0.5", "mu=0.75"};
  const double mus[] = {0, 0.25, 0.5, 0.75};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(runs[i].folder, folders[i]);
    EXPECT_FALSE(runs[i].doc.contains("sweep"));
    const RunConfig c = read_run_config(runs[i].doc);
    ASSERT_EQ(c.contact.friction.size(), 1u);
    EXPECT_EQ(c.contact.friction[0].law.mu_static, mus[i]);
  }
}

TEST(Sweep, SeveralKeysGiveTheCartesianProduct) {
  const json doc = json::parse(R"({"sweep": [
      {"key": "/contact/friction/grain-grain", "values": [0, 0.5]},
      {"key": "/scene/packing/seed", "values": [1, 2, 3]}]})");
  const auto runs = expand_sweep(doc);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].folder, "grain-grain=0_seed=1");
  EXPECT_EQ(runs[5].folder, "grain-grain=0.5_seed=3");
  EXPECT_EQ(runs[4].labels.size(), 2u);
}

TEST(Sweep, BadEntriesNameTheirPointer) {
  try {
    expand_sweep(json::parse(R"({"sweep": {"key": "contact", "values": [1]}})"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "config error: /sweep/key = \"contact\": must be a JSON pointer such as "
              "\"/contact/friction/grain-grain\", or an array of them");
  }
  try {
    expand_sweep(json::parse(R"({"sweep": {"key": "/solver/t_end", "values": []}})"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "config error: /sweep/values = []: must be a non-empty array");
  }
  // A swept value is validated like any other: mu = -1 is refused for its run.
  TempDir d;
  const fs::path p = d.write("s.json", R"({"sweep": {"key": "/contact/friction/grain-grain", "values": [0.1, -1]}})");
  try {
    granfem::run::prepare_runs(p, {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "config error: /contact/friction/grain-grain = -1: must be >= 0 [-]");
  }
}
