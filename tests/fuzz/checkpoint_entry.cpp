// The checkpoint fuzz entry (fuzz_entries.hpp): what `granfem run --resume`
// does with a checkpoint of tests/fuzz/checkpoint_config.json's run (run_scene.cpp's
// resume_from_newest_intact): the header, the restore of the model's arrays
// and the solver's state into a freshly built solver, the pipeline state into
// the run's recorder, and then one step from the restored state.
#include <optional>

#include "pipelines/run/cache_key.hpp"
#include "pipelines/run/checkpoint.hpp"
#include "pipelines/run/pipeline_state.hpp"
#include "pipelines/run/plan.hpp"
#include "pipelines/run/run_command.hpp"
#include "pipelines/run/prepare.hpp"
#include "pipelines/run/run_recorder.hpp"
#include "solver/scene/scene_spec.hpp"
#include "tests/fuzz/fuzz_entries.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace granfem::fuzz {

namespace {

// The run whose checkpoints the inputs claim to be, built once.
struct CheckpointRun {
  run::PreparedRun run;
  Model model;  // as build_scene makes it, before the solver sets masses
  SolverSettings settings;
  std::optional<ContactSettings> contact;
  std::string key;
};

const CheckpointRun& checkpoint_run() {
  static const CheckpointRun r = [] {
    auto runs = run::prepare_runs(std::string(GRANFEM_SOURCE_DIR) + "/tests/fuzz/checkpoint_config.json", {});
    CheckpointRun c{runs.front(), build_scene(runs.front().config.scene), runs.front().config.solver, std::nullopt,
                    run::solver_key(runs.front().document.doc, run::RunOptions{}.max_steps)};
    c.settings.threads = 1;
    if (c.run.config.contact.enabled) c.contact = c.run.config.contact;
    return c;
  }();
  return r;
}

}  // namespace

std::string checkpoint_input(const std::uint8_t* data, std::size_t size) {
  const CheckpointRun& base = checkpoint_run();
  const std::string path = write_input("checkpoint_000000001.ckpt", data, size);
  return refusal_of([&] {
    (void)run::read_checkpoint_header(path);
    Model model = base.model;
    ExplicitSolver solver(model, base.settings, base.contact);
    const run::Plan plan = run::make_plan(base.run.config, solver.dt(), run::RunOptions{}.max_steps, true);
    std::vector<run::FrameEntry> frames;
    std::vector<std::string> outputs;
    run::RunRecorder recorder(base.run.config, plan, scratch_dir() + "/run", base.key, solver, frames, outputs);
    const std::vector<char> ps = run::restore_checkpoint(path, base.key, model, solver);
    run::PipelineRecords records = recorder.records();
    run::restore_pipeline_state(records, ps, path);
    solver.step();
  });
}

}  // namespace granfem::fuzz
