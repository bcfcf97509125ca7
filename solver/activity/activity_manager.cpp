#include "solver/activity/activity_manager.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/contact/rigid_wall_contact.hpp"

namespace granfem {
namespace {
constexpr Real kInf = std::numeric_limits<Real>::infinity();
}

ActivityManager::ActivityManager(const Model& model, const ActivitySettings& settings)
    : model_(model), settings_(settings) {
  const Index nb = model.n_bodies();
  active_.assign(nb, 1);
  pinned_.assign(nb, 0);
  omega_cap_.assign(nb, std::numeric_limits<Real>::infinity());
  rigid_.resize(nb);
  t_safe_.assign(nb, kInf);
  radius_.assign(nb, 0);
  mode_of_body_.assign(nb, -2);
  vib_.resize(nb);
  vibrating_.assign(nb, 0);
  n_active_ = nb;
  m_min_ = kInf;
  Real r_max = 0;
  for (Index b = 0; b < nb; ++b) {
    const RigidState s = fit_rigid_motion(model, b);
    radius_[b] = s.radius;
    r_max = std::max(r_max, s.radius);
    if (s.mass > 0) m_min_ = std::min(m_min_, s.mass);
  }
  // Walls and prescribed nodes (a deformable wall's outer face) drive the
  // grains: their speed is a source the cell energy does not bound.
  wall_speed_ = std::max(wall_speed_, max_boundary_speed(model));
  reach_ = settings.reach > 0 ? settings.reach : 0.002 * r_max;
  Real c_max = 0;
  for (const Material& mat : model.materials)
    c_max = std::max(c_max, dilatational_wave_speed(std::get<LinearElastic>(mat), model.plane));
  energy_floor_ = 1e-18 * c_max * c_max;
}

ActivityManager::Circle ActivityManager::circle(const Model& model, Index b) const {
  if (!active_[b]) {
    const RigidState& s = rigid_[b];
    const Real vib = vibrating_[b] ? vib_[b].displacement_bound : 0;
    return {s.cx, s.cy, radius_[b] + vib, s.vx, s.vy};
  }
  const Nodes& n = model.nodes;
  const Body& body = model.bodies[b];
  Real m = 0, mx = 0, my = 0, px = 0, py = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    m += n.mass[i];
    mx += n.mass[i] * n.x[i];
    my += n.mass[i] * n.y[i];
    px += n.mass[i] * n.vx[i];
    py += n.mass[i] * n.vy[i];
  }
  const Real cx = mx / m, cy = my / m;
  // A deformed grain's nodes may lie outside the reference circle: take the
  // actual largest arm (cheap: the body's nodes are being touched anyway).
  Real r2 = 0;
  for (Index i = body.node_begin; i < body.node_end; ++i) {
    const Real dx = n.x[i] - cx, dy = n.y[i] - cy;
    r2 = std::max(r2, dx * dx + dy * dy);
  }
  Circle c{cx, cy, std::sqrt(r2), px / m, py / m};
  if (pinned_[b]) {
    c.box = true;
    c.x0 = c.x1 = n.x[body.node_begin];
    c.y0 = c.y1 = n.y[body.node_begin];
    for (Index i = body.node_begin; i < body.node_end; ++i) {
      c.x0 = std::min(c.x0, n.x[i]);
      c.x1 = std::max(c.x1, n.x[i]);
      c.y0 = std::min(c.y0, n.y[i]);
      c.y1 = std::max(c.y1, n.y[i]);
    }
  }
  return c;
}

Real ActivityManager::gap(const Circle& a, const Circle& b) const {
  if (a.box != b.box) {
    // Circle against a pinned body's box: the distance from the centre to the
    // box (nearest periodic image; a box spanning the period covers every x)
    // less the radius. A strip behind the wall line thus bounds like the
    // rigid wall it replaces: by the height above its top face.
    const Circle& c = a.box ? b : a;
    const Circle& q = a.box ? a : b;
    Real x = c.cx;
    Real dx = 0;
    const Real len = model_.x_max - model_.x_min;
    if (!(model_.periodic_x && q.x1 - q.x0 >= len)) {
      if (model_.periodic_x) x -= len * std::round((x - 0.5 * (q.x0 + q.x1)) / len);
      dx = std::max({q.x0 - x, Real(0), x - q.x1});
    }
    const Real dy = std::max({q.y0 - c.cy, Real(0), c.cy - q.y1});
    return std::sqrt(dx * dx + dy * dy) - c.r;
  }
  Real dx = a.cx - b.cx;
  if (model_.periodic_x) {
    const Real len = model_.x_max - model_.x_min;
    // Nearest periodic image. Centres are kept inside the cell (wrap_periodic,
    // advance), so |dx| < len and one shift suffices (a branch, not std::round:
    // this runs for every pair at every check).
    if (dx > 0.5 * len)
      dx -= len;
    else if (dx < -0.5 * len)
      dx += len;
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

Real ActivityManager::wall_clearance(const Circle& c, const RigidWall& w) const {
  // Capped at the circle's radius: beyond that the exact value is not needed.
  return circle_wall_clearance(w, wall_wraps(model_, w), model_.x_max - model_.x_min, c.cx, c.cy, c.r, c.r);
}

void ActivityManager::recompute_safe_times(const Model& model, Real t, Real s_max, bool full,
                                           const std::vector<Circle>* circles) {
  const Index nb = model.n_bodies();
  if (!circles) {
    circles_.resize(nb);
    for (Index b = 0; b < nb; ++b) circles_[b] = circle(model, b);
    circles = &circles_;
  }
  const std::vector<Circle>& c = *circles;
  active_ids_.clear();
  quiescent_ids_.clear();
  for (Index b = 0; b < nb; ++b) (active_[b] ? active_ids_ : quiescent_ids_).push_back(b);
  t_static_.resize(nb, kInf);
  // A bound g / closing from the gap g now and an upper bound on the closing
  // speed; t itself when the reach is already crossed.
  const auto bound = [t](Real g, Real closing) {
    if (g <= 0) return t;
    return closing > 0 ? t + g / closing : kInf;
  };
  if (full) {
    for (const Index b : quiescent_ids_) {
      Real ts = kInf;
      // Quiescent pair: constant velocities, exact bound |V_b - V_o| on the
      // closing speed (valid until either body wakes).
      for (const Index o : quiescent_ids_) {
        if (o == b) continue;
        const Real dvx = c[b].vx - c[o].vx, dvy = c[b].vy - c[o].vy;
        ts = std::min(ts, bound(gap(c[b], c[o]) - reach_, std::sqrt(dvx * dvx + dvy * dvy)));
      }
      for (const RigidWall& w : model.walls) {
        // Two valid bounds, the later one holds: the band (the height above
        // the asperity tops, closed only by the normal relative speed) and
        // the exact clearance to the line and asperities (closed at most at
        // the full relative speed: the asperities pass tangentially).
        const Real rvx = c[b].vx - w.vx, rvy = c[b].vy - w.vy;
        const Real closing = std::abs(rvx * w.nx + rvy * w.ny);
        const Real t_band = bound(wall_gap(c[b], w) - reach_, closing);
        const Real t_exact = bound(wall_clearance(c[b], w) - reach_, std::sqrt(rvx * rvx + rvy * rvy));
        ts = std::min(ts, std::max(t_band, t_exact));
      }
      t_static_[b] = ts;
    }
    checks_since_full_ = 0;
  }
  // Active neighbour: its speed is bounded by s_max only.
  for (const Index b : quiescent_ids_) {
    Real ts = t_static_[b];
    const Real speed_b = std::sqrt(c[b].vx * c[b].vx + c[b].vy * c[b].vy);
    for (const Index o : active_ids_) ts = std::min(ts, bound(gap(c[b], c[o]) - reach_, speed_b + s_max));
    t_safe_[b] = ts;
  }
}

Real ActivityManager::check(Model& model, Real t, Real dt, const std::function<Real(Index)>& elastic_energy,
                            Real cell_energy) {
  if (!settings_.enabled) return 0;
  s_max_ = std::sqrt(2 * std::max<Real>(cell_energy, 0) / m_min_) + wall_speed_;
  const Index nb = model.n_bodies();
  std::vector<Circle>& c = circles_;
  c.resize(nb);
  for (Index b = 0; b < nb; ++b) c[b] = circle(model, b);
  Real dropped = 0;
  const Index deactivations_before = n_deactivations_;
  const Nodes& n = model.nodes;
  for (Index b = 0; b < nb; ++b) {
    if (!active_[b] || pinned_[b]) continue;
    // Hysteresis: clear by twice the reach, so a grain just woken at `reach`
    // is not put back to sleep before its contact starts.
    bool clear = true;
    for (Index o = 0; o < nb && clear; ++o)
      if (o != b && gap(c[b], c[o]) <= 2 * reach_) clear = false;
    for (const RigidWall& w : model.walls)
      if (wall_clearance(c[b], w) <= 2 * reach_) clear = false;
    if (!clear) continue;
    const RigidState s = fit_rigid_motion(model, b);
    const Index mode_set = modal() ? modes_of(model, b) : -1;
    if (mode_set >= 0) {
      // Kept vibration: no energy test. Its energy leaves the ledger's active
      // part now (the deactivation term holds it) and the same number comes
      // back on waking (vibration_energy is invariant), so the term returns to
      // zero; what the ledger sees is the linearisation's mismatch only.
      const CoupledModalDamping* cd = coupled_of(mode_set, dt);
      vib_[b] = project_vibration(model, b, s, modes_[mode_set], dt, omega_cap_[b], cd);
      vib_[b].energy0 = vibration_energy(modes_[mode_set], vib_[b], cd);
      dropped += vib_[b].energy0;
      vibrating_[b] = 1;
      place_vibrating_body(model, b, s, modes_[mode_set], vib_[b], dt, cd);
    } else {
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
    }
    rigid_[b] = s;
    active_[b] = 0;
    --n_active_;
    ++n_deactivations_;
    ++generation_;
    c[b] = circle(model, b);  // now the sleeper's circle (the rest are unchanged)
  }
  const bool full = n_deactivations_ != deactivations_before || ++checks_since_full_ >= kStaticRefreshChecks;
  recompute_safe_times(model, t, s_max_, full, &c);
  return dropped;
}

Index ActivityManager::wake_due(Model& model, Real t, Real dt) {
  if (!settings_.enabled || n_active_ == model.n_bodies()) return 0;
  Index woke = 0;
  for (Index b = 0; b < model.n_bodies(); ++b) {
    if (active_[b] || t_safe_[b] > t) continue;
    if (vibrating_[b]) {
      const GrainModes& modes = modes_[mode_of_body_[b]];
      const CoupledModalDamping* cd = coupled_of(mode_of_body_[b], vib_[b].dt);
      place_vibrating_body(model, b, rigid_[b], modes, vib_[b], dt, cd);
      const Real e = vibration_energy(modes, vib_[b], cd);
      restored_energy_ += e;
      if (!vib_[b].decay.empty()) modal_dissipated_ += vib_[b].energy0 - e;  // damped while asleep
      vibrating_[b] = 0;
    } else {
      place_rigid_body(model, b, rigid_[b], 0.5 * dt);
    }
    active_[b] = 1;
    ++n_active_;
    ++woke;
  }
  if (woke) {
    n_wakes_ += woke;
    ++generation_;
    // A woken body's velocity may now change: the exact quiescent-pair bounds
    // that involved it no longer hold.
    recompute_safe_times(model, t, s_max_, true);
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
    if (vibrating_[b]) vib_[b].tau += dt;
    if (model_.periodic_x) {
      if (s.cx >= model_.x_max)
        s.cx -= len;
      else if (s.cx < model_.x_min)
        s.cx += len;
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
    if (!active_[b]) {
      if (vibrating_[b])
        place_vibrating_body(model, b, rigid_[b], modes_[mode_of_body_[b]], vib_[b], dt,
                             coupled_of(mode_of_body_[b], vib_[b].dt));
      else
        place_rigid_body(model, b, rigid_[b], 0.5 * dt);
    }
}

Index ActivityManager::n_vibrating() const {
  Index n = 0;
  for (std::uint8_t v : vibrating_) n += v;
  return n;
}

Index ActivityManager::modes_of(const Model& model, Index b) {
  if (mode_of_body_[b] != -2) return mode_of_body_[b];
  const Body& body = model.bodies[b];
  const Index nn = body.node_end - body.node_begin;
  if (2 * nn > kMaxModalDofs) return mode_of_body_[b] = -1;
  const std::vector<Real> key = grain_mode_key(model, b);
  for (size_t m = 0; m < mode_keys_.size(); ++m)
    if (same_grain_mode_key(mode_keys_[m], key)) return mode_of_body_[b] = static_cast<Index>(m);
  modes_.push_back(build_grain_modes(model, b, force_));
  if (damping_) add_modal_damping(model, b, modes_.back(), damping_);
  mode_keys_.push_back(key);
  return mode_of_body_[b] = static_cast<Index>(modes_.size()) - 1;
}

const CoupledModalDamping* ActivityManager::coupled_of(Index set, Real dt) const {
  if (set < 0 || modes_[set].damping_matrix.empty()) return nullptr;
  if (coupled_.size() < modes_.size()) coupled_.resize(modes_.size());
  if (coupled_[set].first != dt) coupled_[set] = {dt, build_coupled_damping(modes_[set], dt)};
  return coupled_[set].second.empty() ? nullptr : &coupled_[set].second;
}

Real ActivityManager::quiescent_kinetic_energy() const {
  Real e = 0;
  for (size_t b = 0; b < active_.size(); ++b)
    if (!active_[b]) e += rigid_kinetic_energy(rigid_[b]);
  return e;
}

}  // namespace granfem

// ---- checkpoints ------------------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem {
namespace {
constexpr char kActivityMagic[9] = "GFACTIV1";
// 2: kept vibrations, mode sets, static safe times; 3: their modal damping
// (appended: each mode set's damping, each vibration's decay and energy0;
// layout 2 is read as undamped); 4: the whole modal damping matrices and the
// coupled vibrations' eigen-coordinates (appended; layouts 2 and 3 are read
// with the diagonal alone).
constexpr std::uint32_t kActivityVersion = 4;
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
  // Safe-time bookkeeping and kept vibrations (Vibration::modal). The mode
  // sets are saved whole (rebuilding them would give the same bits, but only
  // in the order they were first needed).
  w.put_vector(t_static_);
  w.put(checks_since_full_);
  w.put_vector(mode_of_body_);
  w.put(static_cast<std::int64_t>(modes_.size()));
  for (size_t m = 0; m < modes_.size(); ++m) {
    const GrainModes& g = modes_[m];
    w.put(g.n_nodes);
    w.put_vector(g.sqrt_mass);
    w.put_vector(g.psi);
    w.put_vector(g.omega);
    w.put(g.omega_min);
    w.put_vector(g.partner);
    w.put_vector(g.gyro);
    w.put_vector(mode_keys_[m]);
  }
  w.put_vector(vibrating_);
  for (const ModalState& q : vib_) {
    w.put_vector(q.a);
    w.put_vector(q.c);
    w.put_vector(q.w);
    w.put(q.tau);
    w.put(q.spin);
    w.put(q.dt);
    w.put(q.displacement_bound);
  }
  for (const GrainModes& g : modes_) w.put_vector(g.damping);
  for (const ModalState& q : vib_) {
    w.put_vector(q.decay);
    w.put(q.energy0);
  }
  for (const GrainModes& g : modes_) w.put_vector(g.damping_matrix);
  for (const ModalState& q : vib_) w.put_vector(q.coupled_y);
}

void ActivityManager::restore_state(const std::vector<char>& in) {
  StateReader r(in, kActivityMagic, 2, kActivityVersion, "activity state");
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
  r.get_vector(t_static_, "static safe times");
  r.get(checks_since_full_);
  r.get_vector(mode_of_body_, "mode set of each body", nb);
  const auto n_sets = r.get<std::int64_t>();
  if (n_sets < 0 || n_sets > nb)
    throw Error("activity state: " + std::to_string(n_sets) + " mode sets for " + std::to_string(nb) + " bodies");
  modes_.assign(static_cast<size_t>(n_sets), GrainModes{});
  mode_keys_.assign(static_cast<size_t>(n_sets), {});
  for (std::int64_t m = 0; m < n_sets; ++m) {
    GrainModes& g = modes_[m];
    r.get(g.n_nodes);
    r.get_vector(g.sqrt_mass, "mode set masses", 2 * static_cast<std::int64_t>(g.n_nodes));
    r.get_vector(g.psi, "mode shapes", 4 * static_cast<std::int64_t>(g.n_nodes) * g.n_nodes);
    r.get_vector(g.omega, "mode frequencies", 2 * static_cast<std::int64_t>(g.n_nodes));
    r.get(g.omega_min);
    r.get_vector(g.partner, "mode pairs", 2 * static_cast<std::int64_t>(g.n_nodes));
    r.get_vector(g.gyro, "mode pair couplings", 2 * static_cast<std::int64_t>(g.n_nodes));
    r.get_vector(mode_keys_[m], "mode set key");
  }
  for (Index b = 0; b < static_cast<Index>(nb); ++b)
    if (mode_of_body_[b] >= n_sets)
      throw Error("activity state: body " + std::to_string(b) + " names a missing mode set");
  r.get_vector(vibrating_, "vibrating flags", nb);
  vib_.assign(static_cast<size_t>(nb), ModalState{});
  for (ModalState& q : vib_) {
    r.get_vector(q.a, "modal amplitudes");
    r.get_vector(q.c, "modal amplitudes");
    r.get_vector(q.w, "modal frequencies");
    r.get(q.tau);
    r.get(q.spin);
    r.get(q.dt);
    r.get(q.displacement_bound);
  }
  if (r.version() >= 3) {
    for (GrainModes& g : modes_) r.get_vector(g.damping, "modal damping");
    for (ModalState& q : vib_) {
      r.get_vector(q.decay, "modal decay rates");
      r.get(q.energy0);
    }
  }
  if (r.version() >= 4) {
    for (GrainModes& g : modes_) {
      r.get_vector(g.damping_matrix, "modal damping matrix");
      if (!g.damping_matrix.empty() && g.damping_matrix.size() != static_cast<size_t>(g.n_dof()) * g.n_dof())
        throw Error("activity state: a modal damping matrix of the wrong size");
    }
    for (ModalState& q : vib_) r.get_vector(q.coupled_y, "coupled modal coordinates");
  }
  coupled_.clear();  // rebuilt on first use from the matrices (the same bits)
  restored_energy_ = 0;
  modal_dissipated_ = 0;
  r.finish();
}

}  // namespace granfem
