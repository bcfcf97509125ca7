// Block averages (pipelines/run/block_statistics.hpp) on synthetic series
// whose mean, standard error, autocorrelation time and drift are known.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pipelines/run/block_statistics.hpp"
#include "tests/support/gauss_samples.hpp"

namespace granfem::run {
namespace {

using test_support::Gauss;

TEST(BlockStatistics, IndependentSamplesGiveTheirMeanAndSigmaOverRootN) {
  const Real mu = 3, sigma = 2;
  const int n = 1000, reps = 400;
  Gauss g(11);
  Real se2_sum = 0, z2_sum = 0;
  for (int r = 0; r < reps; ++r) {
    std::vector<Real> x(n);
    for (Real& v : x) v = mu + sigma * g();
    const BlockEstimate e = block_estimate(x, 10);
    ASSERT_EQ(e.n_blocks, 10);
    ASSERT_EQ(e.block_size, 100);
    se2_sum += e.stderr_mean * e.stderr_mean;
    z2_sum += (e.mean - mu) * (e.mean - mu);
  }
  const Real se2_true = sigma * sigma / n;
  // The block estimate of SE^2 is unbiased: its replica mean matches sigma^2 / n
  // to its own scatter, sqrt(2 / 9 / 400) = 2.4 % (9 degrees of freedom per
  // replica); 10 % is 4 of those.
  EXPECT_NEAR(se2_sum / reps / se2_true, 1.0, 0.10);
  // And the means scatter by that SE: the mean squared error over 400
  // replicas has relative scatter sqrt(2 / 400) = 7 %; 30 % is 4 of those.
  EXPECT_NEAR(z2_sum / reps / se2_true, 1.0, 0.30);
}

TEST(BlockStatistics, Ar1SeriesGivesItsIntegratedAutocorrelationTime) {
  // x_t = phi x_{t-1} + e_t: rho(t) = phi^t, tau_int = (1 + phi) / (2 (1 - phi)) = 4.5,
  // var(x) = 1 / (1 - phi^2), SE of the mean sqrt(2 tau var(x) / n).
  const Real phi = 0.8;
  const int n = 200000;
  Gauss g(5);
  std::vector<Real> x(n);
  Real v = 0;
  for (Real& xi : x) xi = v = phi * v + g();
  const BlockEstimate e = block_estimate(x, 100);
  const Real tau = (1 + phi) / (2 * (1 - phi));
  // Sokal's estimate scatters by sqrt(2 (2M + 1) / n) tau ~ 2 % (M ~ 5 tau);
  // its window bias is exp(-5) ~ 0.7 %: 0.3 is about 3 scatters.
  EXPECT_NEAR(e.tau_int, tau, 0.3);
  const Real se_true = std::sqrt(2 * tau / (1 - phi * phi) / n);
  // 100 blocks of 2000 samples (>> tau): the block SE scatters by
  // 1 / sqrt(2 x 99) = 7 %; 25 % is 3.5 of those. The naive SE of independent
  // samples, sqrt(var / n), is off by a factor sqrt(2 tau) = 3: excluded.
  EXPECT_NEAR(e.stderr_mean / se_true, 1.0, 0.25);
  // Uncorrelated samples: tau_int = 1/2.
  std::vector<Real> w(n);
  for (Real& wi : w) wi = g();
  EXPECT_NEAR(integrated_autocorrelation_time(w), 0.5, 0.05);  // scatter sqrt(2 (2M+1) / n) / 2 ~ 0.5 %
}

TEST(BlockStatistics, RemainderSamplesAreDroppedAtTheStartOfTheWindow) {
  // 23 samples in 10 blocks: the first 3 are dropped, blocks of 2.
  std::vector<Real> x;
  for (int i = 0; i < 23; ++i) x.push_back(i);
  const BlockEstimate e = block_estimate(x, 10);
  EXPECT_EQ(e.n_samples, 20);
  EXPECT_EQ(e.block_size, 2);
  EXPECT_EQ(e.means.front(), 3.5);
  EXPECT_EQ(e.means.back(), 21.5);
  EXPECT_EQ(e.mean, 12.5);
  // Empty: undefined, not zero.
  EXPECT_TRUE(std::isnan(block_estimate({}, 10).mean));
}

TEST(BlockStatistics, RatioOfProportionalSeriesIsExact) {
  std::vector<Real> a, b;
  Gauss g(3);
  for (int i = 0; i < 500; ++i) {
    b.push_back(5 + g());
    a.push_back(0.35 * b.back());
  }
  const RatioEstimate r = ratio_estimate(block_estimate(a, 10), block_estimate(b, 10));
  EXPECT_NEAR(r.ratio, 0.35, 1e-15);
  EXPECT_NEAR(r.stderr_ratio, 0.0, 1e-15);
}

TEST(BlockStatistics, LinearDriftRecoversTheSlopeWithinItsError) {
  // Block means of a line plus noise: slope 0.5 per s over [0, 10] s.
  Gauss g(9);
  const int n = 10000;
  std::vector<Real> x(n);
  for (int i = 0; i < n; ++i) x[i] = 1 + 0.5 * (10.0 * i / (n - 1)) + 0.3 * g();
  const BlockEstimate e = block_estimate(x, 10);
  const LinearDrift d = linear_drift(e.means, 0, 10);
  // The block-centre times are within half a sample of the samples' mean
  // times (1e-3 s), so the slope is unbiased; within 4 of its standard errors.
  EXPECT_NEAR(d.slope, 0.5, 4 * d.stderr_slope);
  EXPECT_GT(std::abs(d.slope), 10 * d.stderr_slope);  // a drift this size is detected
  // A level series: no significant drift (|slope| within 3 standard errors).
  for (int i = 0; i < n; ++i) x[i] = 1 + 0.3 * g();
  const BlockEstimate f = block_estimate(x, 10);
  const LinearDrift z = linear_drift(f.means, 0, 10);
  EXPECT_LT(std::abs(z.slope), 3 * z.stderr_slope);
}

}  // namespace
}  // namespace granfem::run
