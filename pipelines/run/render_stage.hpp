// The render stage: frames on disk -> fringe PNGs, force-chain PNGs, the MP4;
// history and profile CSVs -> plots. Reads only what the solve stage wrote
// (frames/index.json, the CSVs), so it re-runs without re-solving when only
// render settings change. Creates a GL context only when something is drawn
// and an encoder only for a movie (the plan decides; counters prove it).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/config/run_config.hpp"
#include "pipelines/run/plan.hpp"

namespace granfem::run {

// One recorded frame and who wants it.
struct FrameEntry {
  Step step = 0;
  Real time = 0;     // [s]
  std::string file;  // relative to the run folder
  bool fringe = false, chains = false, movie = false, vtu = false;
};
nlohmann::json to_json(const std::vector<FrameEntry>& frames);
std::vector<FrameEntry> frames_from_json(const nlohmann::json& j);

struct RenderOutcome {
  std::vector<std::filesystem::path> outputs;  // files written
  std::vector<Skipped> skipped;
  std::int64_t gl_contexts = 0;  // contexts created by this stage
  std::int64_t encoders = 0;     // encoders opened by this stage
};

// [in] run_dir: the run folder; c: its config; frames: from the solve stage;
// plan: what to render. Throws render::RenderError / granfem::Error on failure.
RenderOutcome render_stage(const std::filesystem::path& run_dir, const config::RunConfig& c,
                           const std::vector<FrameEntry>& frames, const Plan& plan);

// Sweep figures overlaying the runs' velocity profiles and kinetic energy
// histories. [in] runs: (label, run folder) pairs. [out] files written.
std::vector<std::filesystem::path> render_sweep_figures(
    const std::filesystem::path& out_dir, const config::RunConfig& c,
    const std::vector<std::pair<std::string, std::filesystem::path>>& runs);

}  // namespace granfem::run
