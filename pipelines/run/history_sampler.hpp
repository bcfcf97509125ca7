// Time histories: the energy ledger, the kinetic energy of the cell
// and of chosen grains (the paper's Fig. 9-10), the walls' loads and
// stresses (wall_loads.hpp), von Mises of chosen elements
// by id, by nearest point, or as a grain's maximum (Fig. 8). Von Mises is
// evaluated only at the samples' elements (ExplicitSolver::von_mises_of), so a
// histories-only run never computes the whole field.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/config/outputs_spec.hpp"
#include "pipelines/output/csv_table.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

class HistorySampler {
 public:
  // [in] spec: what to record; model: to resolve element ids, points and grains
  // (throws granfem::Error naming the /outputs/histories entry when one is
  // out of range).
  // bulk: the energy table has a bulk_viscosity_dissipated column (runs
  // with bulk viscosity on; the others' tables keep their columns).
  HistorySampler(const config::HistoriesSpec& spec, const Model& model, bool bulk = false);

  // Records one row of every table at the solver's current state (one ledger pass).
  void sample(ExplicitSolver& s);
  // Writes the tables into `folder` (atomically). [out] written: paths appended.
  void write(const std::filesystem::path& folder, std::vector<std::filesystem::path>& written) const;
  // Element evaluations of von Mises one sample costs (the plan tests use it).
  Step von_mises_cost() const;
  const output::CsvTable* table(const std::string& name) const;  // "energy", "cell_kinetic_energy", "walls", ...
  // Checkpoints (--resume restarts): the rows recorded so far. [out] out: a
  // section is appended. restore_state() on a sampler built from the same spec
  // and model (no rows yet) throws granfem::Error on another layout.
  void save_state(std::vector<char>& out) const;
  void restore_state(const std::vector<char>& in);

 private:
  struct VmTarget {
    Index block = 0, elem_begin = 0, elem_end = 0;  // [elem_begin, elem_end) of the block
  };
  config::HistoriesSpec spec_;
  bool bulk_ = false;  // the bulk viscosity column
  std::vector<VmTarget> vm_;
  std::vector<std::pair<std::string, output::CsvTable>> tables_;
  output::CsvTable* energy_ = nullptr;
  output::CsvTable* cell_ke_ = nullptr;
  output::CsvTable* grain_ke_ = nullptr;
  output::CsvTable* vm_table_ = nullptr;
  output::CsvTable* walls_ = nullptr;       // per wall: fn, ft [N/m], sigma, tau [Pa] (solver/time/wall_loads.hpp)
  std::vector<WallLoad> loads_, impulses_;  // scratch of sample()
  // The walls' impulses at the previous sample (ExplicitSolver::wall_impulses):
  // walls.csv's rows are the mean loads over each sampling interval.
  bool have_previous_ = false;
  Real previous_time_ = 0;
  std::vector<WallLoad> previous_impulses_;
  std::vector<Real> wall_row(ExplicitSolver& s);
};

}  // namespace granfem::run
