// The pipeline's part of a checkpoint: what the run recorded so far (frames,
// the VTU series, the outputs list, the samplers' sums), so that --resume
// restarts the loop at the checkpoint's step with nothing solved again
// (checkpoint.hpp holds the solver's part).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/output/vtu_writer.hpp"
#include "pipelines/run/history_sampler.hpp"
#include "pipelines/run/profile_sampler.hpp"
#include "pipelines/run/render_stage.hpp"

namespace granfem::run {

// Views of the run's records; the samplers may be absent (not requested).
struct PipelineRecords {
  std::vector<FrameEntry>& frames;
  std::vector<output::PvdEntry>& pvd;
  std::vector<std::string>& outputs;
  HistorySampler* hist = nullptr;
  ProfileSampler* prof = nullptr;
};

std::vector<char> save_pipeline_state(const PipelineRecords& r);
// Appends the saved records to r. Throws Error naming `from` for a blob that
// is not one, or that holds samples this config does not record.
void restore_pipeline_state(PipelineRecords& r, const std::vector<char>& in, const std::filesystem::path& from);

}  // namespace granfem::run
