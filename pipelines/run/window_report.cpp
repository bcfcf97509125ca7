// Window statistics of the histories (see window_report.hpp).
#include "pipelines/run/window_report.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pipelines/run/block_statistics.hpp"

namespace granfem::run {

using nlohmann::json;

namespace {

// JSON has no NaN: an undefined value is null.
json num(Real v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// One column's samples at t >= from (column 0 is the time) and their time span.
struct Window {
  std::vector<std::size_t> rows;
  Real t0 = 0, t1 = 0;
};
Window window_rows(const output::CsvTable& t, Real from) {
  Window w;
  for (std::size_t r = 0; r < t.n_rows(); ++r)
    if (t.at(r, 0) >= from) w.rows.push_back(r);
  if (!w.rows.empty()) {
    w.t0 = t.at(w.rows.front(), 0);
    w.t1 = t.at(w.rows.back(), 0);
  }
  return w;
}
std::vector<Real> column(const output::CsvTable& t, const Window& w, std::size_t c) {
  std::vector<Real> v;
  for (std::size_t r : w.rows) v.push_back(t.at(r, c));
  return v;
}

json estimate_json(const BlockEstimate& e) {
  return {{"mean", num(e.mean)}, {"stderr", num(e.stderr_mean)}, {"tau_int_samples", num(e.tau_int)}};
}

json window_json(const Window& w, const BlockEstimate& e, Real from) {
  json j = {{"from", from},           {"first_sample", w.t0}, {"last_sample", w.t1},
            {"samples", e.n_samples}, {"blocks", e.n_blocks}, {"block_size", e.block_size}};
  // Block means are independent only when a block spans many correlation
  // times (Flyvbjerg & Petersen 1989): say so when it does not.
  if (e.n_blocks > 0 && e.block_size < 4 * e.tau_int)
    j["note"] = "blocks shorter than 4 integrated autocorrelation times: the standard errors are underestimated";
  return j;
}

json walls_json(const output::CsvTable& t, const Model& m, Real from, int blocks) {
  const Window w = window_rows(t, from);
  json walls = json::array();
  BlockEstimate first;
  std::vector<std::vector<Real>> tau_of(t.columns().size());
  const std::size_t n_walls = (t.columns().size() - 1) / 4;
  for (std::size_t k = 0; k < n_walls; ++k) {
    const std::size_t c = 1 + 4 * k;  // fn, ft, sigma, tau
    const bool deformable = k >= m.walls.size();
    const Real length = deformable ? m.wall_strips[k - m.walls.size()].length : m.walls[k].length;
    const BlockEstimate sig = block_estimate(column(t, w, c + 2), blocks);
    const BlockEstimate tau = block_estimate(column(t, w, c + 3), blocks);
    const RatioEstimate mu = ratio_estimate(tau, sig);
    if (k == 0) first = sig;
    walls.push_back({{"wall", t.columns()[c].quantity.substr(3)},
                     {"deformable", deformable},
                     {"length", length},
                     {"sigma", estimate_json(sig)},
                     {"tau", estimate_json(tau)},
                     {"tau_over_sigma", {{"mean", num(mu.ratio)}, {"stderr", num(mu.stderr_ratio)}}}});
  }
  json j = {{"unit", "Pa"},
            {"definition",
             "G = force the wall exerts on the grains (the grains exert -G on it); sigma = G.n / L (> 0: "
             "compression), tau = G.t / L with n the wall normal into the cell, t = (-n_y, n_x), L the wall "
             "length, per unit thickness (solver/time/wall_loads.hpp)"},
            {"window", window_json(w, first, from)},
            {"walls", walls}};
  // Momentum balance across the gap: in a steady shear flow the two walls'
  // tau agree. The difference series carries their correlation.
  std::size_t bottom = n_walls, top = n_walls;
  for (std::size_t k = 0; k < n_walls; ++k) {
    const std::string name = t.columns()[1 + 4 * k].quantity.substr(3);
    if (name == "bottom") bottom = k;
    if (name == "top") top = k;
  }
  if (bottom < n_walls && top < n_walls) {
    const std::vector<Real> a = column(t, w, 4 + 4 * top), b = column(t, w, 4 + 4 * bottom);
    std::vector<Real> d(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
    const BlockEstimate e = block_estimate(d, blocks);
    j["tau_top_minus_bottom"] = estimate_json(e);
  }
  return j;
}

json steadiness_json(const output::CsvTable& t, Real from, int blocks) {
  const Window w = window_rows(t, from);
  const BlockEstimate e = block_estimate(column(t, w, 1), blocks);
  const LinearDrift d = linear_drift(e.means, w.t0, w.t1);
  const Real span = w.t1 - w.t0;
  // Drifting: significant (2 standard errors) and not negligible (1 % of the
  // mean over the window: below what the window's profile averages are asked
  // to resolve, +-0.01, and far above round-off, which alone can be
  // "significant" in a cell whose energy is constant).
  const Real relative = d.slope * span / e.mean;
  const bool drifting =
      std::isfinite(d.stderr_slope) && std::abs(d.slope) > 2 * d.stderr_slope && std::abs(relative) > 0.01;
  json j = {{"window", window_json(w, e, from)},
            {"kinetic_energy",
             {{"unit", "J/m"},
              {"mean", num(e.mean)},
              {"stderr", num(e.stderr_mean)},
              {"tau_int_samples", num(e.tau_int)},
              {"block_means", e.means}}},
            {"drift",
             {{"slope", num(d.slope)},
              {"stderr", num(d.stderr_slope)},
              {"unit", "J/m/s"},
              {"relative_over_window", num(relative)},
              {"definition",
               "least-squares slope of the block means against time; levelled off unless |slope| > 2 stderr and the "
               "drift over the window exceeds 1 % of the mean"}}},
            {"levelled_off", !drifting && std::isfinite(d.stderr_slope)}};
  if (drifting) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the kinetic energy still drifts over the window (%.3g %% of its mean, %.2f standard errors): "
                  "the window starts before it has levelled off; start it later (outputs.histories.average_from)",
                  100 * relative, std::abs(d.slope) / d.stderr_slope);
    j["warning"] = buf;
  } else if (!std::isfinite(d.stderr_slope)) {
    j["warning"] = "fewer than 3 blocks in the window: steadiness not judged";
  }
  return j;
}

}  // namespace

Real window_start(const config::HistoriesSpec& spec, Real t_reached) {
  return spec.average_from > 0 ? spec.average_from : 0.5 * t_reached;
}

json window_report(const HistorySampler& h, const config::HistoriesSpec& spec, const Model& model, Real t_reached) {
  json j = json::object();
  const Real from = window_start(spec, t_reached);
  if (const output::CsvTable* t = h.table("walls")) j["walls"] = walls_json(*t, model, from, spec.blocks);
  if (const output::CsvTable* t = h.table("cell_kinetic_energy"))
    j["steadiness"] = steadiness_json(*t, from, spec.blocks);
  return j;
}

}  // namespace granfem::run
