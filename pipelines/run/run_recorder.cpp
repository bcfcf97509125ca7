// The run's recording at its event steps (see run_recorder.hpp).
#include "pipelines/run/run_recorder.hpp"

#include <cstdio>
#include <utility>

#include "frame/frame.hpp"
#include "pipelines/output/atomic_file.hpp"
#include "pipelines/run/checkpoint.hpp"
#include "pipelines/run/frame_builder.hpp"

namespace granfem::run {

namespace fs = std::filesystem;

namespace {

std::string rel(const fs::path& p, const fs::path& base) { return fs::relative(p, base).generic_string(); }

std::string numbered(const char* pattern, Step k) {
  char name[64];
  std::snprintf(name, sizeof name, pattern, static_cast<long long>(k));
  return name;
}

}  // namespace

RunRecorder::RunRecorder(const config::RunConfig& c, const Plan& plan, const fs::path& dir, std::string key,
                         ExplicitSolver& solver, std::vector<FrameEntry>& frames, std::vector<std::string>& outputs)
    : c_(c), plan_(plan), dir_(dir), key_(std::move(key)), solver_(solver), frames_(frames), outputs_(outputs) {
  if (plan.histories.active) hist_.emplace(c.outputs.histories, solver.model(), c.solver.bulk_viscosity.on());
  if (plan.profiles.active) prof_.emplace(c.outputs.profiles, solver.model());
  if (plan.any_frames) fs::create_directories(dir / "frames");
}

PipelineRecords RunRecorder::records() {
  return {frames_, pvd_, outputs_, hist_ ? &*hist_ : nullptr, prof_ ? &*prof_ : nullptr};
}

void RunRecorder::record(Step k) {
  const Step last = plan_.last_step;
  const bool hist_due = hist_ && plan_.histories.due(k, last);
  const bool prof_due = prof_ && plan_.profiles.due(k, last);
  const bool frame_due = plan_.frame_due(k);
  // Samplers and frames read nodes through the solver's current_nodes() view,
  // which places quiescent grains' nodes only when something reads them.
  if (hist_due) hist_->sample(solver_);
  if (prof_due) prof_->sample(solver_);
  if (frame_due) record_frame(k);
  if (plan_.checkpoints.due(k, last)) record_checkpoint(k);
}

void RunRecorder::record_frame(Step k) {
  const Step last = plan_.last_step;
  FrameEntry e{k,
               solver_.time(),
               numbered("frames/frame_%09lld.gfr", k),
               plan_.fringes.due(k, last),
               plan_.chains_due(k, c_.outputs),
               plan_.movie.due(k, last),
               plan_.vtu.due(k, last)};
  const std::string vtu_name = numbered("frame_%09lld.vtu", k);
  {
    frame::Frame f = make_frame(solver_, plan_.von_mises_field_due(k), e.chains, scratch_);
    if (e.vtu)  // the model's own nodes and cells (no periodic images)
      output::write_file_atomic(dir_ / c_.outputs.vtu.folder / vtu_name, output::vtu_text(f));
    append_periodic_images(f, solver_.model());
    frame::write_frame((dir_ / e.file).string(), f);
    ++frames_recorded_;
  }
  if (e.vtu) {
    pvd_.push_back({e.time, vtu_name});
    outputs_.push_back(rel(dir_ / c_.outputs.vtu.folder / vtu_name, dir_));
  }
  frames_.push_back(e);
}

std::string RunRecorder::checkpoint_now(Step k) {
  const fs::path p = dir_ / c_.outputs.checkpoints.folder / numbered("checkpoint_%09lld.ckpt", k);
  // Not listed in the outputs it carries: the run resumed from it lists, and
  // writes, the same bytes as the uninterrupted run (report.json of the
  // interrupted run names it).
  if (!(plan_.checkpoints.active && plan_.checkpoints.due(k, plan_.last_step))) record_checkpoint(k, false);
  return rel(p, dir_);
}

void RunRecorder::record_checkpoint(Step k, bool listed) {
  const fs::path p = dir_ / c_.outputs.checkpoints.folder / numbered("checkpoint_%09lld.ckpt", k);
  flush(false);                                  // histories so far, consistent with the checkpoint
  if (listed) outputs_.push_back(rel(p, dir_));  // listed in its own pipeline state: a restart lists it once
  write_checkpoint(p, key_, solver_, save_pipeline_state(records()));
}

void RunRecorder::flush(bool final) {
  std::vector<fs::path> written;
  if (hist_) hist_->write(dir_ / c_.outputs.histories.folder, written);
  if (prof_ && prof_->samples() > 0) prof_->write(dir_ / c_.outputs.profiles.folder, written);
  if (!pvd_.empty()) {
    const fs::path p = dir_ / c_.outputs.vtu.folder / "series.pvd";
    output::write_file_atomic(p, output::pvd_text(pvd_));
    written.push_back(p);
  }
  if (!frames_.empty()) output::write_file_atomic(dir_ / "frames" / "index.json", to_json(frames_).dump(2) + "\n");
  if (final)
    for (const auto& w : written) outputs_.push_back(rel(w, dir_));
}

}  // namespace granfem::run
