// Means and standard errors of a time series of correlated samples by block
// averaging (Flyvbjerg & Petersen, J. Chem. Phys. 91 (1989) 461): the window's
// samples are cut into n_b consecutive blocks of equal length; when a block is
// much longer than the correlation time the block means are independent and
// the standard error of the mean is their standard deviation / sqrt(n_b).
// Alongside, the integrated autocorrelation time of the samples (Sokal's
// automatic window, "Monte Carlo methods in statistical mechanics", 1997,
// sec. 3: the smallest M with M >= 5 tau(M)), so that a reader can see whether
// the blocks were long enough (block length >> 2 tau_int). Also the linear
// drift of the block means (least squares) with its standard error: a
// steadiness test.
#pragma once
#include <vector>

#include "solver/core/types.hpp"

namespace granfem::run {

struct BlockEstimate {
  Real mean = 0;            // of the samples used [unit of x]
  Real stderr_mean = 0;     // standard error of the mean from the block means; NaN with < 2 blocks
  int n_samples = 0;        // samples used (the first n mod n_b of the window are dropped)
  int n_blocks = 0;         // [-]
  int block_size = 0;       // samples per block [-]
  Real tau_int = 0;         // integrated autocorrelation time [samples]; 0.5 = uncorrelated
  std::vector<Real> means;  // the block means, in time order
};

// [in] x: the window's samples in time order; n_blocks >= 2 (fewer samples
// than blocks: one sample per block). Empty x: mean and errors NaN.
BlockEstimate block_estimate(const std::vector<Real>& x, int n_blocks);

// The ratio of two series' means (tau / sigma) and its standard error by the
// delta method on the block means: d_b = a_b - R b_b, SE(R) = SE(d) / |<b>|.
struct RatioEstimate {
  Real ratio = 0, stderr_ratio = 0;
};
RatioEstimate ratio_estimate(const BlockEstimate& a, const BlockEstimate& b);

// Integrated autocorrelation time of x [samples] (Sokal window, c = 5);
// 0.5 for uncorrelated samples or a constant series.
Real integrated_autocorrelation_time(const std::vector<Real>& x);

// Least-squares line through the block means against their block-centre
// times: slope [unit/s] and its standard error (from the residuals, n_b - 2
// degrees of freedom; NaN with fewer than 3 blocks).
struct LinearDrift {
  Real slope = 0, stderr_slope = 0;
};
// [in] means: block means; t0, t1: the window's first and last sample times [s].
LinearDrift linear_drift(const std::vector<Real>& means, Real t0, Real t1);

}  // namespace granfem::run
