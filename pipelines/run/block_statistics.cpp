// Block averages, autocorrelation time and drift (see block_statistics.hpp).
#include "pipelines/run/block_statistics.hpp"

#include <cmath>
#include <limits>

namespace granfem::run {

namespace {
constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();

Real mean_of(const std::vector<Real>& v) {
  Real s = 0;
  for (Real x : v) s += x;
  return s / static_cast<Real>(v.size());
}

// Standard error of the mean of independent values (n - 1 in the variance).
Real stderr_of(const std::vector<Real>& v) {
  const std::size_t n = v.size();
  if (n < 2) return nan;
  const Real m = mean_of(v);
  Real ss = 0;
  for (Real x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<Real>(n - 1) / static_cast<Real>(n));
}
}  // namespace

Real integrated_autocorrelation_time(const std::vector<Real>& x) {
  const std::size_t n = x.size();
  if (n < 2) return 0.5;
  const Real m = mean_of(x);
  const auto autocov = [&](std::size_t t) {
    Real s = 0;
    for (std::size_t i = 0; i + t < n; ++i) s += (x[i] - m) * (x[i + t] - m);
    return s / static_cast<Real>(n);
  };
  const Real c0 = autocov(0);
  if (!(c0 > 0)) return 0.5;
  Real tau = 0.5;
  for (std::size_t t = 1; t < n; ++t) {
    tau += autocov(t) / c0;
    if (static_cast<Real>(t) >= 5 * tau) break;  // Sokal's window M >= c tau(M), c = 5
  }
  return tau;
}

BlockEstimate block_estimate(const std::vector<Real>& x, int n_blocks) {
  BlockEstimate e;
  if (x.empty()) {
    e.mean = e.stderr_mean = e.tau_int = nan;
    return e;
  }
  const std::size_t nb = std::min<std::size_t>(static_cast<std::size_t>(std::max(n_blocks, 1)), x.size());
  const std::size_t size = x.size() / nb;
  const std::size_t skip = x.size() - nb * size;  // the oldest samples: the latest are the most settled
  const std::vector<Real> used(x.begin() + static_cast<std::ptrdiff_t>(skip), x.end());
  e.n_samples = static_cast<int>(used.size());
  e.n_blocks = static_cast<int>(nb);
  e.block_size = static_cast<int>(size);
  e.mean = mean_of(used);
  for (std::size_t b = 0; b < nb; ++b) {
    Real s = 0;
    for (std::size_t i = 0; i < size; ++i) s += used[b * size + i];
    e.means.push_back(s / static_cast<Real>(size));
  }
  e.stderr_mean = stderr_of(e.means);
  e.tau_int = integrated_autocorrelation_time(used);
  return e;
}

RatioEstimate ratio_estimate(const BlockEstimate& a, const BlockEstimate& b) {
  RatioEstimate r;
  r.ratio = a.mean / b.mean;
  if (a.means.size() != b.means.size() || a.means.size() < 2) {
    r.stderr_ratio = nan;
    return r;
  }
  std::vector<Real> d;
  for (std::size_t k = 0; k < a.means.size(); ++k) d.push_back(a.means[k] - r.ratio * b.means[k]);
  r.stderr_ratio = stderr_of(d) / std::abs(b.mean);
  return r;
}

LinearDrift linear_drift(const std::vector<Real>& means, Real t0, Real t1) {
  LinearDrift d;
  const std::size_t n = means.size();
  if (n < 2) {
    d.slope = d.stderr_slope = nan;
    return d;
  }
  const Real h = (t1 - t0) / static_cast<Real>(n);  // block duration [s]
  std::vector<Real> t(n);
  for (std::size_t b = 0; b < n; ++b) t[b] = t0 + (static_cast<Real>(b) + 0.5) * h;
  const Real tm = mean_of(t), ym = mean_of(means);
  Real stt = 0, sty = 0;
  for (std::size_t b = 0; b < n; ++b) {
    stt += (t[b] - tm) * (t[b] - tm);
    sty += (t[b] - tm) * (means[b] - ym);
  }
  d.slope = stt > 0 ? sty / stt : nan;
  if (n < 3 || !(stt > 0)) {
    d.stderr_slope = nan;
    return d;
  }
  Real ss = 0;
  for (std::size_t b = 0; b < n; ++b) {
    const Real r = means[b] - ym - d.slope * (t[b] - tm);
    ss += r * r;
  }
  d.stderr_slope = std::sqrt(ss / static_cast<Real>(n - 2) / stt);
  return d;
}

}  // namespace granfem::run
