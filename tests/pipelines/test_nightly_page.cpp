// The night's report page (OUT/index.html) opened in headless Chromium
// (Debian's chromium, scripts/install_deps.sh): every image and movie it
// references exists and loads, the screenshot is not blank, a colour-map
// change of one config marks exactly that config's fringe image as changed,
// and a figure that changes while its config and granfem's version did not
// raises the non-determinism flag at the top.
#include <regex>
#include <set>

#include "cli_helpers.hpp"
#include "render/image.hpp"

using namespace granfem_test;

namespace {

std::string chromium(const std::string& args, const fs::path& work) {
  const fs::path log = work / "chromium.out";
  const std::string cmd =
      "chromium --headless --no-sandbox --disable-gpu --user-data-dir=" + (work / "profile").string() +
      " --virtual-time-budget=8000 " + args + " > " + log.string() + " 2>/dev/null";
  [[maybe_unused]] const int rc = std::system(cmd.c_str());
  return read_text(log);
}

std::string attribute(const std::string& dom, const std::string& id, const std::string& name) {
  const std::regex re("id=\"" + id + "\"[^>]*" + name + "=\"([^\"]*)\"");
  std::smatch m;
  if (std::regex_search(dom, m, re)) return m[1];
  const std::regex re2(name + "=\"([^\"]*)\"[^>]*id=\"" + id + "\"");
  return std::regex_search(dom, m, re2) ? std::string(m[1]) : std::string();
}

// Every src= and href= of the page that is a file (not an anchor or a URL).
std::set<std::string> references(const std::string& dom) {
  std::set<std::string> r;
  const std::regex re("(?:src|href)=\"([^\"#:]+)\"");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), re); it != std::sregex_iterator(); ++it)
    r.insert((*it)[1]);
  return r;
}

std::set<std::string> changed_figures(const std::string& dom) {
  std::set<std::string> r;
  const std::regex re("<li class=\"changed-figure\">([^<]*)</li>");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), re); it != std::sregex_iterator(); ++it)
    r.insert((*it)[1]);
  return r;
}

}  // namespace

TEST(NightlyPage, OpensInChromiumWithEveryImageAndMovieLoadedAndShowsExactlyTheChangedFigures) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0)
      << "chromium is not installed: run scripts/install_deps.sh";
  TempDir d;
  const std::string outputs = R"({"outputs": {"fringes": {"times": []}, "histories": {"every": "0.002 ms"},
      "plots": true, "movie": {"frames": 4}}})";
  d.write("cfg/_base.json", tiny_with(outputs));
  d.write("cfg/a.json", R"({"extends": "_base.json", "description": "a"})");
  d.write("cfg/b.json", R"({"extends": "_base.json", "description": "b", "scene": {"packing": {"seed": 3}}})");
  const fs::path out = d.path / "night";
  const std::string cmd = "nightly " + (d.path / "cfg").string() + " --out " + out.string() + " --steps 300 --quiet";
  Result r = granfem_test::granfem(cmd, d.path / "log1");
  ASSERT_EQ(r.code, 0) << r.err;

  // Night 2: only a's colour map changes. a's fringe image changes; its plots
  // (no colour map), and everything of b, do not.
  d.write("cfg/a.json", R"({"extends": "_base.json", "description": "a", "render": {"colormap": "viridis"}})");
  r = granfem_test::granfem(cmd, d.path / "log2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string url = "file://" + (out / "index.html").string();
  const std::string dom = chromium("--dump-dom " + url, d.path);
  ASSERT_NE(dom.find("granfem nightly"), std::string::npos) << dom.substr(0, 2000);
  EXPECT_EQ(changed_figures(dom), std::set<std::string>{"a/fringes/fringe_000000300.png"}) << dom;
  EXPECT_EQ(attribute(dom, "night", "data-changed"), "1");
  EXPECT_EQ(dom.find("id=\"nondeterminism\""), std::string::npos);  // a's config changed: no flag
  // Every referenced file exists; the browser loaded every image and both movies.
  const auto refs = references(dom);
  std::size_t images = 0, movies = 0;
  for (const auto& f : refs) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    images += f.size() > 4 && f.substr(f.size() - 4) == ".png";
    movies += f.size() > 4 && f.substr(f.size() - 4) == ".mp4";
  }
  EXPECT_EQ(movies, 2u);
  // 2 runs x (fringe, energy, kinetic energy) + a's previous and difference images.
  EXPECT_EQ(images, 8u);
  EXPECT_EQ(attribute(dom, "load-check", "data-images-broken"), "0") << dom;
  EXPECT_NE(attribute(dom, "load-check", "data-images-ok"), "0");
  EXPECT_EQ(attribute(dom, "load-check", "data-videos-ok"), "2") << dom;
  EXPECT_EQ(attribute(dom, "load-check", "data-videos-broken"), "0") << dom;

  // The screenshot is not blank: a blank page is one colour; text alone gives
  // tens of anti-aliased greys, the fringe images with their colour maps
  // thousands of colours.
  const fs::path shot = d.path / "shot.png";
  chromium("--window-size=1200,1600 --screenshot=" + shot.string() + " " + url, d.path);
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(granfem::render::count_distinct_colors(granfem::render::read_png(shot.string())), 1000u);

  // Night 3: b's fringe image is replaced behind the cache's back and its
  // render stamp dropped, so b re-renders the same inputs; the re-rendered
  // image differs from the tampered one that the night started with. A figure
  // changed though neither config nor version did: flagged at the top.
  const fs::path fb = out / "b/fringes/fringe_000000300.png";
  fs::copy_file(out / "a/fringes/fringe_000000300.png", fb, fs::copy_options::overwrite_existing);
  fs::remove(out / "b/render.json");
  r = granfem_test::granfem(cmd, d.path / "log3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("NON-DETERMINISM"), std::string::npos) << r.err;
  const std::string page = read_text(out / "index.html");
  EXPECT_NE(page.find("id=\"nondeterminism\""), std::string::npos);
  EXPECT_EQ(changed_figures(page), std::set<std::string>{"b/fringes/fringe_000000300.png"});
}
