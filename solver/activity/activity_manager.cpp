#include "solver/activity/activity_manager.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granfem {
namespace {
constexpr Real kInf = std::numeric_limits<Real>::infinity();
}

ActivityManager::ActivityManager(const Model& model, const ActivitySettings& settings)
    : model_(model), settings_(settings) {
  const Index nb = model.n_bodies();
  active_.assign(nb, 1);
  pinned_.assign(nb, 0);
  rigid_.resize(nb);
  t_safe_.assign(nb, kInf);
  radius_.assign(nb, 0);
  n_active_ = nb;
  m_min_ = kInf;
  Real r_max = 0;
  for (Index b = 0; b < nb; ++b) {
    const RigidState s = fit_rigid_motion(model, b);
    radius_[b] = s.radius;
    r_max = std::max(r_max, s.radius);
    if (s.mass > 0) m_min_ = std::min(m_min_, s.mass);
  }
  for (const RigidWall& w : model.walls) wall_speed_ = std::max(wall_speed_, std::hypot(w.vx, w.vy));
  reach_ = settings.reach > 0 ? settings.reach : 0.002 * r_max;
  Real c_max = 0;
  for (const Material& mat : model.materials)
    c_max = std::max(c_max, dilatational_wave_speed(std::get<LinearElastic>(mat), model.plane));
  energy_floor_ = 1e-18 * c_max * c_max;
}

ActivityManager::Circle ActivityManager::circle(const Model& model, Index b) const {
  if (!active_[b]) {
    const RigidState& s = rigid_[b];
    return {s.cx, s.cy, radius_[b], s.vx, s.vy};
  }
  const Nodes& n = model.nodes;
  const Body& body = model.bodies[b];
  Real m = 0, mx = 0, my = 0, px = 0, py = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    m += n.mass[i];
    mx += n.mass[i] * n.x[i]; my += n.mass[i] * n.y[i];
    px += n.mass[i] * n.vx[i]; py += n.mass[i] * n.vy[i];
  }
  const Real cx = mx / m, cy = my / m;
  // A deformed grain's nodes may lie outside the reference circle: take the
  // actual largest arm (cheap: the body's nodes are being touched anyway).
  Real r2 = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    const Real dx = n.x[i] - cx, dy = n.y[i] - cy;
    r2 = std::max(r2, dx * dx + dy * dy);
  }
  return {cx, cy, std::sqrt(r2), px / m, py / m};
}

Real ActivityManager::gap(const Circle& a, const Circle& b) const {
  Real dx = a.cx - b.cx;
  if (model_.periodic_x) {
    const Real len = model_.x_max - model_.x_min;
    // Nearest periodic image. Centres are kept inside the cell (wrap_periodic,
    // advance), so |dx| < len and one shift suffices (a branch, not std::round:
    // this runs for every pair at every check).
    if (dx > 0.5 * len) dx -= len;
    else if (dx < -0.5 * len) dx += len;
  }
  // sqrt of the sum of squares, not hypot: no overflow is possible at cell
  // scale, and glibc's correctly rounded hypot cost 10 % of a skipping step.
  const Real dy = a.cy - b.cy;
  return std::sqrt(dx * dx + dy * dy) - a.r - b.r;
}

Real ActivityManager::wall_gap(const Circle& c, const RigidWall& w) const {
  // Signed distance of the centre from the wall line along the inward normal,
  // less the radius and the asperities' height above the line.
  const Real d = (c.cx - (w.px + w.ux)) * w.nx + (c.cy - (w.py + w.uy)) * w.ny;
  return d - c.r - w.asperity_radius;
}

void ActivityManager::recompute_safe_times(const Model& model, Real t, Real s_max,
                                           const std::vector<Circle>* circles) {
  const Index nb = model.n_bodies();
  if (!circles) {
    circles_.resize(nb);
    for (Index b = 0; b < nb; ++b) circles_[b] = circle(model, b);
    circles = &circles_;
  }
  const std::vector<Circle>& c = *circles;
  for (Index b = 0; b < nb; ++b) {
    if (active_[b]) continue;
    Real ts = kInf;
    const Real speed_b = std::sqrt(c[b].vx * c[b].vx + c[b].vy * c[b].vy);
    for (Index o = 0; o < nb; ++o) {
      if (o == b) continue;
      const Real g = gap(c[b], c[o]) - reach_;
      // Quiescent pair: constant velocities, exact bound |V_b - V_o| on the
      // closing speed. Active neighbour: its speed is bounded by s_max only.
      const Real closing = active_[o] ? speed_b + s_max
                                      : std::sqrt((c[b].vx - c[o].vx) * (c[b].vx - c[o].vx) +
                                                  (c[b].vy - c[o].vy) * (c[b].vy - c[o].vy));
      if (g <= 0) { ts = t; break; }
      if (closing > 0) ts = std::min(ts, t + g / closing);
    }
    for (const RigidWall& w : model.walls) {
      const Real g = wall_gap(c[b], w) - reach_;
      const Real closing = std::abs((c[b].vx - w.vx) * w.nx + (c[b].vy - w.vy) * w.ny);
      if (g <= 0) { ts = t; break; }
      if (closing > 0) ts = std::min(ts, t + g / closing);
    }
    t_safe_[b] = ts;
  }
}

Real ActivityManager::check(Model& model, Real t, Real dt,
                            const std::function<Real(Index)>& elastic_energy, Real cell_energy) {
  if (!settings_.enabled) return 0;
  s_max_ = std::sqrt(2 * std::max<Real>(cell_energy, 0) / m_min_) + wall_speed_;
  const Index nb = model.n_bodies();
  std::vector<Circle>& c = circles_;
  c.resize(nb);
  for (Index b = 0; b < nb; ++b) c[b] = circle(model, b);
  Real dropped = 0;
  const Nodes& n = model.nodes;
  for (Index b = 0; b < nb; ++b) {
    if (!active_[b] || pinned_[b]) continue;
    // Hysteresis: clear by twice the reach, so a grain just woken at `reach`
    // is not put back to sleep before its contact starts.
    bool clear = true;
    for (Index o = 0; o < nb && clear; ++o)
      if (o != b && gap(c[b], c[o]) <= 2 * reach_) clear = false;
    for (const RigidWall& w : model.walls)
      if (wall_gap(c[b], w) <= 2 * reach_) clear = false;
    if (!clear) continue;
    const RigidState s = fit_rigid_motion(model, b);
    const Real strain = elastic_energy(b);
    Real ke = 0;
    const Body& body = model.bodies[b];
    for (Index i = body.node_begin; i < body.node_end; ++i)
      ke += 0.5 * n.mass[i] * (n.vx[i] * n.vx[i] + n.vy[i] * n.vy[i]);
    const Real rigid_ke = rigid_kinetic_energy(s);
    const Real elastic = strain + std::max<Real>(ke - rigid_ke, 0);
    // A grain at rest has rigid_ke = 0 and an elastic energy of round-off: the
    // floor (1e-18 M c^2, the energy of a ~1e-9 strain) lets it sleep.
    if (elastic > settings_.energy_ratio * rigid_ke + energy_floor_ * s.mass) continue;
    // Project onto the rigid motion: positions exactly rigid (stress-free),
    // velocities the rigid field. The energy that removes is the ledger's
    // deactivation term: E_before - E_after.
    place_rigid_body(model, b, s, 0.5 * dt);
    dropped += strain + ke - rigid_ke;
    rigid_[b] = s;
    active_[b] = 0;
    --n_active_;
    ++n_deactivations_;
    ++generation_;
    c[b] = circle(model, b);  // now the sleeper's circle (the rest are unchanged)
  }
  recompute_safe_times(model, t, s_max_, &c);
  return dropped;
}

Index ActivityManager::wake_due(Model& model, Real t, Real dt) {
  if (!settings_.enabled || n_active_ == model.n_bodies()) return 0;
  Index woke = 0;
  for (Index b = 0; b < model.n_bodies(); ++b) {
    if (active_[b] || t_safe_[b] > t) continue;
    place_rigid_body(model, b, rigid_[b], 0.5 * dt);
    active_[b] = 1;
    ++n_active_;
    ++woke;
  }
  if (woke) {
    n_wakes_ += woke;
    ++generation_;
    // A woken body's velocity may now change: the exact quiescent-pair bounds
    // that involved it no longer hold.
    recompute_safe_times(model, t, s_max_);
  }
  return woke;
}

void ActivityManager::advance(Real dt) {
  if (!settings_.enabled) return;
  const Real len = model_.x_max - model_.x_min;
  for (size_t b = 0; b < active_.size(); ++b) {
    if (active_[b]) continue;
    RigidState& s = rigid_[b];
    advance_free_flight(s, dt);
    if (model_.periodic_x) {
      if (s.cx >= model_.x_max) s.cx -= len;
      else if (s.cx < model_.x_min) s.cx += len;
    }
  }
}

Real ActivityManager::next_wake_time() const {
  Real t = kInf;
  for (size_t b = 0; b < active_.size(); ++b)
    if (!active_[b]) t = std::min(t, t_safe_[b]);
  return t;
}

void ActivityManager::place_all(Model& model, Real dt) const {
  for (Index b = 0; b < model.n_bodies(); ++b)
    if (!active_[b]) place_rigid_body(model, b, rigid_[b], 0.5 * dt);
}

Real ActivityManager::quiescent_kinetic_energy() const {
  Real e = 0;
  for (size_t b = 0; b < active_.size(); ++b)
    if (!active_[b]) e += rigid_kinetic_energy(rigid_[b]);
  return e;
}

}  // namespace granfem
