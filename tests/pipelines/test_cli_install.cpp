// What an installed granfem offers beyond runs: --version (the project's one
// version), `extends: "granfem:..."` (a shipped config) and `granfem init`.
// Here the shipped configs are the checkout's, through GRANFEM_CONFIG_DIR; the
// installed tree itself is tests/install/ (ctest -L install).
#include <cstdlib>

#include "cli_helpers.hpp"

using namespace granfem_test;
using nlohmann::json;

namespace {

// GRANFEM_CONFIG_DIR set to the checkout's configs for one test.
struct ShippedConfigs {
  ShippedConfigs() { ::setenv("GRANFEM_CONFIG_DIR", GRANFEM_SOURCE_DIR "/configs", 1); }
  ~ShippedConfigs() { ::unsetenv("GRANFEM_CONFIG_DIR"); }
};

}  // namespace

TEST(CliInstall, VersionIsTheProjectVersion) {
  TempDir d;
  const Result r = granfem("--version", d.path / "log");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, std::string("granfem ") + GRANFEM_VERSION + "\n");
}

TEST(CliInstall, ExtendsAShippedConfigByName) {
  TempDir d;
  ShippedConfigs shipped;
  const fs::path ok = d.write("a.json", R"({"extends": "granfem:paper/fig6_round.json"})");
  Result r = granfem("validate " + ok.string(), d.path / "log");
  EXPECT_EQ(r.code, 0) << r.err;
  const fs::path missing = d.write("b.json", R"({"extends": "granfem:paper/no_such.json"})");
  r = granfem("validate " + missing.string(), d.path / "log2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/extends = \"granfem:paper/no_such.json\": file not found (" GRANFEM_SOURCE_DIR
                       "/configs/paper/no_such.json); shipped configs are in PREFIX/share/granfem/configs"),
            std::string::npos)
      << r.err;
}

TEST(CliInstall, InitWritesAStarterThatValidates) {
  TempDir d;
  ShippedConfigs shipped;
  const fs::path dir = d.path / "starter";
  Result r = granfem("init " + dir.string(), d.path / "log");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "README.md"));
  EXPECT_EQ(read_text(dir / ".gitignore"), "/out/\n");
  const json cfg = read_json(dir / "configs/shear_cell.json");
  EXPECT_EQ(cfg["extends"], "granfem:paper/fig6_round.json");
  r = granfem("validate " + (dir / "configs/shear_cell.json").string(), d.path / "log2");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("valid (1 run)"), std::string::npos) << r.err;
}

TEST(CliInstall, InitRefusesAFolderThatIsNotEmpty) {
  TempDir d;
  ShippedConfigs shipped;
  d.write("mine/keep.txt", "mine");
  const Result r = granfem("init " + (d.path / "mine").string(), d.path / "log");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("exists and is not an empty folder"), std::string::npos) << r.err;
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d.path / "mine")) ++n;
  EXPECT_EQ(n, 1u);  // nothing written
}

TEST(CliInstall, InitWithoutTheShippedConfigsSaysWhereItLooked) {
  TempDir d;
  ::setenv("GRANFEM_CONFIG_DIR", (d.path / "nowhere").c_str(), 1);
  const Result r = granfem("init " + (d.path / "starter").string(), d.path / "log");
  ::unsetenv("GRANFEM_CONFIG_DIR");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((d.path / "nowhere/paper/fig6_round.json").string() + " is missing"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(d.path / "starter"));
}
