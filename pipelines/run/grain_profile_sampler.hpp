// Profiles across the gap binned by grain centre (the convention of the
// molecular-dynamics Couette literature, e.g. Campbell & Brennen, J. Fluid
// Mech. 151 (1985) 167; Lun, J. Fluid Mech. 328 (1996) 1), with their standard
// errors: per bin of the grains' centre heights y, over the samples of the
// window,
//   u/U        mean x velocity of the grains (each grain counts once a sample),
//   T/U^2      granular temperature 0.5 (<(vx - u)^2> + <vy^2>) / U^2,
//   omega R/U  spin (R the grain's equal-area radius),
//   the count of grain-centre samples,
// each with a standard error from block averages (block_statistics.hpp: the
// window's samples in consecutive blocks, each block's estimate, their spread
// / sqrt(blocks)) and the integrated autocorrelation time of the bin's
// per-sample mean velocity. A bin no grain centre ever entered has no value:
// NaN (not 0, which is a velocity).
#pragma once
#include <vector>

#include "pipelines/output/csv_table.hpp"
#include "solver/core/types.hpp"

namespace granfem::run {

// One grain at one sample.
struct GrainSample {
  Real y = 0;           // centre height above the bottom wall line [m]
  Real vx = 0, vy = 0;  // centre-of-mass velocity [m/s]
  Real omega_r = 0;     // spin x equal-area radius [m/s]
};

class GrainProfileSampler {
 public:
  // [in] bins, H: the gap [m]; U: the velocity scale [m/s]; blocks >= 2.
  GrainProfileSampler(int bins, Real H, Real U, int blocks);
  // Records one sample. [in] grains: every grain's state (centres outside
  // [0, H] go to the end bins); area: per bin the material area of this
  // sample over the bin's area (solid fraction; empty = not recorded).
  void add_sample(const std::vector<GrainSample>& grains, const std::vector<Real>& solid_fraction);
  std::size_t samples() const { return n_samples_; }
  // Columns: y_over_H, grain_samples, u_over_U, u_over_U_stderr, T_over_U2,
  // T_over_U2_stderr, omegaR_over_U, omegaR_over_U_stderr, solid_fraction,
  // solid_fraction_stderr, tau_int_samples, blocks, block_size.
  output::CsvTable table() const;

  // The recorded sums, for checkpoints (per sample and bin: count, sum vx,
  // sum vx^2, sum vy^2, sum omega R, solid fraction).
  const std::vector<Real>& records() const { return rec_; }
  void set_records(const std::vector<Real>& rec);  // throws granfem::Error on a partial sample

  static constexpr int fields = 6;

 private:
  int bins_;
  Real H_, U_;
  int blocks_;
  std::size_t n_samples_ = 0;
  std::vector<Real> rec_;  // [sample][bin][field]
};

}  // namespace granfem::run
