#include "pipelines/nightly/report_page.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "pipelines/nightly/figure_changes.hpp"
#include "pipelines/nightly/night_snapshot.hpp"
#include "pipelines/nightly/run_numbers.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/output/json_file.hpp"

namespace granfem::nightly {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double stage_seconds(const json& rep) {
  double s = 0;
  if (rep.is_object() && rep.contains("stages"))
    for (const auto& [k, v] : rep["stages"].items())
      if (v.is_number() && k.find("seconds") != std::string::npos) s += v.get<double>();
  return s;
}

struct Card {
  std::string html;
  std::vector<std::string> changed;
  bool nondeterministic = false;
};

std::string figure_cell(const FigureChange& f) {
  std::string h = "<figure class=\"fig " + f.state + "\"><a href=\"" + esc(f.file) + "\"><img src=\"" + esc(f.file) +
                  "\" alt=\"" + esc(f.file) + "\" loading=\"eager\"></a><figcaption>" +
                  esc(fs::path(f.file).filename().string());
  if (f.state == "changed")
    h += " <b class=\"changed\">changed: " + num(100 * f.differing_fraction) + " % of pixels</b>";
  else if (f.state == "same")
    h += " <span class=\"same\">unchanged</span>";
  else
    h += " <span class=\"new\">" + f.state + "</span>";
  h += "</figcaption></figure>\n";
  if (f.state == "changed") {
    h += "<div class=\"triple\" data-figure=\"" + esc(f.file) + "\"><figure><a href=\"" + esc(f.previous) +
         "\"><img src=\"" + esc(f.previous) + "\" alt=\"previous\"></a><figcaption>previous</figcaption></figure>";
    h += "<figure><a href=\"" + esc(f.file) + "\"><img src=\"" + esc(f.file) +
         "\" alt=\"new\"></a><figcaption>new</figcaption></figure>";
    if (!f.diff.empty())
      h += "<figure><a href=\"" + esc(f.diff) + "\"><img src=\"" + esc(f.diff) +
           "\" alt=\"difference\"></a><figcaption>difference (red: beyond tolerance)</figcaption></figure>";
    h += "</div>\n";
  }
  return h;
}

std::string opt_num(const std::optional<double>& v) { return v ? num(*v) : std::string("&mdash;"); }

// A table of figures; with `compare`, the previous night's value and the
// difference beside each (a row that changed is marked).
std::string figures_table(const std::string& cls, const std::string& title, const std::vector<RunFigure>& rows,
                          bool compare) {
  std::string h = "<table class=\"" + cls + "\"><tr><th>" + esc(title) + "</th><th>unit</th>" +
                  (compare ? "<th>previous</th><th>new</th><th>difference</th>" : "<th>value</th>") + "</tr>";
  for (const auto& r : rows) {
    const auto d = r.difference();
    const bool changed = compare && d && *d != 0;
    h += "<tr class=\"" + cls + "-row" + (changed ? " changed" : "") + "\" data-name=\"" + esc(r.name) + "\"";
    h += " data-value=\"" + (r.value ? num(*r.value) : std::string()) + "\"";
    if (compare) h += " data-difference=\"" + (d ? num(*d) : std::string()) + "\"";
    h += "><td>" + esc(r.name) + "</td><td>" + esc(r.unit) + "</td>";
    if (compare) h += "<td>" + opt_num(r.previous) + "</td>";
    h += "<td>" + opt_num(r.value) + "</td>";
    if (compare) h += "<td>" + opt_num(d) + "</td>";
    h += "</tr>";
  }
  return h + "</table>\n";
}

// The report's wall stresses over the window (report walls section,
// pipelines/run/window_report): mean +- standard error per wall.
std::string walls_table(const json& rep) {
  if (!rep.contains("walls") || !rep["walls"].is_object()) return "";
  auto pm = [](const json& e) {
    const json m = e.value("mean", json()), s = e.value("stderr", json());
    return (m.is_number() ? num(m.get<double>()) : std::string("&mdash;")) + " &plusmn; " +
           (s.is_number() ? num(s.get<double>()) : std::string("&mdash;"));
  };
  std::string h = "<table class=\"walls\"><tr><th>wall stresses over the window [" +
                  esc(rep["walls"].value("unit", "Pa")) + "]</th><th>sigma</th><th>tau</th><th>tau/sigma</th></tr>";
  for (const auto& w : rep["walls"].value("walls", json::array()))
    h += "<tr class=\"wall\" data-wall=\"" + esc(w.value("wall", "")) + "\"><td>" + esc(w.value("wall", "")) +
         (w.value("deformable", false) ? " (deformable)" : "") + "</td><td>" + pm(w.value("sigma", json::object())) +
         "</td><td>" + pm(w.value("tau", json::object())) + "</td><td>" +
         pm(w.value("tau_over_sigma", json::object())) + "</td></tr>";
  return h + "</table>\n";
}

// The run's figures, profiles apart, and its movies.
struct Figures {
  std::string figures, profiles, movies;
};

Figures figures_of(const fs::path& out, const fs::path& dir, const json& rep, bool same_inputs, Card& c) {
  Figures f;
  for (const auto& o : rep.value("outputs", json::array())) {
    const fs::path p = dir / o.get<std::string>();
    const std::string orel = fs::relative(p, out).generic_string();
    if (p.extension() == ".png" && fs::exists(p)) {
      const FigureChange fc = compare_figure(out, orel);
      if (fc.state == "changed") {
        c.changed.push_back(orel);
        if (same_inputs) c.nondeterministic = true;
      }
      // Profile plots (velocity_profile.png: u/U against y/H, and the
      // solid-fraction and grain-centre ones) have a block of their own.
      (p.filename().string().find("profile") != std::string::npos ? f.profiles : f.figures) += figure_cell(fc);
    } else if (p.extension() == ".mp4" && fs::exists(p)) {
      f.movies += "<video controls preload=\"metadata\" src=\"" + esc(orel) + "\"></video>\n";
    }
  }
  return f;
}

// The card's body for a run with a report: timings, fidelity and skipping,
// what the plan skipped, figures, profiles, wall stresses, what changed.
void report_sections(const fs::path& out, const fs::path& dir, const json& rep, const json& prev, Card& c) {
  const std::string rel = fs::relative(dir, out).generic_string();
  std::string& h = c.html;
  h += "<table class=\"timings\"><tr><th>stage</th><th>seconds</th></tr>";
  for (const auto& [k, v] : rep["stages"].items())
    if (v.is_number()) h += "<tr><td>" + esc(k) + "</td><td>" + num(v.get<double>()) + "</td></tr>";
  h += "</table>\n" + figures_table("fidelity", "fidelity and skipping", fidelity_and_skipping(rep), false);
  h += "<details><summary>skipped by the plan</summary><ul>";
  for (const auto& s : rep["stages"].value("skipped", json::array()))
    h += "<li>" + esc(s.value("what", "")) + ": " + esc(s.value("reason", "")) + "</li>";
  h += "</ul></details>\n";
  const bool same_inputs = prev.is_object() &&
                           text_of(dir / "config.json") == text_of(previous_dir(out) / rel / "config.json") &&
                           prev.value("granfem_version", "") == rep.value("granfem_version", "");
  const Figures f = figures_of(out, dir, rep, same_inputs, c);
  if (c.nondeterministic)
    h += "<p class=\"alarm\">non-deterministic: a figure changed although neither the config nor the granfem "
         "version did</p>\n";
  h += "<div class=\"figures\">\n" + f.figures + "</div>\n" + f.movies;
  if (!f.profiles.empty()) h += "<h3>profiles</h3><div class=\"figures profiles\">\n" + f.profiles + "</div>\n";
  h += walls_table(rep);
  h += "<h3>what changed since the previous night</h3>\n";
  if (!prev.is_object()) h += "<p class=\"new\">no previous night for this run</p>\n";
  h += figures_table("key-numbers", "key number", key_numbers(rep, prev, dir, previous_dir(out) / rel), true);
  h += "<details><summary>every number of the energy ledger and contact summary</summary>" +
       figures_table("numbers", "number", other_numbers(rep, prev), true) + "</details>\n";
  h += "<details><summary>all counters</summary><table class=\"counters\"><tr><th>counter</th><th>value</th></tr>";
  if (rep["counters"].is_object())
    for (const auto& [k, v] : rep["counters"].items())
      h += "<tr><td>" + esc(k) + "</td><td>" + esc(v.dump()) + "</td></tr>";
  h += "</table></details>\n";
}

// One run's card. [in] entry: its nightly.json entry; dir: its folder.
Card run_card(const fs::path& out, const json& entry, const fs::path& dir) {
  Card c;
  const json rep = output::read_json_or_null(dir / "report.json");
  const json prev = output::read_json_or_null(previous_dir(out) / fs::relative(dir, out) / "report.json");
  const std::string rel = fs::relative(dir, out).generic_string();
  const std::string status = entry.value("status", "?");
  std::string& h = c.html;
  h += "<section class=\"card " + std::string(status == "ok" ? "ok" : "failed") + "\" id=\"run-" + esc(rel) +
       "\">\n<h2>" + esc(entry.value("run", rel)) + " <span class=\"status\">" + esc(status) + "</span></h2>\n";
  h += "<p class=\"notes\">" + esc(entry.value("solve", "")) + "; " + esc(entry.value("render", "")) + "</p>\n";
  h += "<p class=\"links\"><a href=\"" + esc(rel) + "/report.json\">report.json</a> · <a href=\"" + esc(rel) +
       "/config.json\">config.json</a></p>\n";
  if (rep.is_object()) report_sections(out, dir, rep, prev, c);
  h += "</section>\n";
  return c;
}

// A night a signal ended: which runs it stopped (each resumable from its
// checkpoint) and which it kept from starting.
std::string interruption_notice(const json& in) {
  std::string h = "<div class=\"alarm\" id=\"interrupted\" data-signal=\"" + esc(in.value("signal", "")) +
                  "\">The night was interrupted by " + esc(in.value("signal", "")) +
                  " (exit code 3). Runs stopped, each with a checkpoint (granfem run --resume continues it):<ul>";
  for (const auto& r : in.value("runs", json::array()))
    h += "<li class=\"interrupted-run\">" + esc(r.get<std::string>()) + "</li>";
  h += "</ul>Runs not started:<ul>";
  for (const auto& r : in.value("runs_not_started", json::array()))
    h += "<li class=\"not-started-run\">" + esc(r.get<std::string>()) + "</li>";
  return h + "</ul></div>\n";
}

const char* kStyle = R"(<style>
body{font-family:DejaVu Sans,sans-serif;margin:1em;background:#fafafa}
.summary{background:#fff;border:1px solid #ccc;padding:.5em 1em}
.card{background:#fff;border:1px solid #ccc;border-left:6px solid #3a3;margin:1em 0;padding:.5em 1em}
.card.failed{border-left-color:#c33} .status{font-size:.7em;color:#555} .alarm{color:#fff;background:#c33;padding:.3em}
.figures{display:flex;flex-wrap:wrap;gap:8px} figure{margin:0} img{width:240px;border:1px solid #ddd}
.triple{display:flex;gap:8px;background:#fee;padding:4px;margin:4px 0} .changed{color:#c33}
table{border-collapse:collapse;margin:.3em 0;font-size:.85em} td,th{border:1px solid #ddd;padding:1px 6px}
tr.changed td{background:#fee} h3{font-size:1em;margin:.6em 0 .2em} .profiles img{width:320px}
video{width:480px}
</style>)";

// Writes into the page whether every image and movie loaded, for the reader
// and for a headless browser's DOM dump.
const char* kLoadCheck = R"(<script>
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0, broken = [];
  for (var i = 0; i < imgs.length; ++i)
    if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok; else broken.push(imgs[i].getAttribute('src'));
  var el = document.getElementById('load-check');
  el.setAttribute('data-images-ok', ok);
  el.setAttribute('data-images-broken', broken.length);
  el.textContent = ok + ' image(s) loaded' + (broken.length ? ', broken: ' + broken.join(', ') : '');
});
(function () {
  var vids = document.getElementsByTagName('video'), ok = 0, bad = 0;
  function mark() {
    var el = document.getElementById('load-check');
    el.setAttribute('data-videos-ok', ok);
    el.setAttribute('data-videos-broken', bad);
  }
  mark();
  for (var i = 0; i < vids.length; ++i) {
    if (vids[i].readyState >= 1) { ++ok; continue; }
    vids[i].addEventListener('loadedmetadata', function () { ++ok; mark(); });
    vids[i].addEventListener('error', function () { ++bad; mark(); });
  }
  mark();
})();
</script>)";

}  // namespace

json write_report_page(const NightlyPlan& plan, const json& summary) {
  const fs::path& out = plan.out;
  std::error_code ec;
  fs::remove_all(page_dir(out), ec);
  std::string cards;
  json changes = {{"changed_figures", json::array()}, {"nondeterministic", json::array()}};
  int runs = 0, failed = 0;
  double seconds = 0;
  for (const auto& c : summary["configs"]) {
    if (!c.contains("runs")) {
      ++failed;
      cards += "<section class=\"card failed\"><h2>" + esc(c.value("config", "")) + " <span class=\"status\">" +
               esc(c.value("status", "")) + "</span></h2></section>\n";
      continue;
    }
    const fs::path cout = c.value("out", "");
    const json sweep = output::read_json_or_null(cout / "sweep.json");
    if (sweep.is_object() && !sweep.value("figures", json::array()).empty()) {
      std::string figs;
      for (const auto& f : sweep["figures"]) {
        const FigureChange fc = compare_figure(out, fs::relative(cout / f.get<std::string>(), out).generic_string());
        if (fc.state == "changed") changes["changed_figures"].push_back(fc.file);
        figs += figure_cell(fc);
      }
      const std::string rel = fs::relative(cout, out).generic_string();
      cards += "<section class=\"card sweep\"><h2>" + esc(rel) + " <span class=\"status\">sweep</span></h2>" +
               "<p class=\"links\"><a href=\"" + esc(rel) + "/sweep.json\">sweep.json</a></p><div class=\"figures\">" +
               figs + "</div></section>\n";
    }
    for (const auto& r : c["runs"]) {
      ++runs;
      failed += r.value("status", "") == "ok" ? 0 : 1;
      const fs::path dir = r.value("folder", "");
      seconds += stage_seconds(output::read_json_or_null(dir / "report.json"));
      const Card card = run_card(out, r, dir);
      cards += card.html;
      for (const auto& f : card.changed) changes["changed_figures"].push_back(f);
      if (card.nondeterministic) changes["nondeterministic"].push_back(r.value("run", ""));
    }
  }
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>granfem nightly</title>" +
                  std::string(kStyle) + "</head><body>\n<h1>granfem nightly</h1>\n<div class=\"summary\">\n";
  if (!changes["nondeterministic"].empty()) {
    std::string list;
    for (const auto& n : changes["nondeterministic"]) list += (list.empty() ? "" : ", ") + n.get<std::string>();
    h += "<p class=\"alarm\" id=\"nondeterminism\">Non-determinism: figures changed although neither config nor "
         "granfem version changed: " +
         esc(list) + "</p>\n";
  }
  if (summary.contains("interrupted")) h += interruption_notice(summary["interrupted"]);
  h += "<p id=\"night\" data-runs=\"" + std::to_string(runs) + "\" data-failed=\"" + std::to_string(failed) +
       "\" data-changed=\"" + std::to_string(changes["changed_figures"].size()) + "\">" + std::to_string(runs) +
       " run(s): " + std::to_string(summary.value("solved", 0)) + " solved, " +
       std::to_string(summary.value("solve_skipped", 0)) + " re-used, " + std::to_string(summary.value("rendered", 0)) +
       " rendered, " + std::to_string(failed) + " failed; " + num(seconds) + " s of run time; granfem " +
       esc(summary.value("granfem_version", "")) + "</p>\n";
  h += "<p>figures changed since the previous night: " + std::to_string(changes["changed_figures"].size());
  h += " (a pixel differs when a channel differs by more than " + std::to_string(kChannelTolerance) + "/255)</p>\n";
  h += "<ul class=\"changed-list\">";
  for (const auto& f : changes["changed_figures"])
    h += "<li class=\"changed-figure\">" + esc(f.get<std::string>()) + "</li>";
  h += "</ul>\n<p id=\"load-check\"></p>\n<p><a href=\"nightly.json\">nightly.json</a></p>\n</div>\n";
  h += cards + kLoadCheck + "\n</body></html>\n";
  output::write_file_atomic(out / "index.html", h);
  return changes;
}

}  // namespace granfem::nightly
