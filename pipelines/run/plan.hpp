// The plan: from the requested outputs (OutputsSpec) decide what the solver
// computes and keeps, what is recorded and what is rendered; everything else
// is skipped and listed, with its reason, in report.json.
//  - von Mises: the whole field only at frames that show it (fringe images,
//    movie, VTU); otherwise only at the history samples' elements.
//  - contact pair forces: only at frames that draw force chains.
//  - profiles: only inside their time window.
//  - frames: none when no image, movie or VTU is asked for.
//  - GL context: none when nothing is rendered; encoder: none without a movie.
// Tests prove the skipping by counters (ExplicitSolver::counters(), the run's
// own RunCounters), not by reading this struct.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "pipelines/config/run_config.hpp"
#include "pipelines/run/schedule.hpp"
#include "solver/core/types.hpp"

namespace granfem::run {

struct Skipped {
  std::string what;    // stage or recording, e.g. "frames"
  std::string reason;  // e.g. "no fringe image, force-chain image, movie or VTU requested"
};

struct Plan {
  Step last_step = 0;  // the run ends at this step
  Real dt = 0;         // [s]
  Schedule fringes, force_chains, movie, vtu, histories, profiles, checkpoints;
  bool any_frames = false;     // any of fringes, force_chains, movie, vtu
  bool render_images = false;  // fringe/force-chain PNGs or movie frames (needs a GL context)
  bool render_plots = false;   // history/profile plots (needs a GL context)
  bool encoder = false;        // a movie is encoded
  std::vector<Skipped> skipped;

  bool frame_due(Step s) const {
    return fringes.due(s, last_step) || force_chains.due(s, last_step) || movie.due(s, last_step) ||
           vtu.due(s, last_step);
  }
  // The frame at s carries the whole von Mises field.
  bool von_mises_field_due(Step s) const {
    return fringes.due(s, last_step) || movie.due(s, last_step) || vtu.due(s, last_step);
  }
  // The frame at s carries contact resultants (force chains).
  bool chains_due(Step s, const config::OutputsSpec& o) const {
    return force_chains.due(s, last_step) || (o.fringes.force_chains && fringes.due(s, last_step)) ||
           (o.movie.force_chains && movie.due(s, last_step));
  }
  bool needs_gl() const { return render_images || render_plots; }
  // The first step after s at which anything is recorded (a frame, a sample,
  // a checkpoint), or the last step: a jump between contacts may not pass it.
  Step next_event(Step s) const {
    Step next = last_step;
    for (const Schedule* sc : {&fringes, &force_chains, &movie, &vtu, &histories, &profiles, &checkpoints}) {
      const Step k = sc->next_due(s, last_step);
      if (k >= 0) next = std::min(next, k);
    }
    return next;
  }
};

// [in] c: the run's config; dt: the solver's step [s]; max_steps: --steps (-1 none);
// render_available: whether granfem_render can draw (false: rendering skipped, listed).
Plan make_plan(const config::RunConfig& c, Real dt, Step max_steps, bool render_available);

// The step of time t: the first step whose time is >= t (minus a 1e-9 relative
// allowance, so that t = k dt written in decimal lands on step k).
Step step_of_time(Real t, Real dt);

}  // namespace granfem::run
