// The night's report page (OUT/index.html) opened in headless Chromium
// (Debian's chromium, scripts/install_deps.sh): every image and movie it
// references exists and loads, the screenshot is not blank, a colour-map
// change of one config marks exactly that config's fringe image as changed,
// a figure that changes while its config and granfem's version did not
// raises the non-determinism flag at the top, and each card shows the run's
// fidelity and skipping figures, its profiles, its wall stresses and the
// change of its key numbers since the previous night.
#include <cmath>
#include <regex>
#include <set>

#include "cli_helpers.hpp"
#include "pipelines/output/csv_table.hpp"
#include "render/image.hpp"

using namespace granfem_test;
using nlohmann::json;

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

// A table row's attribute on run `run`'s card: the row of class `cls` whose
// data-name is `name` (its data-value or data-difference); "<none>" when the
// card has no such row.
std::string row_attribute(const std::string& page, const std::string& run, const std::string& cls,
                          const std::string& name, const std::string& attr) {
  const auto card = page.find("id=\"run-" + run + "\"");
  if (card == std::string::npos) return "<none>";
  const auto end = page.find("</section>", card);
  const std::string html = page.substr(card, end - card);
  const std::regex re("<tr class=\"" + cls + "-row[^\"]*\" data-name=\"" + name + "\"[^>]*" + attr + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(html, m, re) ? std::string(m[1]) : std::string("<none>");
}

double number(const std::string& s) { return s.empty() || s == "<none>" ? NAN : std::stod(s); }

// max over the bins of |u/U - u/U before| (profiles.csv: y/H, y, u/U, ...).
double profile_change(const fs::path& now, const fs::path& before) {
  const auto a = granfem::output::read_csv(now), b = granfem::output::read_csv(before);
  double d = 0;
  for (std::size_t r = 0; r < a.n_rows(); ++r) d = std::max(d, std::abs(a.at(r, 2) - b.at(r, 2)));
  return d;
}

}  // namespace

TEST(NightlyPage, OpensInChromiumWithEveryImageAndMovieLoadedAndShowsExactlyTheChangedFigures) {
  ASSERT_EQ(std::system("command -v chromium > /dev/null"), 0)
      << "chromium is not installed: run scripts/install_deps.sh";
  TempDir d;
  // Wall stresses and a velocity profile in every run; b's quiescent grains
  // sleep (solver.activity), so that its card has skipping figures.
  const std::string outputs = R"({"outputs": {"fringes": {"times": []},
      "histories": {"every": "0.002 ms", "walls": true}, "profiles": {"from": "0.005 ms", "every": "0.002 ms",
      "bins": 6}, "plots": true, "movie": {"frames": 4}}})";
  d.write("cfg/_base.json", tiny_with(outputs));
  // a's grains are modal (solver.fidelity), b's fem: each card lists its grain models.
  const std::string a_cfg =
      R"({"extends": "_base.json", "description": "a", "solver": {"fidelity": {"model": "modal", "modes": 8}})";
  d.write("cfg/a.json", a_cfg + "}");
  const std::string b_cfg =
      R"({"extends": "_base.json", "description": "b", "solver": {"activity": {"enabled": true}})";
  d.write("cfg/b.json", b_cfg + R"(, "scene": {"packing": {"seed": 3}}})");
  const fs::path out = d.path / "night";
  const std::string cmd = "nightly " + (d.path / "cfg").string() + " --out " + out.string() + " --steps 300 --quiet";
  Result r = granfem_test::granfem(cmd, d.path / "log1");
  ASSERT_EQ(r.code, 0) << r.err;

  // Night 2: only a's colour map changes. a's fringe image changes; its plots
  // (no colour map), and everything of b, do not.
  d.write("cfg/a.json", a_cfg + R"(, "render": {"colormap": "viridis"}})");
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
  // 2 runs x (fringe; energy, kinetic energy, wall load plots; velocity and
  // solid-fraction profiles) + a's previous and difference images.
  EXPECT_EQ(images, 14u);
  EXPECT_EQ(attribute(dom, "load-check", "data-images-broken"), "0") << dom;
  EXPECT_NE(attribute(dom, "load-check", "data-images-ok"), "0");
  EXPECT_EQ(attribute(dom, "load-check", "data-videos-ok"), "2") << dom;
  EXPECT_EQ(attribute(dom, "load-check", "data-videos-broken"), "0") << dom;

  // Each card: its profile plots in their own block, its wall stresses, its
  // fidelity and skipping figures, and the key numbers against the previous
  // night: a's physics did not change (a colour map only), so every
  // difference is exactly 0, the velocity profile's included.
  for (const char* run : {"a", "b"}) {
    const std::string card = dom.substr(dom.find(std::string("id=\"run-") + run + "\""));
    EXPECT_NE(card.find(std::string("class=\"figures profiles\">\n<figure class=\"fig same\"><a href=\"") + run +
                        "/profiles/velocity_profile.png\""),
              std::string::npos)
        << run;
    EXPECT_NE(card.find("<tr class=\"wall\" data-wall=\"bottom\">"), std::string::npos) << run;
    EXPECT_NE(card.find("<tr class=\"wall\" data-wall=\"top\">"), std::string::npos) << run;
    const json rep = read_json(out / run / "report.json");
    EXPECT_EQ(number(row_attribute(dom, run, "fidelity", "element updates", "data-value")),
              rep["counters"]["element_updates"].get<double>())
        << run;
    // The grain models, as the report's solver.fidelity counts them.
    for (const char* model : {"fem", "modal", "rigid"})
      EXPECT_EQ(number(row_attribute(dom, run, "fidelity", std::string("fidelity.grains.") + model, "data-value")),
                rep["solver"]["fidelity"]["grains"][model].get<double>())
          << run << " " << model;
  }
  // Validity: a's grains are all modal, b's all fem.
  const json ra = read_json(out / "a/report.json");
  EXPECT_GT(ra["solver"]["fidelity"]["grains"]["modal"].get<int>(), 0);
  EXPECT_EQ(ra["solver"]["fidelity"]["grains"]["fem"].get<int>(), 0);
  EXPECT_EQ(number(row_attribute(dom, "a", "fidelity", "fidelity.modes_by_shape.round", "data-value")), 8);
  for (const char* key :
       {"kinetic energy at the end", "energy balance error", "kinetic energy, window mean",
        "wall bottom: normal stress sigma", "wall bottom: shear stress tau", "wall top: normal stress sigma",
        "wall top: shear stress tau", "velocity profile u/U: max change over the bins"})
    EXPECT_EQ(row_attribute(dom, "a", "key-numbers", key, "data-difference"), "0") << key;
  // b's grains slept: the fraction of element updates skipped, as the report's counters give it.
  const json rb = read_json(out / "b/report.json");
  const double skipped = rb["counters"]["element_updates_skipped"].get<double>(),
               done = rb["counters"]["element_updates"].get<double>();
  ASSERT_GT(skipped, 0);
  // The page prints 6 significant digits (%.6g): a relative rounding of at most 5e-6.
  EXPECT_NEAR(number(row_attribute(dom, "b", "fidelity", "fraction of element updates skipped", "data-value")),
              skipped / (done + skipped), 5e-6 * skipped / (done + skipped));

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

  // Night 4: b's moving grains start faster, and towards the bottom wall (40
  // m/s: they reach it within the 300 steps). Its key numbers change by what
  // its reports say, its velocity profile by what its profiles.csv say, and
  // its bottom wall's stresses by what its reports' window means say.
  const json before = read_json(out / "b/report.json");
  const fs::path profile_before = d.path / "profiles_before.csv";
  fs::copy_file(out / "b/profiles/profiles.csv", profile_before);
  d.write("cfg/b.json",
          b_cfg + R"(, "scene": {"packing": {"seed": 3}, "initial_velocity": {"vx": "0.9 in/s", "vy": "-40 m/s"}}})");
  r = granfem_test::granfem(cmd, d.path / "log4");
  ASSERT_EQ(r.code, 0) << r.err;
  const json after = read_json(out / "b/report.json");
  const std::string page4 = read_text(out / "index.html");
  for (const auto& [key, ptr] : std::vector<std::pair<std::string, std::string>>{
           {"kinetic energy at the end", "/energy/kinetic"},
           {"energy balance error", "/energy/balance_error"},
           {"kinetic energy, window mean", "/steadiness/kinetic_energy/mean"}}) {
    const double expected =
        after[json::json_pointer(ptr)].get<double>() - before[json::json_pointer(ptr)].get<double>();
    EXPECT_NEAR(number(row_attribute(page4, "b", "key-numbers", key, "data-difference")), expected,
                5e-6 * std::abs(expected))
        << key;
  }
  const double dk = after["energy"]["kinetic"].get<double>() - before["energy"]["kinetic"].get<double>();
  EXPECT_GT(dk, 0);  // faster grains: more kinetic energy
  const double du = profile_change(out / "b/profiles/profiles.csv", profile_before);
  EXPECT_GT(du, 0);
  EXPECT_NEAR(number(row_attribute(page4, "b", "key-numbers", "velocity profile u/U: max change over the bins",
                                   "data-difference")),
              du, 5e-6 * du);
  // Its wall stresses are compared wall by wall: the difference of the
  // window means (report walls.walls[i], bottom first).
  for (std::size_t i = 0; i < 2; ++i) {
    const json& wa = after["walls"]["walls"][i];
    const json& wb = before["walls"]["walls"][i];
    ASSERT_EQ(wa["wall"], wb["wall"]);
    for (const auto& [q, label] : {std::pair{"sigma", ": normal stress sigma"}, {"tau", ": shear stress tau"}}) {
      const double expected = wa[q]["mean"].get<double>() - wb[q]["mean"].get<double>();
      const std::string key = "wall " + wa["wall"].get<std::string>() + label;
      // Validity: the bottom wall's load did change (night 3's grains never reached it).
      if (i == 0) {
        EXPECT_NE(expected, 0) << key;
      }
      EXPECT_NEAR(number(row_attribute(page4, "b", "key-numbers", key, "data-difference")), expected,
                  5e-6 * std::abs(expected))
          << key;
    }
  }
}
