// What a run records at the steps its plan names: history and profile
// samples, frames (with their VTU files), checkpoints, and the flush of the
// recorded files (histories, profiles, the VTU series, the frames index) at
// a checkpoint, at the end and when a run fails. The solve loop asks it once
// per event step (run_scene.cpp).
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/config/run_config.hpp"
#include "pipelines/output/vtu_writer.hpp"
#include "pipelines/run/history_sampler.hpp"
#include "pipelines/run/pipeline_state.hpp"
#include "pipelines/run/plan.hpp"
#include "pipelines/run/profile_sampler.hpp"
#include "pipelines/run/render_stage.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

class RunRecorder {
 public:
  // [in] key: the solver cache key the checkpoints carry; frames and outputs:
  // the run's lists, appended to.
  RunRecorder(const config::RunConfig& c, const Plan& plan, const std::filesystem::path& dir, std::string key,
              ExplicitSolver& solver, std::vector<FrameEntry>& frames, std::vector<std::string>& outputs);
  // The records a checkpoint holds (to restore them on --resume).
  PipelineRecords records();
  // What step k records (its samples, frame and checkpoint).
  void record(Step k);
  // Writes the recorded files; final: lists them in the outputs too.
  void flush(bool final);
  // A checkpoint of step k now (an interruption), unless record(k) wrote
  // one; returns its path relative to the run's folder.
  std::string checkpoint_now(Step k);
  Step frames_recorded() const { return frames_recorded_; }
  Step history_von_mises_cost() const { return hist_ ? hist_->von_mises_cost() : 0; }
  const HistorySampler* histories() const { return hist_ ? &*hist_ : nullptr; }

 private:
  void record_frame(Step k);
  void record_checkpoint(Step k, bool listed = true);

  const config::RunConfig& c_;
  const Plan& plan_;
  std::filesystem::path dir_;
  std::string key_;
  ExplicitSolver& solver_;
  std::vector<FrameEntry>& frames_;
  std::vector<std::string>& outputs_;
  std::optional<HistorySampler> hist_;
  std::optional<ProfileSampler> prof_;
  std::vector<output::PvdEntry> pvd_;
  std::vector<Real> scratch_;
  Step frames_recorded_ = 0;
};

}  // namespace granfem::run
