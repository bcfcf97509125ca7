// Profiles binned by grain centre with block-average errors (see
// grain_profile_sampler.hpp).
#include "pipelines/run/grain_profile_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipelines/run/block_statistics.hpp"
#include "solver/core/errors.hpp"

namespace granfem::run {

namespace {
constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
enum Field { kCount, kVx, kVx2, kVy2, kSpin, kSolid };

// The estimates of one bin over samples [s0, s1): u, T, spin (all / U or U^2).
struct BinEstimate {
  Real count = 0, u = nan, T = nan, spin = nan;
};
}  // namespace

GrainProfileSampler::GrainProfileSampler(int bins, Real H, Real U, int blocks)
    : bins_(bins), H_(H), U_(U), blocks_(blocks) {}

void GrainProfileSampler::add_sample(const std::vector<GrainSample>& grains, const std::vector<Real>& solid) {
  const std::size_t base = rec_.size();
  rec_.resize(base + static_cast<std::size_t>(bins_) * fields, 0.0);
  Real* r = rec_.data() + base;
  for (const GrainSample& g : grains) {
    const int b = std::clamp(static_cast<int>(std::floor(g.y / H_ * bins_)), 0, bins_ - 1);
    Real* q = r + static_cast<std::size_t>(b) * fields;
    q[kCount] += 1;
    q[kVx] += g.vx;
    q[kVx2] += g.vx * g.vx;
    q[kVy2] += g.vy * g.vy;
    q[kSpin] += g.omega_r;
  }
  for (int b = 0; b < bins_ && b < static_cast<int>(solid.size()); ++b)
    r[static_cast<std::size_t>(b) * fields + kSolid] = solid[b];
  ++n_samples_;
}

void GrainProfileSampler::set_records(const std::vector<Real>& rec) {
  const std::size_t per = static_cast<std::size_t>(bins_) * fields;
  if (rec.size() % per != 0) throw Error("grain profile state: a partial sample");
  rec_ = rec;
  n_samples_ = rec.size() / per;
}

output::CsvTable GrainProfileSampler::table() const {
  output::CsvTable t({{"y_over_H", "-"},
                      {"grain_samples", "-"},
                      {"u_over_U", "-"},
                      {"u_over_U_stderr", "-"},
                      {"T_over_U2", "-"},
                      {"T_over_U2_stderr", "-"},
                      {"omegaR_over_U", "-"},
                      {"omegaR_over_U_stderr", "-"},
                      {"solid_fraction", "-"},
                      {"solid_fraction_stderr", "-"},
                      {"tau_int_samples", "-"},
                      {"blocks", "-"},
                      {"block_size", "-"}});
  const std::size_t n = n_samples_;
  const std::size_t nb = std::min<std::size_t>(static_cast<std::size_t>(blocks_), std::max<std::size_t>(n, 1));
  const std::size_t size = n / nb, skip = n - nb * size;  // as block_estimate: the oldest remainder dropped
  const auto at = [&](std::size_t s, int b, int f) { return rec_[(s * bins_ + b) * fields + f]; };
  // Bin b's estimates over samples [s0, s1).
  const auto estimate = [&](int b, std::size_t s0, std::size_t s1) {
    Real c = 0, sx = 0, sxx = 0, syy = 0, sw = 0;
    for (std::size_t s = s0; s < s1; ++s) {
      c += at(s, b, kCount);
      sx += at(s, b, kVx);
      sxx += at(s, b, kVx2);
      syy += at(s, b, kVy2);
      sw += at(s, b, kSpin);
    }
    BinEstimate e;
    e.count = c;
    if (c > 0) {
      const Real u = sx / c;
      e.u = u / U_;
      e.T = 0.5 * (sxx / c - u * u + syy / c) / (U_ * U_);
      e.spin = sw / c / U_;
    }
    return e;
  };
  // Standard error of the block values that exist (blocks with no grain centre have none).
  const auto block_stderr = [](const std::vector<Real>& v) {
    std::vector<Real> ok;
    for (Real x : v)
      if (std::isfinite(x)) ok.push_back(x);
    if (ok.size() < 2) return nan;
    Real m = 0;
    for (Real x : ok) m += x;
    m /= static_cast<Real>(ok.size());
    Real ss = 0;
    for (Real x : ok) ss += (x - m) * (x - m);
    return std::sqrt(ss / static_cast<Real>(ok.size() - 1) / static_cast<Real>(ok.size()));
  };
  for (int b = 0; b < bins_; ++b) {
    const BinEstimate all = estimate(b, skip, n);
    std::vector<Real> bu, bT, bw, solid;
    for (std::size_t k = 0; k < nb && size > 0; ++k) {
      const BinEstimate e = estimate(b, skip + k * size, skip + (k + 1) * size);
      bu.push_back(e.u);
      bT.push_back(e.T);
      bw.push_back(e.spin);
    }
    std::vector<Real> u_series;  // per-sample bin mean velocity (samples where a centre is in the bin)
    for (std::size_t s = skip; s < n; ++s) {
      solid.push_back(at(s, b, kSolid));
      if (at(s, b, kCount) > 0) u_series.push_back(at(s, b, kVx) / at(s, b, kCount));
    }
    const BlockEstimate sf = block_estimate(solid, static_cast<int>(nb));
    t.add_row({(b + 0.5) / bins_, all.count, all.u, block_stderr(bu), all.T, block_stderr(bT), all.spin,
               block_stderr(bw), n > 0 ? sf.mean : nan, sf.stderr_mean,
               u_series.empty() ? nan : integrated_autocorrelation_time(u_series), static_cast<Real>(nb),
               static_cast<Real>(size)});
  }
  return t;
}

}  // namespace granfem::run
