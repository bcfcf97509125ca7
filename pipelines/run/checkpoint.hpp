// Checkpoints: a binary dump of the state the run has reached, from
// which --resume RESTARTS (no replay): the model's public arrays the
// continuation reads (node positions, velocities and forces -- a ledger pass
// at the checkpoint step leaves f^n computed and the next step reuses it --
// and the walls' displacements), the solver's private state
// (ExplicitSolver::save_state: step, time base, ledger and its sums, counters,
// activity and contact history), and the pipeline's own state (samplers,
// frames list, outputs), keyed to the solver cache key (a checkpoint of
// another config is refused). Element stresses are not state: the total
// co-rotational update computes them from the current positions alone.
// Masses and element data are rebuilt by the solver's constructor from the
// config, so restart = build the scene and the solver as for a fresh run,
// then restore_checkpoint().
//
// Layout (version 2): magic "GFEMCKP2", key, step, time, named arrays of
// doubles, solver blob, pipeline blob. Version 1 files ("GFEMCKP1", the
// replay era: no solver state) are recognised and refused by restore with a
// message saying so.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "solver/core/errors.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

// A checkpoint file that fails its structural checks (truncated, a section
// length beyond the file, trailing bytes): resume skips it for an older one.
// Other refusals (another config's key, the replay-only version) are plain
// Errors: resuming from an older checkpoint would not help.
class DamagedCheckpoint : public Error {
 public:
  using Error::Error;
};

struct CheckpointHeader {
  std::string key;  // solver cache key of the run that wrote it
  Step step = 0;
  Real time = 0;    // [s]
  int version = 2;  // file layout; 1 = no solver state (cannot be restored)
};

// Writes the solver's current state (atomically). [in] key: solver cache key;
// pipeline_state: the caller's own blob (samplers, frames list), stored opaque.
void write_checkpoint(const std::filesystem::path& path, const std::string& key, const ExplicitSolver& s,
                      const std::vector<char>& pipeline_state);
// Reads only the header. Throws granfem::Error naming the path on a bad file.
CheckpointHeader read_checkpoint_header(const std::filesystem::path& path);
// Restores a checkpoint into a solver freshly built (from the same config) on
// `model`: the model's arrays, then the solver's state. [in] key: this run's
// solver cache key (another config's checkpoint is refused). [out] model,
// s: at the checkpoint's state; returns the pipeline blob. Throws
// granfem::Error naming the path and what does not match (DamagedCheckpoint,
// leaving model and s as they were, when the file is damaged).
std::vector<char> restore_checkpoint(const std::filesystem::path& path, const std::string& key, Model& model,
                                     ExplicitSolver& s);
// The checkpoints in `folder` whose header reads, highest step first; the
// messages of those whose header does not are appended to `unreadable`.
std::vector<std::filesystem::path> checkpoints_newest_first(const std::filesystem::path& folder,
                                                            std::vector<std::string>& unreadable);
// The checkpoint of the highest step in `folder`, if any (unreadable files
// are skipped; a version-1 file is returned, restore_checkpoint refuses it).
std::optional<std::filesystem::path> latest_checkpoint(const std::filesystem::path& folder);

}  // namespace granfem::run
