// Profiles across the gap, averaged over the samples of a time window
// (the paper's Fig. 4 velocity profile u/U against y/H, and the
// solid-fraction profile of Fig. 11b):
//  - velocity: per bin of y, the mass-weighted mean x velocity of the nodes
//    in the bin (node velocities at t - dt/2), over U = the largest wall speed;
//  - solid fraction: per bin, the area of the elements whose centroid lies in
//    the bin over the bin's area (length x H / bins). Binning by centroid is
//    exact on average for elements much smaller than a bin (0.6 mm elements,
//    2 mm bins at 20 bins in 1.7 in).
// y is measured from the bottom wall line, H is the wall-to-wall gap. A
// deformable wall's strip (body shape "deformable_wall") is a wall here: its
// inner face is the wall line, its prescribed speed a wall speed, and its
// nodes and elements are not binned (the profiles are of the grains).
// With by_grain_centre, the grains are also binned by centre
// (grain_profile_sampler.hpp, profiles_grains.csv), and a bin no node entered
// is NaN in profiles.csv.
#pragma once
#include <filesystem>
#include <optional>
#include <vector>

#include "pipelines/config/outputs_spec.hpp"
#include "pipelines/output/csv_table.hpp"
#include "pipelines/run/grain_profile_sampler.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::run {

class ProfileSampler {
 public:
  // [in] spec: bins and quantities; m: the model (walls give y0 and H, periodic x the length).
  ProfileSampler(const config::ProfilesSpec& spec, const Model& m);
  void sample(const ExplicitSolver& s);
  std::size_t samples() const { return samples_; }
  // The averaged profile: y/H, y, u/U, u, solid fraction, per bin.
  output::CsvTable table() const;
  const GrainProfileSampler* grains() const { return grains_ ? &*grains_ : nullptr; }
  void write(const std::filesystem::path& folder, std::vector<std::filesystem::path>& written) const;
  Real wall_speed() const { return U_; }
  // Checkpoints (--resume restarts): the sums over the samples so far. [out]
  // out: a section is appended. restore_state() throws granfem::Error on a
  // blob of another bin count.
  void save_state(std::vector<char>& out) const;
  void restore_state(const std::vector<char>& in);

 private:
  config::ProfilesSpec spec_;
  Real y0_ = 0, H_ = 1, length_ = 1, U_ = 1;
  std::vector<Real> momentum_, mass_, area_;  // sums over samples per bin
  std::vector<char> wall_body_;               // per body: a deformable wall's strip (not binned)
  bool any_wall_body_ = false;
  std::size_t samples_ = 0;
  std::optional<GrainProfileSampler> grains_;  // by_grain_centre
  std::vector<GrainSample> grain_scratch_;
  std::vector<Real> area_scratch_;  // this sample's area per bin [m^2]
  void sample_grains(const Model& m, const Nodes& n);  // n: the solver's current_nodes()
};

}  // namespace granfem::run
