#include "pipelines/run/profile_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/core/errors.hpp"

namespace granfem::run {

ProfileSampler::ProfileSampler(const config::ProfilesSpec& spec, const Model& m) : spec_(spec) {
  // The gap: between the horizontal walls (bottom normal +y, top normal -y);
  // without walls, the nodes' extent.
  Real ylo = 1e300, yhi = -1e300, speed = 0;
  for (const auto& w : m.walls) {
    if (std::abs(w.nx) > 1e-12) continue;
    ylo = std::min(ylo, w.py);
    yhi = std::max(yhi, w.py);
    speed = std::max(speed, std::hypot(w.vx, w.vy));
  }
  // Deformable walls: the strip's inner face (its reference extent's side
  // facing the grains) is the wall line; its outer face's prescribed speed a
  // wall speed.
  wall_body_.assign(m.n_bodies(), 0);
  Real grain_y = 0, grain_mass = 0;
  for (Index b = 0; b < m.n_bodies(); ++b) {
    if (m.bodies[b].shape == "deformable_wall") {
      wall_body_[b] = 1;
      any_wall_body_ = true;
      continue;
    }
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
      grain_y += m.nodes.mass[i] * m.nodes.y0[i];
      grain_mass += m.nodes.mass[i];
    }
  }
  if (grain_mass > 0) grain_y /= grain_mass;
  for (Index b = 0; b < m.n_bodies(); ++b) {
    if (!wall_body_[b]) continue;
    Real lo = 1e300, hi = -1e300;
    for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
      lo = std::min(lo, m.nodes.y0[i]);
      hi = std::max(hi, m.nodes.y0[i]);
    }
    const Real line = 0.5 * (lo + hi) < grain_y ? hi : lo;
    ylo = std::min(ylo, line);
    yhi = std::max(yhi, line);
  }
  for (const PrescribedVelocity& p : m.prescribed)
    if (wall_body_[m.nodes.body[p.node]])
      speed = std::max(speed, std::hypot(p.fix_x ? p.vx : 0.0, p.fix_y ? p.vy : 0.0));
  if (!(yhi > ylo)) {
    for (Real y : m.nodes.y0) {
      ylo = std::min(ylo, y);
      yhi = std::max(yhi, y);
    }
  }
  if (!(yhi > ylo)) throw Error("profiles: the model has no gap to bin (no walls, no extent in y)");
  y0_ = ylo;
  H_ = yhi - ylo;
  U_ = speed > 0 ? speed : 1.0;  // no moving wall: u/U is u in m/s (noted in the header)
  Real xlo = 1e300, xhi = -1e300;
  for (Real x : m.nodes.x0) {
    xlo = std::min(xlo, x);
    xhi = std::max(xhi, x);
  }
  length_ = m.periodic_x ? m.x_max - m.x_min : std::max(xhi - xlo, 1e-300);
  momentum_.assign(spec.bins, 0);
  mass_.assign(spec.bins, 0);
  area_.assign(spec.bins, 0);
  if (spec.by_grain_centre) grains_.emplace(spec.bins, H_, U_, spec.blocks);
}

// Every grain's centre of mass, velocity and spin (omega = sum m (r x v) /
// sum m |r|^2 about the centre, the rigid rotation that best fits its nodes'
// velocities) times its equal-area radius.
void ProfileSampler::sample_grains(const Model& m, const Nodes& n) {
  grain_scratch_.clear();
  for (Index b = 0; b < m.n_bodies(); ++b) {
    if (wall_body_[b]) continue;
    const Body& body = m.bodies[b];
    Real M = 0, cx = 0, cy = 0, px = 0, py = 0;
    for (Index i = body.node_begin; i < body.node_end; ++i) {
      M += n.mass[i];
      cx += n.mass[i] * n.x[i];
      cy += n.mass[i] * n.y[i];
      px += n.mass[i] * n.vx[i];
      py += n.mass[i] * n.vy[i];
    }
    if (!(M > 0)) continue;
    cx /= M;
    cy /= M;
    const Real vx = px / M, vy = py / M;
    Real L = 0, J = 0;
    for (Index i = body.node_begin; i < body.node_end; ++i) {
      const Real dx = n.x[i] - cx, dy = n.y[i] - cy;
      L += n.mass[i] * (dx * (n.vy[i] - vy) - dy * (n.vx[i] - vx));
      J += n.mass[i] * (dx * dx + dy * dy);
    }
    const Real R = std::sqrt(body.area0 / 3.14159265358979323846);
    grain_scratch_.push_back({cy - y0_, vx, vy, J > 0 ? L / J * R : 0.0});
  }
  const Real bin_area = length_ * H_ / spec_.bins;
  for (Real& a : area_scratch_) a /= bin_area;
  grains_->add_sample(grain_scratch_, area_scratch_);
}

void ProfileSampler::sample(const ExplicitSolver& s) {
  const Model& m = s.model();
  const int nb = spec_.bins;
  auto bin_of = [&](Real y) {
    const int b = static_cast<int>(std::floor((y - y0_) / H_ * nb));
    return std::clamp(b, 0, nb - 1);  // asperity tips and contact overlap sit just outside [0, H]
  };
  const Nodes& n = s.current_nodes();
  if (grains_) area_scratch_.assign(nb, 0.0);
  for (Index i = 0; i < n.n_nodes(); ++i) {
    if (any_wall_body_ && wall_body_[n.body[i]]) continue;
    const int b = bin_of(n.y[i]);
    momentum_[b] += n.mass[i] * n.vx[i];
    mass_[b] += n.mass[i];
  }
  for (const auto& blk : m.blocks) {
    const int npe = nodes_per_element(blk.kind);
    for (Index e = 0; e < blk.n_elements(); ++e) {
      const Index* c = &blk.conn[static_cast<std::size_t>(npe) * e];
      if (any_wall_body_ && wall_body_[n.body[c[0]]]) continue;
      Real a2 = 0, cy = 0;  // shoelace: twice the signed area
      for (int k = 0; k < npe; ++k) {
        const Index p = c[k], q = c[(k + 1) % npe];
        a2 += n.x[p] * n.y[q] - n.x[q] * n.y[p];
        cy += n.y[p];
      }
      area_[bin_of(cy / npe)] += 0.5 * std::abs(a2);
      if (grains_) area_scratch_[bin_of(cy / npe)] += 0.5 * std::abs(a2);
    }
  }
  if (grains_) sample_grains(m, n);
  ++samples_;
}

output::CsvTable ProfileSampler::table() const {
  output::CsvTable t({{"y_over_H", "-"}, {"y", "m"}, {"u_over_U", "-"}, {"u", "m/s"}, {"solid_fraction", "-"}});
  const int nb = spec_.bins;
  const Real bin_area = length_ * H_ / nb;
  for (int b = 0; b < nb; ++b) {
    const Real yc = (b + 0.5) / nb;
    // A bin no node entered has no velocity: NaN with by_grain_centre (0
    // before it, kept for the outputs of configs that do not ask).
    const Real empty = grains_ ? std::numeric_limits<Real>::quiet_NaN() : 0.0;
    const Real u = mass_[b] > 0 ? momentum_[b] / mass_[b] : empty;
    const Real sf = samples_ > 0 ? area_[b] / (samples_ * bin_area) : 0.0;
    t.add_row({yc, y0_ + yc * H_, u / U_, u, sf});
  }
  return t;
}

void ProfileSampler::write(const std::filesystem::path& folder, std::vector<std::filesystem::path>& written) const {
  const output::CsvTable t = table();
  const auto p = folder / "profiles.csv";
  t.write(p);
  written.push_back(p);
  if (grains_) {
    const auto q = folder / "profiles_grains.csv";
    grains_->table().write(q);
    written.push_back(q);
  }
}

}  // namespace granfem::run

// ---- checkpoints (--resume) --------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem::run {

// With grain-centre profiles the section is version 2: the sums, then the
// grain records (a config without them keeps its version-1 bytes).
void ProfileSampler::save_state(std::vector<char>& out) const {
  StateWriter w(out, "GFPROFS1", grains_ ? 2 : 1);
  w.put_vector(momentum_);
  w.put_vector(mass_);
  w.put_vector(area_);
  w.put(static_cast<std::uint64_t>(samples_));
  if (grains_) w.put_vector(grains_->records());
}

void ProfileSampler::restore_state(const std::vector<char>& in) {
  StateReader r(in, "GFPROFS1", grains_ ? 2 : 1, "profile sampler state");
  const auto bins = static_cast<std::int64_t>(momentum_.size());
  r.get_vector(momentum_, "momentum sums", bins);
  r.get_vector(mass_, "mass sums", bins);
  r.get_vector(area_, "area sums", bins);
  samples_ = static_cast<std::size_t>(r.get<std::uint64_t>());
  if (grains_) {
    std::vector<Real> rec;
    r.get_vector(rec, "grain-centre records");
    grains_->set_records(rec);
  }
  r.finish();
}

}  // namespace granfem::run
