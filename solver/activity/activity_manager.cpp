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
  Real r = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i)
    r = std::max(r, std::hypot(n.x[i] - cx, n.y[i] - cy));
  return {cx, cy, r, px / m, py / m};
}

Real ActivityManager::gap(const Circle& a, const Circle& b) const {
  Real dx = a.cx - b.cx;
  if (model_.periodic_x) {
    const Real len = model_.x_max - model_.x_min;
    dx -= len * std::round(dx / len);  // nearest periodic image
  }
  return std::hypot(dx, a.cy - b.cy) - a.r - b.r;
}

Real ActivityManager::wall_gap(const Circle& c, const RigidWall& w) const {
  // Signed distance of the centre from the wall line along the inward normal,
  // less the radius and the asperities' height above the line.
  const Real d = (c.cx - (w.px + w.ux)) * w.nx + (c.cy - (w.py + w.uy)) * w.ny;
  return d - c.r - w.asperity_radius;
}

void ActivityManager::recompute_safe_times(const Model& model, Real t, Real s_max) {
  const Index nb = model.n_bodies();
  std::vector<Circle> c(nb);
  for (Index b = 0; b < nb; ++b) c[b] = circle(model, b);
  for (Index b = 0; b < nb; ++b) {
    if (active_[b]) continue;
    Real ts = kInf;
    for (Index o = 0; o < nb; ++o) {
      if (o == b) continue;
      const Real g = gap(c[b], c[o]) - reach_;
      // Quiescent pair: constant velocities, exact bound |V_b - V_o| on the
      // closing speed. Active neighbour: its speed is bounded by s_max only.
      const Real closing = active_[o] ? std::hypot(c[b].vx, c[b].vy) + s_max
                                      : std::hypot(c[b].vx - c[o].vx, c[b].vy - c[o].vy);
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
  std::vector<Circle> c(nb);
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
  }
  recompute_safe_times(model, t, s_max_);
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

// ---- checkpoints (issue 5) ---------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem {
namespace {
constexpr char kActivityMagic[9] = "GFACTIV1";
constexpr std::uint32_t kActivityVersion = 1;
}  // namespace

void ActivityManager::save_state(std::vector<char>& out) const {
  StateWriter w(out, kActivityMagic, kActivityVersion);
  // Identity of the scene: what the constructor derived from the model.
  w.put(static_cast<std::int64_t>(active_.size()));
  w.put_vector(radius_);
  w.put_vector(pinned_);
  w.put(m_min_);
  w.put(reach_);
  // The state proper.
  w.put_vector(active_);
  w.put_vector(rigid_);
  w.put_vector(t_safe_);
  w.put(s_max_);
  w.put(n_active_);
  w.put(generation_);
  w.put(n_deactivations_);
  w.put(n_wakes_);
}

void ActivityManager::restore_state(const std::vector<char>& in) {
  StateReader r(in, kActivityMagic, kActivityVersion, "activity state");
  r.expect(static_cast<std::int64_t>(active_.size()), "body count");
  std::vector<Real> radius;
  r.get_vector(radius, "bounding radii", static_cast<std::int64_t>(radius_.size()));
  if (radius != radius_) throw Error("activity state: the grains' reference bounding radii differ from this model's");
  std::vector<std::uint8_t> pinned;
  r.get_vector(pinned, "pinned bodies", static_cast<std::int64_t>(pinned_.size()));
  if (pinned != pinned_) throw Error("activity state: the pinned (prescribed) bodies differ from this model's");
  r.expect(m_min_, "smallest body mass");
  r.expect(reach_, "reach");
  const auto nb = static_cast<std::int64_t>(active_.size());
  r.get_vector(active_, "active flags", nb);
  r.get_vector(rigid_, "rigid states", nb);
  r.get_vector(t_safe_, "safe times", nb);
  r.get(s_max_);
  r.get(n_active_);
  r.get(generation_);
  r.get(n_deactivations_);
  r.get(n_wakes_);
  r.finish();
}

}  // namespace granfem
