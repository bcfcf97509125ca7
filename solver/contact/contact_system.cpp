// The contact system: orchestrates boundary extraction (once), the grid broad
// phase (rebuilt only when some boundary node or wall has moved more than half
// the skin), the node-to-segment narrow phase both ways between every pair of
// bodies (single surface) against each master segment's smooth C1 curve
// (smooth_segment.hpp: the force is the exact gradient of the booked penalty
// energy), node-to-rigid-wall and asperity-to-chord contact, the composed
// contact law (penalty + damping + Coulomb elastic slip), the energy terms,
// the guards (penetration, pass-through) and the per-body-pair resultants.
//
// A step (add_forces) is: rebuild the candidate lists when due, evaluate the
// three slot lists (segment_slots.cpp, wall_slots.cpp, asperity_slots.cpp;
// each slot by one thread into its own record), then gather serially in slot
// order (contact_gather.cpp). The result is the same bits at any thread count.
#include "solver/contact/contact_system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <variant>

#include "solver/contact/contact_system_impl.hpp"
#include "solver/contact/node_to_segment.hpp"
#include "solver/contact/rigid_wall_contact.hpp"
#include "solver/contact/smooth_segment.hpp"
#include "solver/core/errors.hpp"
#include "solver/elements/element_reference.hpp"

namespace granfem {

ContactSystem::ContactSystem(const Model& model, const ContactSettings& settings) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.settings = settings;
  if (settings.damping_ratio < 0)
    throw SceneError("contact: damping_ratio = " + std::to_string(settings.damping_ratio) + ": must be >= 0 [-]");
  if (settings.tangential_scale < 0)
    throw SceneError("contact: tangential_scale = " + std::to_string(settings.tangential_scale) + ": must be >= 0 [-]");
  if (settings.skin < 0) throw SceneError("contact: skin = " + std::to_string(settings.skin) + ": must be >= 0 [m]");
  I.surf = extract_boundary(model, settings.penalty_scale);
  // Automatic skin: half the mean boundary segment length. Rebuilds then
  // happen every skin / (2 v) of travel (e.g. ~1e5 steps at the wall speed).
  if (settings.skin > 0) {
    I.skin = settings.skin;
  } else {
    Real sum = 0;
    for (Real l : I.surf.seg_length0) sum += l;
    I.skin = I.surf.n_segments() > 0 ? 0.5 * sum / I.surf.n_segments() : 1e-3;
  }
  for (Real l : I.surf.seg_length0) I.max_segment_length = std::max(I.max_segment_length, 1.25 * l);
  // Group table.
  Index ng = static_cast<Index>(model.group_names.size());
  for (const Body& b : model.bodies) ng = std::max(ng, b.group + 1);
  for (const RigidWall& w : model.walls) ng = std::max(ng, w.group + 1);
  for (const FrictionPair& fp : settings.friction) ng = std::max({ng, fp.group_a + 1, fp.group_b + 1});
  for (const DampingPair& dp : settings.damping) ng = std::max({ng, dp.group_a + 1, dp.group_b + 1});
  I.n_groups = ng;
  // Normal damping per pair of groups: the scene's ratio with the node
  // dashpot, unless the pair is listed (contact_settings.hpp, DampingPair).
  I.zeta.assign(ng * ng, settings.damping_ratio);
  I.body_dashpot.assign(ng * ng, 0);
  for (const DampingPair& dp : settings.damping) {
    if (dp.group_a < 0 || dp.group_b < 0) throw SceneError("contact: damping pair with a negative group");
    if (!(dp.ratio >= 0))
      throw SceneError("contact: damping between groups " + std::to_string(dp.group_a) + " and " +
                       std::to_string(dp.group_b) + ": ratio = " + std::to_string(dp.ratio) + ": must be >= 0 [-]");
    for (Index k : {I.group_pair(dp.group_a, dp.group_b), I.group_pair(dp.group_b, dp.group_a)}) {
      I.zeta[k] = dp.ratio;
      I.body_dashpot[k] = dp.velocity == DashpotVelocity::body;
      I.any_body_dashpot = I.any_body_dashpot || I.body_dashpot[k];
    }
  }
  I.law.assign(ng * ng, FrictionLaw{});
  I.has_law.assign(ng * ng, 0);
  for (const FrictionPair& fp : settings.friction) {
    if (fp.group_a < 0 || fp.group_b < 0) throw SceneError("contact: friction pair with a negative group");
    if (fp.law.mu_static < 0 || fp.law.mu_dynamic < 0 || fp.law.decay < 0)
      throw SceneError("contact: friction between groups " + std::to_string(fp.group_a) + " and " +
                       std::to_string(fp.group_b) + ": coefficients must be >= 0");
    const bool any = fp.law.mu_static > 0 || fp.law.mu_dynamic > 0;
    for (Index k : {I.group_pair(fp.group_a, fp.group_b), I.group_pair(fp.group_b, fp.group_a)}) {
      I.law[k] = fp.law;
      I.has_law[k] = any;
    }
  }
  // Sharp vertices: the two segment normals (reference geometry) turn by more
  // than 30 degrees (sharp_corner_cos, node_to_segment.hpp).
  {
    const BoundarySurface& S = I.surf;
    const std::vector<Real>& X0 = model.nodes.x0;
    const std::vector<Real>& Y0 = model.nodes.y0;
    I.vertex_sharp.assign(S.n_segments(), 0);
    for (Index s = 0; s < S.n_segments(); ++s) {
      const Index sp = S.seg_prev[s];
      Real npx, npy, nsx, nsy;
      segment_normal(X0[S.seg_a[sp]], Y0[S.seg_a[sp]], X0[S.seg_b[sp]], Y0[S.seg_b[sp]], npx, npy);
      segment_normal(X0[S.seg_a[s]], Y0[S.seg_a[s]], X0[S.seg_b[s]], Y0[S.seg_b[s]], nsx, nsy);
      I.vertex_sharp[s] = npx * nsx + npy * nsy < sharp_corner_cos;
    }
  }
  I.deep_prev.assign(I.surf.n_nodes(), 0);
  I.deep_now.assign(I.surf.n_nodes(), 0);
  set_active_bodies(nullptr);
  I.threads = omp_get_max_threads();
}

ContactSystem::~ContactSystem() = default;
ContactSystem::ContactSystem(ContactSystem&&) noexcept = default;
ContactSystem& ContactSystem::operator=(ContactSystem&&) noexcept = default;

bool ContactSystem::Impl::needs_rebuild(const Model& model) const {
  if (!built) return true;
  const Real limit2 = rebuild_travel * rebuild_travel;  // (skin / 2)^2 for straight segments
  for (std::size_t w = 0; w < model.walls.size(); ++w) {
    const Real dx = model.walls[w].ux - wall_ux_build[w], dy = model.walls[w].uy - wall_uy_build[w];
    if (dx * dx + dy * dy > limit2) return true;
  }
  const bool periodic = model.periodic_x;
  const Real period = model.x_max - model.x_min;
  const Index n = surf.n_nodes();
  const Real* X = model.nodes.x.data();
  const Real* Y = model.nodes.y.data();
  const Index* node = surf.node.data();
  Real worst = 0;
  Index bad = n;  // first non-finite node, n = none
  auto visit = [&](Index i, Real& w, Index& b) {
    Real dx = X[node[i]] - x_build[i];
    const Real dy = Y[node[i]] - y_build[i];
    if (periodic) dx = nearest_image(dx, period);  // a body wrapped by the solver has not moved
    const Real d2 = dx * dx + dy * dy;
    if (!(d2 < 1e300)) b = std::min(b, i);
    w = std::max(w, d2);
  };
  for (const auto& range : active_node_ranges) {
    // Plain locals, not a structured binding: clang before 16 cannot name a
    // binding inside an OpenMP region (the fuzz build, cmake/fuzz.cmake).
    const Index first = range.first, last = range.second;
    // No OpenMP construct for small ranges: even a region whose `if` is false
    // costs a team wake-up per step.
    if (threads > 1 && last - first > 4096) {
#pragma omp parallel for schedule(static) reduction(max : worst) reduction(min : bad) num_threads(threads)
      for (Index i = first; i < last; ++i) visit(i, worst, bad);
    } else {
      for (Index i = first; i < last; ++i) visit(i, worst, bad);
    }
  }
  if (bad < n) {
    const Index nd = node[bad];
    throw Error("contact: node " + std::to_string(nd) + " (body " + std::to_string(model.nodes.body[nd]) +
                ") has a non-finite position (" + std::to_string(X[nd]) + ", " + std::to_string(Y[nd]) + ")");
  }
  return worst > limit2;
}

void ContactSystem::Impl::rebuild(const Model& model) {
  // Keep the old lists and histories, build the new ones, then carry each
  // history across (adopt_lists). With an active set the lists are built for
  // every body (the *_full lists) and the active set's slots taken from them,
  // so that a later change of the active set only filters them again
  // (apply_active_set, contact_active_set.cpp).
  keep_old_lists();
  CandidateSlots& seg = active ? seg_full : seg_cand;
  CandidateSlots& wall = active ? wall_full : wall_cand;
  CandidateSlots& asp = active ? asp_full : asp_cand;
  // The candidate test measures the distance to the chord; the smooth curve
  // departs from it (update_curve_pad).
  update_curve_pad(model);
  grid.build(model, surf, skin + curve_pad, seg);
  // Asperities are found through the nodes near them; a tip between two
  // nodes is within the sag (< one segment length) of them, so the reach adds
  // the longest boundary segment to the skin.
  build_wall_candidates(model, surf, skin, wall, skin + max_segment_length);
  build_asperity_candidates(model, surf, wall, asp);
  full_valid = active != nullptr;
  if (active) filter_inactive(model);

  const Index n = surf.n_nodes();
  x_build.resize(n);
  y_build.resize(n);
  for (Index i = 0; i < n; ++i) {
    x_build[i] = model.nodes.x[surf.node[i]];
    y_build[i] = model.nodes.y[surf.node[i]];
  }
  wall_ux_build.resize(model.walls.size());
  wall_uy_build.resize(model.walls.size());
  for (std::size_t w = 0; w < model.walls.size(); ++w) {
    wall_ux_build[w] = model.walls[w].ux;
    wall_uy_build[w] = model.walls[w].uy;
  }
  adopt_lists();
  built = true;
  ++stats.broad_phase_rebuilds;
}

// Broad phase for the smooth surface (smooth_segment.hpp). A node that is no
// candidate was farther than skin + pad from every chord, so farther than
// skin + pad - bulge from every curve. Until the next rebuild it moves at
// most `travel` and a curve point at most w travel (w =
// smooth_segment_motion_weight = 13/12, the nodes of the curve moving at most
// travel each), so it stays outside every curve when
// travel = (skin + pad - bulge) / (1 + w). The bulge bound is taken now and
// doubled as a margin for the deformation until the next rebuild. The pad is
// zero unless the bulge is large (coarse polygons): then it keeps the travel
// at least skin / (4 (1 + w)). Straight segments (bulge 0) keep the classic
// Verlet travel skin / 2 (walls are exact shapes: no bulge).
void ContactSystem::Impl::update_curve_pad(const Model& model) {
  const Real* X = model.nodes.x.data();
  const Real* Y = model.nodes.y.data();
  const bool periodic = model.periodic_x;
  const Real period = model.x_max - model.x_min;
  Real bulge = 0;
  for (Index s = 0; s < surf.n_segments(); ++s) {
    const Index id[4] = {surf.seg_a[surf.seg_prev[s]], surf.seg_a[s], surf.seg_b[s], surf.seg_b[surf.seg_next[s]]};
    Real x[4], y[4];
    for (int j = 0; j < 4; ++j) {
      // Relative to a, nearest image (a body straddling the periodic seam).
      x[j] = periodic ? X[id[1]] + nearest_image(X[id[j]] - X[id[1]], period) : X[id[j]];
      y[j] = Y[id[j]];
    }
    bulge = std::max(bulge, curve_bulge_bound(x, y, vertex_sharp[s] != 0, vertex_sharp[surf.seg_next[s]] != 0));
  }
  const Real margin = 2 * bulge;
  offset_bound = margin;
  curve_pad = std::max(Real(0), margin - 0.75 * skin);
  rebuild_travel =
      bulge > 0 ? std::min(0.5 * skin, (skin + curve_pad - margin) / (1 + smooth_segment_motion_weight)) : 0.5 * skin;
}

void ContactSystem::set_threads(int threads) { impl_->threads = std::max(1, threads); }
void ContactSystem::set_team_adaptive(bool adaptive) {
  for (TeamChooser* c : impl_->choosers()) c->set_adaptive(adaptive);
}
std::vector<const TeamChooser*> ContactSystem::team_choosers() const {
  const auto own = impl_->choosers();
  return {own.begin(), own.end()};
}

SlotContext ContactSystem::Impl::slot_context(const Model& model, Real dt) const {
  return {model,
          surf,
          model.nodes.x.data(),
          model.nodes.y.data(),
          model.nodes.vx.data(),
          model.nodes.vy.data(),
          model.nodes.mass.data(),
          model.periodic_x,
          model.x_max - model.x_min,
          dt,
          settings.tangential_scale,
          n_groups,
          law.data(),
          has_law.data(),
          zeta.data(),
          body_dashpot.data(),
          any_body_dashpot ? dashpot.vx.data() : nullptr,
          any_body_dashpot ? dashpot.vy.data() : nullptr,
          threads};
}

void ContactSystem::add_forces(Model& model, Real dt, Real& stored_energy, Real& friction_dissipated,
                               Real& damping_dissipated, Real& wall_work) {
  Impl& I = *impl_;
  ++I.stats.calls;
  stored_energy = 0;
  if (!I.settings.enabled || I.surf.n_nodes() == 0) return;
  // The body dashpot: the second half of the last step's damping work (at
  // v^{n+1/2}, now the nodes' velocities; body_dashpot.hpp), then this
  // step's velocities.
  if (I.any_body_dashpot) {
    damping_dissipated += I.dashpot.settle(model, dt);
    I.dashpot.update_velocities(model, I.surf, I.active);
  }
  if (I.needs_rebuild(model))
    I.rebuild(model);
  else if (I.active_set_changed)
    I.apply_active_set(model);
  I.active_set_changed = false;
  const SlotContext c = I.slot_context(model, dt);
  segment_slots(c, I.seg_cand, I.vertex_sharp.data(), I.offset_bound,
                {I.seg_out.data(), I.seg_flag.data(), I.seg_hist.data(), &I.seg_chooser});
  wall_slots(c, I.wall_cand, {I.wall_out.data(), I.wall_flag.data(), I.wall_hist.data(), &I.wall_chooser});
  asperity_slots(c, I.asp_cand, {I.asp_out.data(), I.asp_flag.data(), I.asp_hist.data(), &I.asp_chooser});
  I.gather(model, dt, stored_energy, friction_dissipated, damping_dissipated, wall_work);
}

Real ContactSystem::stable_step_limit(const Model& model, const std::vector<Real>* node_mass,
                                      const std::vector<Real>* node_omega) const {
  // The penalty springs add to the stiffness; by Weyl's inequality the highest
  // frequency of the assembled system obeys omega^2 <= omega_e^2 + omega_c^2,
  // with omega_e the largest element bound at the node (the same bound the
  // solver uses, build_element_reference's omega_max) and
  // omega_c^2 = 4 k_max / m for a boundary node: two penalty passes (its own
  // against the other body's segment, theirs against its segment) against an
  // equal mass, or one pass against a rigid wall (Gershgorin row sum). With
  // the smooth surface a pass couples the slave to four master nodes with
  // weights of absolute sum <= 13/12 (smooth_segment.hpp), so a pass's row sum
  // is k (1 + 13/12) instead of 2 k: the factor 4 becomes 2 (1 + 13/12).
  // dt = 2 / sqrt(omega_e^2 + omega_c^2) per node, the smallest over nodes.
  // The hourglass part of omega_e uses the default coefficient 0.1 (it is a
  // few percent of the bound).
  const Impl& I = *impl_;
  if (!I.settings.enabled || I.surf.n_nodes() == 0) return 1e30;
  const BoundarySurface& S = I.surf;
  std::vector<ElementReference> refs;
  for (const ElementBlock& blk : model.blocks)
    refs.push_back(build_element_reference(blk, model.nodes, std::get<LinearElastic>(model.materials.at(blk.material)),
                                           model.plane, model.thickness, 0.1));
  std::vector<Real> we(model.nodes.n_nodes(), 0);
  for (Index s = 0; s < S.n_segments(); ++s) {
    const Real w = refs[S.seg_block[s]].omega_max[S.seg_element[s]];
    we[S.seg_a[s]] = std::max(we[S.seg_a[s]], w);
    we[S.seg_b[s]] = std::max(we[S.seg_b[s]], w);
  }
  const Real kscale = std::max(Real(1), I.settings.tangential_scale);
  Real dt = 1e30;
  for (Index bn = 0; bn < S.n_nodes(); ++bn) {
    const Index nd = S.node[bn];
    const bool replaced = node_mass && (*node_mass)[nd] > 0;
    const Real m = replaced ? (*node_mass)[nd] : model.nodes.mass[nd];
    const Real w = replaced ? (*node_omega)[nd] : we[nd];
    if (!(m > 0)) continue;  // masses not assembled yet: no bound from this node
    // The penalty spring's own k, not softened by a compliance in series:
    // the bound then keeps about as many steps per contact as without it (at
    // the softened bound a rigid grain's impact took 10 steps and gained
    // energy: e 1.006).
    const Real wc2 = 2 * (1 + smooth_segment_motion_weight) * kscale * S.node_stiffness[bn] / m;
    dt = std::min(dt, 2 / std::sqrt(w * w + wc2));
  }
  return dt;
}

void ContactSystem::set_compliance(const std::vector<Real>& per_node) {
  BoundarySurface& S = impl_->surf;
  S.node_compliance.assign(S.n_nodes(), 0.0);
  S.seg_compliance.assign(S.n_segments(), 0.0);
  bool any = false;
  for (Index bn = 0; bn < S.n_nodes(); ++bn) {
    S.node_compliance[bn] = per_node.at(S.node[bn]);
    any = any || S.node_compliance[bn] > 0;
  }
  for (Index sg = 0; sg < S.n_segments(); ++sg)
    S.seg_compliance[sg] = 0.5 * (per_node.at(S.seg_a[sg]) + per_node.at(S.seg_b[sg]));
  if (!any) S.node_compliance.clear(), S.seg_compliance.clear();
}

const ContactStats& ContactSystem::stats() const { return impl_->stats; }
void ContactSystem::set_record_pair_forces(bool on) { impl_->settings.record_pair_forces = on; }
const std::vector<PairResultant>& ContactSystem::pair_resultants() const { return impl_->pairs; }
const std::vector<WallResultant>& ContactSystem::wall_resultants() const { return impl_->wall_forces; }
Real ContactSystem::skin() const { return impl_->skin; }
Index ContactSystem::n_boundary_segments() const { return impl_->surf.n_segments(); }
Index ContactSystem::n_boundary_nodes() const { return impl_->surf.n_nodes(); }

}  // namespace granfem

// ---- checkpoints ---------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem {
namespace {
constexpr char kContactMagic[9] = "GFCONTC1";
// 2: smooth-surface padding and rebuild travel; 3: asperity slots; 4: slip
// springs; 5: the full lists of the active set (contact_active_set.cpp).
constexpr std::uint32_t kContactVersion = 5;
}  // namespace

void ContactSystem::save_state(std::vector<char>& out) const {
  const Impl& I = *impl_;
  StateWriter w(out, kContactMagic, kContactVersion);
  // Identity of the scene: what the constructor derived from model and settings.
  w.put(I.surf.n_nodes());
  w.put(I.surf.n_segments());
  w.put(I.skin);
  w.put(I.n_groups);
  // Candidate lists of the last build and what they were built at.
  w.put(static_cast<std::uint8_t>(I.built));
  for (const auto* v : {&I.seg_cand.slot_node, &I.seg_cand.slot_body, &I.seg_cand.slot_begin, &I.seg_cand.item,
                        &I.wall_cand.slot_node, &I.wall_cand.slot_wall, &I.wall_cand.slot_begin, &I.wall_cand.item,
                        &I.asp_cand.slot_body, &I.asp_cand.slot_wall, &I.asp_cand.slot_asperity, &I.asp_cand.slot_gid,
                        &I.asp_cand.slot_begin, &I.asp_cand.item})
    w.put_vector(*v);
  w.put_vector(I.seg_hist);
  w.put_vector(I.wall_hist);
  w.put_vector(I.asp_hist);
  w.put_vector(I.x_build);
  w.put_vector(I.y_build);
  w.put_vector(I.wall_ux_build);
  w.put_vector(I.wall_uy_build);
  // Smooth master surface: the padding and the rebuild travel of the last
  // build (update_curve_pad; they decide the next rebuild and the narrow
  // phase's offset bound), and the corner flags (identity, from the reference).
  w.put(I.curve_pad);
  w.put(I.rebuild_travel);
  w.put(I.offset_bound);
  w.put_vector(I.vertex_sharp);
  w.put_vector(I.deep_prev);
  w.put_vector(I.pairs);
  // Statistics, field by field (one holds a string).
  const ContactStats& st = I.stats;
  w.put(st.max_penetration);
  w.put(st.max_penetration_rel);
  w.put(st.active_pairs);
  w.put(st.max_active_pairs);
  w.put(st.broad_phase_rebuilds);
  w.put(st.pass_through_events);
  w.put(st.penetration_now);
  w.put(st.penetration_rel_now);
  w.put(st.active_contacts);
  w.put(st.candidate_pairs);
  w.put(st.calls);
  w.put_string(st.last_pass_through);
  w.put(st.active_set_updates);
  w.put(static_cast<std::uint8_t>(I.full_valid));
  w.put(static_cast<std::uint8_t>(I.active_set_changed));
  for (const CandidateSlots* l : {&I.seg_full, &I.wall_full, &I.asp_full})
    for (const auto* v :
         {&l->slot_node, &l->slot_body, &l->slot_wall, &l->slot_asperity, &l->slot_gid, &l->slot_begin, &l->item})
      w.put_vector(*v);
  if (I.any_body_dashpot) I.dashpot.save(w);  // only with a body dashpot: other runs keep their layout
}

// The candidate slots index into the boundary: refuse any out of range (a
// corrupt blob must not become an out-of-bounds read in add_forces or in the
// active-set filter).
void ContactSystem::Impl::check_restored_slots() const {
  const Index n_bodies = static_cast<Index>(surf.body_node_begin.size());
  const Index n_walls = static_cast<Index>(wall_ux_build.size());
  const auto fail = [](const std::string& what) { throw Error("contact state: " + what + " (corrupt)"); };
  const auto in = [](Index v, Index n) { return v >= 0 && v < n; };
  // kind: 's' segment slots, 'w' wall slots, 'a' asperity slots.
  const auto check = [&](const CandidateSlots& l, char kind) {
    const Index n = l.n_slots();
    if (l.slot_begin.empty()) {  // never built: no slots at all
      for (const auto* c : {&l.slot_node, &l.slot_body, &l.slot_wall, &l.slot_asperity, &l.slot_gid, &l.item})
        if (!c->empty()) fail("candidates without offsets");
      return;
    }
    if (l.slot_begin.front() != 0 || l.slot_begin.back() > static_cast<Index>(l.item.size()))
      fail("candidate offsets that do not fit the candidates");
    for (std::size_t k = 1; k < l.slot_begin.size(); ++k)
      if (l.slot_begin[k] < l.slot_begin[k - 1]) fail("candidate offsets out of order");
    const auto column = [&](const std::vector<Index>& c, Index range, const char* name) {
      if (static_cast<Index>(c.size()) != n) fail(std::string("a candidate column (") + name + ") of another length");
      for (Index v : c)
        if (!in(v, range)) fail(std::string("a candidate slot names a ") + name + " out of range");
    };
    if (kind != 'a') column(l.slot_node, surf.n_nodes(), "boundary node");
    if (kind != 'w') column(l.slot_body, n_bodies, "body");
    if (kind != 's') column(l.slot_wall, n_walls, "wall");
    if (kind == 'a') {
      column(l.slot_asperity, std::numeric_limits<Index>::max(), "asperity");
      column(l.slot_gid, std::numeric_limits<Index>::max(), "asperity id");
    }
    if (kind != 'w')
      for (Index sg : l.item)
        if (!in(sg, surf.n_segments())) fail("a candidate names a segment out of range");
  };
  check(seg_cand, 's');
  check(wall_cand, 'w');
  check(asp_cand, 'a');
  if (full_valid) {
    check(seg_full, 's');
    check(wall_full, 'w');
    check(asp_full, 'a');
  }
}

void ContactSystem::restore_state(const std::vector<char>& in) {
  Impl& I = *impl_;
  StateReader r(in, kContactMagic, 4, kContactVersion, "contact state");
  r.expect(I.surf.n_nodes(), "boundary node count");
  r.expect(I.surf.n_segments(), "boundary segment count");
  r.expect(I.skin, "broad-phase skin");
  r.expect(I.n_groups, "contact group count");
  I.built = r.get<std::uint8_t>() != 0;
  // Each list's slot count is the length of its first column (n_slots()
  // counts the offsets, read after it).
  const auto n_of = [](const std::vector<Index>& v) { return static_cast<std::int64_t>(v.size()); };
  r.get_vector(I.seg_cand.slot_node, "segment slots");
  r.get_vector(I.seg_cand.slot_body, "segment slot bodies", n_of(I.seg_cand.slot_node));
  r.get_vector(I.seg_cand.slot_begin, "segment slot offsets", n_of(I.seg_cand.slot_node) + 1);
  r.get_vector(I.seg_cand.item, "segment candidates");
  r.get_vector(I.wall_cand.slot_node, "wall slots");
  r.get_vector(I.wall_cand.slot_wall, "wall slot walls", n_of(I.wall_cand.slot_node));
  r.get_vector(I.wall_cand.slot_begin, "wall slot offsets", n_of(I.wall_cand.slot_node) + 1);
  r.get_vector(I.wall_cand.item, "wall candidates");
  r.get_vector(I.asp_cand.slot_body, "asperity slots");
  r.get_vector(I.asp_cand.slot_wall, "asperity slot walls", n_of(I.asp_cand.slot_body));
  r.get_vector(I.asp_cand.slot_asperity, "asperity slot asperities", n_of(I.asp_cand.slot_body));
  r.get_vector(I.asp_cand.slot_gid, "asperity slot ids", n_of(I.asp_cand.slot_body));
  r.get_vector(I.asp_cand.slot_begin, "asperity slot offsets", n_of(I.asp_cand.slot_body) + 1);
  r.get_vector(I.asp_cand.item, "asperity candidates");
  r.get_vector(I.seg_hist, "segment slip history", I.seg_cand.n_slots());
  r.get_vector(I.wall_hist, "wall slip history", I.wall_cand.n_slots());
  r.get_vector(I.asp_hist, "asperity slip history", I.asp_cand.n_slots());
  const std::int64_t built_nodes = I.built ? I.surf.n_nodes() : -1;
  r.get_vector(I.x_build, "build positions x", built_nodes);
  r.get_vector(I.y_build, "build positions y", built_nodes);
  r.get_vector(I.wall_ux_build, "build wall displacements x");
  r.get_vector(I.wall_uy_build, "build wall displacements y", static_cast<std::int64_t>(I.wall_ux_build.size()));
  r.get(I.curve_pad);
  r.get(I.rebuild_travel);
  r.get(I.offset_bound);
  std::vector<char> sharp;
  r.get_vector(sharp, "sharp-corner flags", static_cast<std::int64_t>(I.vertex_sharp.size()));
  if (sharp != I.vertex_sharp) throw Error("contact state: the boundary's sharp corners differ from this model's");
  r.get_vector(I.deep_prev, "pass-through flags", I.surf.n_nodes());
  r.get_vector(I.pairs, "pair resultants");
  ContactStats& st = I.stats;
  r.get(st.max_penetration);
  r.get(st.max_penetration_rel);
  r.get(st.active_pairs);
  r.get(st.max_active_pairs);
  r.get(st.broad_phase_rebuilds);
  r.get(st.pass_through_events);
  r.get(st.penetration_now);
  r.get(st.penetration_rel_now);
  r.get(st.active_contacts);
  r.get(st.candidate_pairs);
  r.get(st.calls);
  st.last_pass_through = r.get_string("last pass-through");
  // Layout 4 has no full lists: the next change of the active set rebuilds.
  I.full_valid = I.active_set_changed = false;
  if (r.version() >= 5) {
    r.get(st.active_set_updates);
    I.full_valid = r.get<std::uint8_t>() != 0;
    I.active_set_changed = r.get<std::uint8_t>() != 0;
    for (CandidateSlots* l : {&I.seg_full, &I.wall_full, &I.asp_full})
      for (auto* v :
           {&l->slot_node, &l->slot_body, &l->slot_wall, &l->slot_asperity, &l->slot_gid, &l->slot_begin, &l->item})
        r.get_vector(*v, "full candidate lists");
  }
  // Its forces act on boundary nodes only (surf.node is sorted).
  if (I.any_body_dashpot) I.dashpot.restore(r, I.surf.node.empty() ? 0 : I.surf.node.back() + 1);
  r.finish();
  I.check_restored_slots();
  // Per-slot scratch of this step (written before it is read).
  I.seg_out.assign(I.seg_cand.n_slots(), SlotResult{});
  I.wall_out.assign(I.wall_cand.n_slots(), SlotResult{});
  I.seg_flag.assign(I.seg_cand.n_slots(), 0);
  I.wall_flag.assign(I.wall_cand.n_slots(), 0);
  I.asp_out.assign(I.asp_cand.n_slots(), SlotResult{});
  I.asp_flag.assign(I.asp_cand.n_slots(), 0);
  I.deep_now.assign(I.surf.n_nodes(), 0);
}

}  // namespace granfem
