#include "pipelines/run/plan.hpp"

#include <algorithm>
#include <cmath>

namespace granfem::run {

// Step counts are clamped to 2^62 before the conversion: a double beyond
// int64's range converts to an undefined value. Validation refuses runs of
// over 2^53 steps (config/run_limits.hpp), so no valid config meets the clamp.
constexpr Real max_step_count = 4611686018427387904.0;  // 2^62

Step step_of_time(Real t, Real dt) {
  if (t <= 0) return 0;
  return static_cast<Step>(std::ceil(std::min(t / dt * (1 - 1e-9), max_step_count)));
}

namespace {

// Interval in steps of a time interval (at least one step).
Step interval_steps(Real every, Real dt) {
  return std::max<Step>(1, static_cast<Step>(std::llround(std::min(every / dt, max_step_count))));
}

Schedule image_schedule(const config::ImageSeriesSpec& s, Real dt, Step last) {
  Schedule sc;
  sc.active = s.enabled;
  if (!s.enabled) return sc;
  if (s.every > 0) sc.interval = interval_steps(s.every, dt);
  for (Real t : s.times) sc.steps.insert(std::min(last, step_of_time(t, dt)));
  sc.at_end = s.at_end;
  return sc;
}

}  // namespace

Plan make_plan(const config::RunConfig& c, Real dt, Step max_steps, bool render_available) {
  Plan p;
  p.dt = dt;
  const Real t_end = c.solver.t_end;
  p.last_step = std::max<Step>(1, step_of_time(t_end, dt));
  if (max_steps > 0) p.last_step = std::min(p.last_step, max_steps);
  const config::OutputsSpec& o = c.outputs;

  p.fringes = image_schedule(o.fringes, dt, p.last_step);
  p.force_chains = image_schedule(o.force_chains, dt, p.last_step);
  if (o.movie.enabled) {
    p.movie.active = true;
    p.movie.interval = std::max<Step>(1, p.last_step / (o.movie.frames - 1));
    p.movie.at_end = true;
  }
  if (o.vtu.enabled) {
    p.vtu.active = true;
    p.vtu.interval = interval_steps(o.vtu.every > 0 ? o.vtu.every : t_end / 50, dt);
    p.vtu.at_end = true;
  }
  if (o.histories.enabled) {
    p.histories.active = true;
    p.histories.interval = interval_steps(o.histories.every > 0 ? o.histories.every : t_end / 500, dt);
    p.histories.at_end = true;
  }
  if (o.profiles.enabled) {
    const Real to = o.profiles.to > 0 ? std::min(o.profiles.to, t_end) : t_end;
    p.profiles.active = true;
    p.profiles.from = step_of_time(o.profiles.from, dt);
    p.profiles.to = step_of_time(to, dt);
    p.profiles.interval = interval_steps(o.profiles.every > 0 ? o.profiles.every : (to - o.profiles.from) / 100, dt);
    // A --steps run that ends before the window still writes its profile of
    // the last state, so a smoke run shows every requested output.
    if (p.last_step < p.profiles.from) {
      p.profiles.steps.insert(p.last_step);
      p.skipped.push_back({"profiles window", "the run ends (step " + std::to_string(p.last_step) +
                                                  ") before the window starts (step " +
                                                  std::to_string(p.profiles.from) + "): last state only"});
    }
  }
  if (o.checkpoints.enabled) {
    p.checkpoints.active = true;
    p.checkpoints.interval = interval_steps(o.checkpoints.every > 0 ? o.checkpoints.every : t_end / 10, dt);
    p.checkpoints.from = p.checkpoints.interval;  // no checkpoint of the initial state
  }

  p.any_frames = p.fringes.active || p.force_chains.active || p.movie.active || p.vtu.active;
  const bool images = p.fringes.active || p.force_chains.active || p.movie.active;
  const bool plots = o.plots && (p.histories.active || p.profiles.active);
  p.render_images = images && render_available;
  p.render_plots = plots && render_available;
  p.encoder = p.movie.active && render_available;

  auto skip = [&](bool cond, const char* what, const char* reason) {
    if (cond) p.skipped.push_back({what, reason});
  };
  skip(!p.any_frames, "frames", "no fringe image, force-chain image, movie or VTU requested");
  skip(!(p.fringes.active || p.movie.active || p.vtu.active), "von Mises field",
       "no fringe image, movie or VTU requested; von Mises evaluated only at history samples");
  skip(!(p.force_chains.active || (p.fringes.active && o.fringes.force_chains) ||
         (p.movie.active && o.movie.force_chains)),
       "contact pair forces", "no force chains requested");
  skip(!p.fringes.active, "fringe images", "not requested (outputs.fringes)");
  skip(!p.force_chains.active, "force-chain images", "not requested (outputs.force_chains)");
  skip(!p.movie.active, "movie encoder", "no movie requested (outputs.movie)");
  skip(!p.vtu.active, "VTU series", "not requested (outputs.vtu)");
  skip(!p.histories.active, "histories", "not requested (outputs.histories)");
  skip(!p.profiles.active, "profiles", "not requested (outputs.profiles)");
  skip(!p.checkpoints.active, "checkpoints", "not requested (outputs.checkpoints)");
  skip(!o.plots && (p.histories.active || p.profiles.active), "plots", "outputs.plots is false");
  skip(!images && !plots, "GL context", "nothing to render");
  skip((images || plots) && !render_available, "render stage",
       "granfem_render cannot draw in this build; frames and CSVs are kept for a later re-render");
  return p;
}

}  // namespace granfem::run
