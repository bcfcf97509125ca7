// The contact system: orchestrates boundary extraction (once), the grid broad
// phase (rebuilt only when some boundary node or wall has moved more than half
// the skin), the node-to-segment narrow phase both ways between every pair of
// bodies (single surface) against each master segment's smooth C1 curve
// (smooth_segment.hpp: the force is the exact gradient of the booked penalty
// energy), node-to-rigid-wall contact, the composed contact
// law (penalty + damping + Coulomb elastic slip), the energy terms, the
// guards (penetration, pass-through) and the per-body-pair resultants.
//
// Determinism: every candidate slot is evaluated by exactly one thread into
// its own output record; forces, energies and statistics are then gathered
// serially in slot order. The result is the same bits at any thread count.
#include "solver/contact/contact_system.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include "solver/contact/boundary_extraction.hpp"
#include "solver/contact/broad_phase_grid.hpp"
#include "solver/contact/contact_response.hpp"
#include "solver/contact/node_to_segment.hpp"
#include "solver/contact/rigid_wall_contact.hpp"
#include "solver/contact/smooth_segment.hpp"
#include "solver/core/errors.hpp"
#include "solver/elements/element_reference.hpp"

namespace granfem {
namespace {

// One candidate slot's result for this step (written by one thread only).
struct SlotResult {
  Real fx = 0, fy = 0;    // contact force on the slave node [N/m]
  Real fn = 0, ft = 0;    // normal and tangential parts [N/m]
  Real px = 0, py = 0;    // contact point [m]
  Real xi = 0;            // master segment coordinate (body contacts) [-]
  Real stored = 0, friction = 0, damping = 0;  // [J/m]
  Real penetration = 0, penetration_rel = 0;   // [m], [-]
  Index master = -1;      // master segment (body contact) or asperity (wall; -1 = line)
  Real w[4] = {0, 0, 0, 0}; // master weights of (prev, a, b, next) (smooth_segment.hpp) [-]
  char active = 0;        // 1 = force applied
  char deep = 0;          // 1 = node beyond the pass-through depth
};

// Fraction of the master element size beyond which a node inside a body is
// no longer a contact but a pass-through (the nearest face would push it the
// wrong way through a thin part): half an element. Detection relies on the
// crossed face being the nearest one, so it holds for parts more than one
// element thick (every grain); a node past the middle of a one-element-thick
// part is indistinguishable from one entering through the far face. The
// default skin (half a boundary segment, 0.74 mm on a 64-quad grain) exceeds
// this depth (0.42 mm there), so the crossed face stays a candidate.
constexpr Real pass_through_depth = 0.5;

// What every kind of touching slot records alike: the response resolved along
// the contact normal n and tangent t = (-ny, nx), the contact point, the
// energies and the penetration (absolute, and relative to the local size).
inline void set_touching(SlotResult& r, const ContactResponse& cr, Real nx, Real ny, Real px, Real py, Real pen,
                         Real size) {
  r.active = 1;
  r.fn = cr.fn;
  r.ft = cr.ft;
  r.fx = cr.fn * nx + cr.ft * -ny;
  r.fy = cr.fn * ny + cr.ft * nx;
  r.px = px;
  r.py = py;
  r.stored = cr.stored;
  r.friction = cr.friction_dissipated;
  r.damping = cr.damping_dissipated;
  r.penetration = pen;
  r.penetration_rel = pen / size;
}

// The flag byte of a slot's result: nonzero when the gather must read it.
inline std::uint8_t slot_flag(const SlotResult& r) {
  return static_cast<std::uint8_t>((r.active ? 1 : 0) | (r.deep ? 2 : 0));
}
// Tolerance on the projection coordinate so that a node exactly at a vertex
// is seen by both segments (the nearer-face choice then picks one).
constexpr Real xi_tolerance = 1e-9;

// Runs slot(i) for i in [0, n): across threads for many slots, else serially
// without entering any OpenMP construct (even a region with a false `if`
// clause wakes the team, a syscall per step). Each slot writes only its own
// output record, so the result is the same at any thread count.
template <class Slot>
void for_each_slot(int threads, Index n, Slot&& slot) {
  if (threads > 1 && n > 256) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (Index i = 0; i < n; ++i) slot(i);
  } else {
    for (Index i = 0; i < n; ++i) slot(i);
  }
}

}  // namespace

struct ContactSystem::Impl {
  ContactSettings settings;
  ContactStats stats;
  std::vector<PairResultant> pairs;

  BoundarySurface surf;
  BroadPhaseGrid grid;
  SegmentCandidates seg_cand, seg_cand_old;
  WallCandidates wall_cand, wall_cand_old;
  AsperityCandidates asp_cand, asp_cand_old;   // rough walls: asperity against grain chords
  std::vector<Real> asp_hist, asp_hist_old;    // per asperity slot [N/m]
  std::vector<Real> seg_hist, seg_hist_old;    // elastic-slip force per body slot [N/m]
  std::vector<Real> wall_hist, wall_hist_old;  // per wall slot [N/m]
  // Per slot of this step: a flag byte (kSlotActive | kSlotDeep), written for
  // every slot, and the full result, written only where a flag is set. The
  // full 144-byte result for every slot was 80 MB written and read back per
  // step at 20,000 grains (558k slots, ~0.5 % of them touching): the
  // superlinear part of the contact-scaling benchmark.
  std::vector<SlotResult> seg_out, wall_out, asp_out;
  std::vector<std::uint8_t> seg_flag, wall_flag, asp_flag;
  std::vector<Real> x_build, y_build;          // boundary node positions at the last build [m]
  std::vector<Real> wall_ux_build, wall_uy_build;
  std::vector<char> deep_prev, deep_now;       // per boundary node: beyond the pass-through depth
  bool built = false;
  Real skin = 0;
  Real max_segment_length = 0;  // longest boundary segment (reference, x 1.25 for stretch) [m]
  // Smooth master surface (smooth_segment.hpp): per segment, whether its
  // start vertex a is a sharp corner (fixed from the reference geometry), and
  // the broad-phase padding and the rebuild travel that cover the curve's
  // departure from the chord (update_curve_pad).
  std::vector<char> vertex_sharp;
  Real curve_pad = 0;       // added to the skin of the segment candidates [m]
  Real rebuild_travel = 0;  // a node or wall moving farther than this since the build triggers a rebuild [m]
  Real offset_bound = 0;    // bound of any curve's offset from its chord until the next rebuild [m]
  void update_curve_pad(const Model& model);
  // OpenMP threads of the slot loops (results do not depend on it: the gather
  // is serial in slot order). The solver sets its own count.
  int threads = 1;

  // Active bodies (issue 8): nullptr = all. Boundary-node ranges of the active
  // bodies, so the per-step rebuild check visits active nodes only.
  const std::vector<std::uint8_t>* active = nullptr;
  std::vector<std::pair<Index, Index>> active_node_ranges;
  void filter_inactive(const Model& model);

  // Friction per pair of groups (LAMMPS init_one style table, built once).
  Index n_groups = 0;
  std::vector<FrictionLaw> law;
  std::vector<char> has_law;

  // Scratch for the active-pair count.
  std::vector<Index> stamp, dir_begin, dir_master;

  void rebuild(const Model& model);
  bool needs_rebuild(const Model& model) const;
  Index group_pair(Index ga, Index gb) const { return ga * n_groups + gb; }
};

ContactSystem::ContactSystem(const Model& model, const ContactSettings& settings)
    : impl_(std::make_unique<Impl>()) {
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
  I.n_groups = ng;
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
  for (const auto& [first, last] : active_node_ranges) {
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
  // history across through the explicit old -> new slot map (both lists are
  // sorted by (node, master), so the map is one merge pass).
  std::swap(seg_cand, seg_cand_old);
  std::swap(wall_cand, wall_cand_old);
  std::swap(seg_hist, seg_hist_old);
  std::swap(wall_hist, wall_hist_old);
  std::swap(asp_cand, asp_cand_old);
  std::swap(asp_hist, asp_hist_old);
  // The candidate test measures the distance to the chord; the smooth curve
  // departs from it (update_curve_pad).
  update_curve_pad(model);
  grid.build(model, surf, skin + curve_pad, seg_cand);
  // Asperities are found through the nodes near them; a tip between two
  // nodes is within the sag (< one segment length) of them, so the reach adds
  // the longest boundary segment to the skin.
  build_wall_candidates(model, surf, skin, wall_cand, skin + max_segment_length);
  if (active) filter_inactive(model);
  build_asperity_candidates(model, surf, wall_cand, asp_cand);

  auto carry = [](const std::vector<Index>& old_node, const std::vector<Index>& old_master,
                  const std::vector<Real>& old_hist, const std::vector<Index>& new_node,
                  const std::vector<Index>& new_master, std::vector<Real>& new_hist) {
    new_hist.assign(new_node.size(), 0);
    std::size_t i = 0, j = 0;
    while (i < old_node.size() && j < new_node.size() && i < old_hist.size()) {
      const auto ko = std::make_pair(old_node[i], old_master[i]);
      const auto kn = std::make_pair(new_node[j], new_master[j]);
      if (ko == kn) new_hist[j++] = old_hist[i++];
      else if (ko < kn) ++i;   // that contact is gone (separated beyond the skin)
      else ++j;                // a new candidate: no history
    }
  };
  carry(seg_cand_old.slot_node, seg_cand_old.slot_body, seg_hist_old, seg_cand.slot_node, seg_cand.slot_body, seg_hist);
  carry(wall_cand_old.slot_node, wall_cand_old.slot_wall, wall_hist_old, wall_cand.slot_node, wall_cand.slot_wall,
        wall_hist);
  carry(asp_cand_old.slot_body, asp_cand_old.slot_gid, asp_hist_old, asp_cand.slot_body, asp_cand.slot_gid, asp_hist);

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
  seg_out.resize(seg_cand.n_slots());
  wall_out.resize(wall_cand.n_slots());
  seg_flag.resize(seg_cand.n_slots());
  wall_flag.resize(wall_cand.n_slots());
  asp_out.resize(asp_cand.n_slots());
  asp_flag.resize(asp_cand.n_slots());
  built = true;
  ++stats.broad_phase_rebuilds;
  stats.candidate_pairs = static_cast<Index>(seg_cand.seg.size()) + wall_cand.n_slots() +
                          static_cast<Index>(asp_cand.seg.size());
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
  rebuild_travel = bulge > 0 ? std::min(0.5 * skin, (skin + curve_pad - margin) / (1 + smooth_segment_motion_weight))
                             : 0.5 * skin;
}

// Drops the candidate slots that involve an inactive body (slave node's body,
// or the master body of a segment slot), keeping the lists sorted.
void ContactSystem::Impl::filter_inactive(const Model& model) {
  const std::vector<std::uint8_t>& on = *active;
  auto node_on = [&](Index bn) { return on[model.nodes.body[surf.node[bn]]] != 0; };
  {
    SegmentCandidates f;
    f.slot_begin.push_back(0);
    for (Index i = 0; i < seg_cand.n_slots(); ++i) {
      if (!node_on(seg_cand.slot_node[i]) || !on[seg_cand.slot_body[i]]) continue;
      f.slot_node.push_back(seg_cand.slot_node[i]);
      f.slot_body.push_back(seg_cand.slot_body[i]);
      for (Index c = seg_cand.slot_begin[i]; c < seg_cand.slot_begin[i + 1]; ++c) f.seg.push_back(seg_cand.seg[c]);
      f.slot_begin.push_back(static_cast<Index>(f.seg.size()));
    }
    seg_cand = std::move(f);
  }
  {
    WallCandidates f;
    f.slot_begin.push_back(0);
    for (Index i = 0; i < wall_cand.n_slots(); ++i) {
      if (!node_on(wall_cand.slot_node[i])) continue;
      f.slot_node.push_back(wall_cand.slot_node[i]);
      f.slot_wall.push_back(wall_cand.slot_wall[i]);
      for (Index c = wall_cand.slot_begin[i]; c < wall_cand.slot_begin[i + 1]; ++c)
        f.asperity.push_back(wall_cand.asperity[c]);
      f.slot_begin.push_back(static_cast<Index>(f.asperity.size()));
    }
    wall_cand = std::move(f);
  }
}

void ContactSystem::set_threads(int threads) { impl_->threads = std::max(1, threads); }

void ContactSystem::set_active_bodies(const std::vector<std::uint8_t>* mask) {
  Impl& I = *impl_;
  I.active = mask;
  I.active_node_ranges.clear();
  const Index nb = static_cast<Index>(I.surf.body_node_begin.size());
  for (Index b = 0; b < nb; ++b) {
    if (mask && !(*mask)[b]) continue;
    const Index first = I.surf.body_node_begin[b], last = I.surf.body_node_end[b];
    if (last <= first) continue;
    if (!I.active_node_ranges.empty() && I.active_node_ranges.back().second == first)
      I.active_node_ranges.back().second = last;
    else
      I.active_node_ranges.push_back({first, last});
  }
  I.built = false;  // the candidate lists follow the active set
}

void ContactSystem::add_forces(Model& model, Real dt, Real& stored_energy, Real& friction_dissipated,
                               Real& damping_dissipated, Real& wall_work) {
  Impl& I = *impl_;
  ++I.stats.calls;
  stored_energy = 0;
  if (!I.settings.enabled || I.surf.n_nodes() == 0) return;
  if (I.needs_rebuild(model)) I.rebuild(model);

  const BoundarySurface& S = I.surf;
  const Real* X = model.nodes.x.data();
  const Real* Y = model.nodes.y.data();
  const Real* VX = model.nodes.vx.data();
  const Real* VY = model.nodes.vy.data();
  const Real* M = model.nodes.mass.data();
  const bool periodic = model.periodic_x;
  const Real period = model.x_max - model.x_min;
  const Real zeta = I.settings.damping_ratio;
  const Real tscale = I.settings.tangential_scale;
  // The response of one touching slot of any kind: penetration pen [m],
  // penalty k [N/m], unit normal (nx, ny) towards the slave, slave-minus-master
  // velocity (vrx, vry) [m/s], effective mass [kg], the two contact groups;
  // the slot's friction history h (elastic slip force) is updated.
  const auto respond = [&](Real pen, Real k, Real nx, Real ny, Real vrx, Real vry, Real m_eff,
                           Index group_a, Index group_b, Real& h) {
    const Real tx = -ny, ty = nx;
    const Real vn = vrx * nx + vry * ny, vt = vrx * tx + vry * ty;
    const Index gp = I.group_pair(group_a, group_b);
    const ContactResponse cr =
        contact_response(pen, k, tscale * k, vn, vt, m_eff, zeta, I.law[gp], I.has_law[gp], h, dt);
    h = cr.ft;
    return cr;
  };
  // Every slot kind: contact(i) gives slot i's result (across threads); then
  // an open contact forgets its elastic slip (tested first: most slots are
  // open and already 0, and an unchanged line is not written back), the flag
  // byte is always written, the full result only when the flag is set.
  const auto run_slots = [&](Index n, SlotResult* out, std::uint8_t* flag, Real* hist,
                             const auto& contact) {
    for_each_slot(I.threads, n, [&](Index i) {
      const SlotResult r = contact(i);
      if (!r.active && hist[i] != 0) hist[i] = 0;
      flag[i] = slot_flag(r);
      if (flag[i]) out[i] = r;
    });
  };

  // ---- Node-to-segment contacts, both ways (each slot is one slave node
  // against one master body; the nearest face of that body decides).
  {
    const SegmentCandidates& C = I.seg_cand;
    Real* hist = I.seg_hist.data();
    run_slots(C.n_slots(), I.seg_out.data(), I.seg_flag.data(), hist, [&](Index i) {
      SlotResult r;
      const Index bn = C.slot_node[i];
      const Index ns = S.node[bn];
      Real best_abs = 1e300;
      CurveProjection best;
      Index best_seg = -1;
      Real best_shift = 0;
      // Closest point on candidate s's smooth curve (smooth_segment.hpp),
      // started from the chord projection xi0; keeps the nearest by |gap|.
      auto try_segment = [&](Index s, Real shift, Real xi0) {
        const Index id[4] = {S.seg_a[S.seg_prev[s]], S.seg_a[s], S.seg_b[s], S.seg_b[S.seg_next[s]]};
        const Real px[4] = {X[id[0]], X[id[1]], X[id[2]], X[id[3]]};
        const Real py[4] = {Y[id[0]], Y[id[1]], Y[id[2]], Y[id[3]]};
        const CurveProjection p = project_on_curve(X[ns] + shift, Y[ns], px, py, I.vertex_sharp[s] != 0,
                                                   I.vertex_sharp[S.seg_next[s]] != 0, std::clamp(xi0, Real(0), Real(1)));
        if (!p.ok || p.t < -xi_tolerance || p.t > 1 + xi_tolerance) return;
        if (std::abs(p.gap) < best_abs) { best_abs = std::abs(p.gap); best = p; best_seg = s; best_shift = shift; }
      };
      // Cheap bounds from the chord: the curve's offset from the chord along
      // its normal lies in [lo, hi] (curve_offset_range, smooth_segment.hpp),
      // so an accepted closest point has |gap| >= the distance from the chord
      // gap to [lo, hi], and a negative gap needs chord gap < hi (the curve
      // normal stays within 90 degrees of the chord's). The closest-point iteration then runs only when some
      // candidate can touch, and only on candidates that can beat the best so
      // far, in increasing order of the bound (the result is the nearest
      // face, as without the bounds). A node beyond a chord's ends by half a
      // segment has its closest point on a neighbouring piece.
      constexpr int max_near = 16;
      struct Near { Real lb, xi, shift; Index s; };
      Near near[max_near];
      int n_near = 0;
      bool may_touch = false, overflow = false;
      for (Index c = C.slot_begin[i]; c < C.slot_begin[i + 1]; ++c) {
        const Index s = C.seg[c];
        const Index a = S.seg_a[s], b = S.seg_b[s];
        const Real shift = periodic ? nearest_image(X[ns] - X[a], period) - (X[ns] - X[a]) : 0;
        const SegmentProjection q = project_on_segment(X[ns] + shift, Y[ns], X[a], Y[a], X[b], Y[b]);
        if (q.xi < -0.5 || q.xi > 1.5) continue;
        if (q.gap >= I.offset_bound) {  // far outside: cannot touch; a weaker bound, no neighbour loads
          if (n_near == max_near) { overflow = true; continue; }
          near[n_near++] = {q.gap - I.offset_bound, q.xi, shift, s};
          continue;
        }
        const Index ip = S.seg_a[S.seg_prev[s]], in = S.seg_b[S.seg_next[s]];
        const Real px[4] = {X[ip], X[a], X[b], X[in]};
        const Real py[4] = {Y[ip], Y[a], Y[b], Y[in]};
        Real lo, hi;
        curve_offset_range(px, py, I.vertex_sharp[s] != 0, I.vertex_sharp[S.seg_next[s]] != 0, q.nx, q.ny, lo, hi);
        may_touch = may_touch || q.gap < hi;
        if (n_near == max_near) { overflow = true; continue; }
        near[n_near++] = {std::max({Real(0), q.gap - hi, lo - q.gap}), q.xi, shift, s};
      }
      if (may_touch && overflow) {  // many candidates (a very fine master): all of them, in id order
        for (Index c = C.slot_begin[i]; c < C.slot_begin[i + 1]; ++c) {
          const Index s = C.seg[c];
          const Index a = S.seg_a[s], b = S.seg_b[s];
          const Real shift = periodic ? nearest_image(X[ns] - X[a], period) - (X[ns] - X[a]) : 0;
          const SegmentProjection q = project_on_segment(X[ns] + shift, Y[ns], X[a], Y[a], X[b], Y[b]);
          if (q.xi >= -0.5 && q.xi <= 1.5) try_segment(s, shift, q.xi);
        }
      } else if (may_touch) {
        for (;;) {
          int k = -1;
          for (int j = 0; j < n_near; ++j)
            if (near[j].lb < best_abs && (k < 0 || near[j].lb < near[k].lb)) k = j;
          if (k < 0) break;
          try_segment(near[k].s, near[k].shift, near[k].xi);
          near[k].lb = 1e300;  // done
        }
      }
      if (best_seg >= 0 && best.gap < 0) {
        const Real pen = -best.gap;
        if (pen > pass_through_depth * S.seg_size[best_seg]) {
          r.deep = 1;
          r.master = best_seg;
          r.penetration = pen;
          r.penetration_rel = pen / S.seg_size[best_seg];
        } else {
          const Index a = S.seg_a[best_seg], b = S.seg_b[best_seg];
          const Index ip = S.seg_a[S.seg_prev[best_seg]], in = S.seg_b[S.seg_next[best_seg]];
          const Real xi = std::clamp(best.t, Real(0), Real(1));
          // LS-DYNA uses the master segment's stiffness; the smaller of
          // master and slave keeps a fine slave mesh stable against a coarse
          // master (stable_step_limit bounds it with the slave's own k).
          const Real k = std::min(S.seg_stiffness[best_seg], S.node_stiffness[bn]);
          // Contact direction: the normal of the smooth surface at the
          // closest point, the exact gradient of the gap (smooth_segment.hpp).
          const Real nx = best.nx, ny = best.ny;
          const Real* w = best.w;
          const Real vrx = VX[ns] - (w[0] * VX[ip] + w[1] * VX[a] + w[2] * VX[b] + w[3] * VX[in]);
          const Real vry = VY[ns] - (w[0] * VY[ip] + w[1] * VY[a] + w[2] * VY[b] + w[3] * VY[in]);
          const Real mm = (1 - xi) * M[a] + xi * M[b];
          const Real m_eff = (M[ns] > 0 && mm > 0) ? M[ns] * mm / (M[ns] + mm) : 0;
          const ContactResponse cr =
              respond(pen, k, nx, ny, vrx, vry, m_eff, model.bodies[model.nodes.body[ns]].group,
                      model.bodies[S.seg_body[best_seg]].group, hist[i]);
          r.master = best_seg;
          r.xi = xi;
          for (int j = 0; j < 4; ++j) r.w[j] = w[j];
          // The point on the master surface, in the slave's image.
          set_touching(r, cr, nx, ny, best.cx - best_shift, best.cy, pen, S.seg_size[best_seg]);
        }
      }
      return r;
    });
  }

  // ---- Node-to-rigid-wall contacts (the wall obstacle is the master).
  {
    const WallCandidates& C = I.wall_cand;
    Real* hist = I.wall_hist.data();
    run_slots(C.n_slots(), I.wall_out.data(), I.wall_flag.data(), hist, [&](Index i) {
      SlotResult r;
      const Index bn = C.slot_node[i];
      const Index ns = S.node[bn];
      const RigidWall& w = model.walls[C.slot_wall[i]];
      // The line only: the asperities meet the grain's chords (below).
      const WallDistance d = wall_distance(w, wall_wraps(model, w), period, X[ns], Y[ns], nullptr, 0);
      if (d.phi < 0) {
        const Real pen = -d.phi;
        const ContactResponse cr =
            respond(pen, S.node_stiffness[bn], d.nx, d.ny, VX[ns] - w.vx, VY[ns] - w.vy, M[ns],
                    model.bodies[model.nodes.body[ns]].group, w.group, hist[i]);
        // A half-plane has no wrong side to push towards, so a deep node is
        // still pushed out, and reported.
        r.deep = pen > pass_through_depth * S.node_size[bn];
        r.master = d.asperity;
        set_touching(r, cr, d.nx, d.ny, X[ns] + pen * d.nx, Y[ns] + pen * d.ny, pen, S.node_size[bn]);
      }
      return r;
    });
  }

  // ---- Asperity-to-chord contacts (rough walls; the grain's boundary is the
  // master, rigid_wall_contact.hpp: asperity_to_segments).
  {
    const AsperityCandidates& C = I.asp_cand;
    Real* hist = I.asp_hist.data();
    run_slots(C.n_slots(), I.asp_out.data(), I.asp_flag.data(), hist, [&](Index i) {
      SlotResult r;
      const RigidWall& w = model.walls[C.slot_wall[i]];
      const AsperityPoint q = asperity_to_segments(w, wall_wraps(model, w), period, C.slot_asperity[i], X, Y,
                                                   S.seg_a.data(), S.seg_b.data(), S.seg_prev.data(), S.seg_next.data(),
                                                   C.seg.data() + C.slot_begin[i],
                                                   C.slot_begin[i + 1] - C.slot_begin[i]);
      if (q.seg >= 0 && q.phi < 0) {
        const Real pen = -q.phi;
        const Index a = S.seg_a[q.seg], b = S.seg_b[q.seg];
        const Real xi = q.xi;
        // The chord's own penalty stiffness (constant along it: the force is
        // the gradient of (1/2) k pen^2, test_asperity_tip.cpp).
        const Real k = S.seg_stiffness[q.seg];
        const Real vrx = (1 - xi) * VX[a] + xi * VX[b] - w.vx, vry = (1 - xi) * VY[a] + xi * VY[b] - w.vy;
        const Real m_eff = (1 - xi) * M[a] + xi * M[b];  // against a rigid (infinitely heavy) wall
        const ContactResponse cr = respond(pen, k, q.nx, q.ny, vrx, vry, m_eff,
                                           model.bodies[C.slot_body[i]].group, w.group, hist[i]);
        r.deep = pen > pass_through_depth * S.seg_size[q.seg];
        r.master = q.seg;
        r.xi = xi;
        set_touching(r, cr, q.nx, q.ny, q.px, q.py, pen, S.seg_size[q.seg]);
      }
      return r;
    });
  }

  // ---- Serial gather in slot order: forces, energies, statistics.
  Real* FX = model.nodes.fx.data();
  Real* FY = model.nodes.fy.data();
  Real stored = 0, fric = 0, damp = 0, work = 0, pen_max = 0, pen_rel_max = 0;
  Index n_active = 0;
  const bool record = I.settings.record_pair_forces;
  I.pairs.clear();
  struct PairEntry { std::int64_t key; Real fn, ft, wx, wy; };
  std::vector<PairEntry> entries;
  const Index nb = model.n_bodies();
  // Pair key a * key_base + b, b = body id or nb + wall id.
  const std::int64_t key_base = static_cast<std::int64_t>(nb) + static_cast<std::int64_t>(model.walls.size()) + 1;
  // Directed (slave body -> master) pairs, unique per slave body, for the count.
  I.stamp.assign(nb + model.walls.size(), -1);
  I.dir_begin.assign(nb + 1, 0);
  I.dir_master.clear();
  Index cur_body = 0;
  auto note_directed = [&](Index slave_body, Index master) {
    while (cur_body < slave_body) I.dir_begin[++cur_body] = static_cast<Index>(I.dir_master.size());
    if (I.stamp[master] != slave_body) { I.stamp[master] = slave_body; I.dir_master.push_back(master); }
  };
  auto note_deep = [&](Index bn, Index ns, const SlotResult& r, const std::string& where) {
    I.deep_now[bn] = 1;
    if (!I.deep_prev[bn]) {
      ++I.stats.pass_through_events;
      char buf[96];
      std::snprintf(buf, sizeof buf, " by %.3e m (%.2f element sizes)", r.penetration, r.penetration_rel);
      I.stats.last_pass_through = "contact call " + std::to_string(I.stats.calls) + ": node " + std::to_string(ns) +
                                  " (body " + std::to_string(model.nodes.body[ns]) + ") " + where + buf;
    }
  };
  std::fill(I.deep_now.begin(), I.deep_now.end(), 0);

  // Slots of both lists are sorted by slave node; merge them so the directed
  // pairs arrive grouped by slave body.
  const SegmentCandidates& SC = I.seg_cand;
  const WallCandidates& WC = I.wall_cand;
  const AsperityCandidates& AC = I.asp_cand;
  Index i = 0, j = 0, q = 0;
  // An asperity slot's forces and pair, in body order with the node slots
  // (the directed-pair count needs slave bodies in increasing order).
  auto asperity_slot = [&](Index k) {
    if (!I.asp_flag[k]) return;
    const SlotResult& r = I.asp_out[k];
    const Index body = AC.slot_body[k], w = AC.slot_wall[k];
    const Index a = S.seg_a[r.master], b = S.seg_b[r.master];
    if (r.deep) {
      const Index bn = static_cast<Index>(std::lower_bound(S.node.begin(), S.node.end(), a) - S.node.begin());
      note_deep(bn, a, r, "has asperity " + std::to_string(AC.slot_asperity[k]) + " of wall " + std::to_string(w) +
                              " (" + model.walls[w].name + ") inside beyond segment " + std::to_string(r.master));
    }
    if (!r.active) return;
    FX[a] += (1 - r.xi) * r.fx; FY[a] += (1 - r.xi) * r.fy;
    FX[b] += r.xi * r.fx; FY[b] += r.xi * r.fy;
    work += (r.fx * model.walls[w].vx + r.fy * model.walls[w].vy) * dt;
    stored += r.stored; fric += r.friction; damp += r.damping;
    pen_max = std::max(pen_max, r.penetration);
    pen_rel_max = std::max(pen_rel_max, r.penetration_rel);
    ++n_active;
    note_directed(body, nb + w);
    if (record)
      entries.push_back({static_cast<std::int64_t>(body) * key_base + nb + w, r.fn, std::abs(r.ft), r.fn * r.px,
                         r.fn * r.py});
  };
  while (i < SC.n_slots() || j < WC.n_slots()) {
    const bool take_seg = j >= WC.n_slots() || (i < SC.n_slots() && SC.slot_node[i] <= WC.slot_node[j]);
    if (q < AC.n_slots()) {
      const Index bn_next = take_seg ? SC.slot_node[i] : WC.slot_node[j];
      const Index body_next = model.nodes.body[S.node[bn_next]];
      while (q < AC.n_slots() && AC.slot_body[q] <= body_next) asperity_slot(q++);
    }
    if (take_seg) {
      if (!I.seg_flag[i]) { ++i; continue; }
      const SlotResult& r = I.seg_out[i];
      const Index bn = SC.slot_node[i];
      const Index ns = S.node[bn];
      if (r.deep)
        note_deep(bn, ns, r, "is inside body " + std::to_string(S.seg_body[r.master]) + " beyond segment " +
                                 std::to_string(r.master) + " (pass-through)");
      if (r.active) {
        // Reaction on the master's four curve nodes with the curve weights
        // (the exact gradient of the gap, smooth_segment.hpp).
        const Index id[4] = {S.seg_a[S.seg_prev[r.master]], S.seg_a[r.master], S.seg_b[r.master],
                             S.seg_b[S.seg_next[r.master]]};
        FX[ns] += r.fx; FY[ns] += r.fy;
        for (int q = 0; q < 4; ++q) { FX[id[q]] -= r.w[q] * r.fx; FY[id[q]] -= r.w[q] * r.fy; }
        stored += r.stored; fric += r.friction; damp += r.damping;
        pen_max = std::max(pen_max, r.penetration);
        pen_rel_max = std::max(pen_rel_max, r.penetration_rel);
        ++n_active;
        const Index ba = model.nodes.body[ns], bb = S.seg_body[r.master];
        note_directed(ba, bb);
        if (record)
          entries.push_back({static_cast<std::int64_t>(std::min(ba, bb)) * key_base + std::max(ba, bb), r.fn,
                             std::abs(r.ft), r.fn * r.px, r.fn * r.py});
      }
      ++i;
    } else {
      if (!I.wall_flag[j]) { ++j; continue; }
      const SlotResult& r = I.wall_out[j];
      const Index bn = WC.slot_node[j];
      const Index ns = S.node[bn];
      const Index w = WC.slot_wall[j];
      if (r.deep) note_deep(bn, ns, r, "is behind wall " + std::to_string(w) + " (" + model.walls[w].name + ")");
      if (r.active) {
        FX[ns] += r.fx; FY[ns] += r.fy;
        // Power of the wall on the grains: F . v_wall (the wall is driven).
        work += (r.fx * model.walls[w].vx + r.fy * model.walls[w].vy) * dt;
        stored += r.stored; fric += r.friction; damp += r.damping;
        pen_max = std::max(pen_max, r.penetration);
        pen_rel_max = std::max(pen_rel_max, r.penetration_rel);
        ++n_active;
        const Index ba = model.nodes.body[ns];
        note_directed(ba, nb + w);
        // Wall pairs sort after all body pairs of the same body: key (a, nb + w).
        if (record)
          entries.push_back({static_cast<std::int64_t>(ba) * key_base + nb + w, r.fn, std::abs(r.ft), r.fn * r.px,
                             r.fn * r.py});
      }
      ++j;
    }
  }
  while (q < AC.n_slots()) asperity_slot(q++);
  while (cur_body < nb) I.dir_begin[++cur_body] = static_cast<Index>(I.dir_master.size());

  // Undirected active pairs: A-B counted once whether A's nodes touch B, B's
  // touch A, or both; body-wall pairs once each.
  Index active_pairs = 0;
  for (Index a = 0; a < nb; ++a)
    for (Index d = I.dir_begin[a]; d < I.dir_begin[a + 1]; ++d) {
      const Index m = I.dir_master[d];
      if (m >= nb || a < m) { ++active_pairs; continue; }
      bool seen = false;  // A > B: counted already if B's list holds A
      for (Index e = I.dir_begin[m]; e < I.dir_begin[m + 1] && !seen; ++e) seen = I.dir_master[e] == a;
      if (!seen) ++active_pairs;
    }

  if (record && !entries.empty()) {
    std::stable_sort(entries.begin(), entries.end(), [](const PairEntry& p, const PairEntry& q) { return p.key < q.key; });
    for (std::size_t e = 0; e < entries.size();) {
      PairResultant pr;
      const std::int64_t key = entries[e].key;
      const Index a = static_cast<Index>(key / key_base), b = static_cast<Index>(key % key_base);
      Real wx = 0, wy = 0, fn = 0, ft = 0;
      std::size_t f = e;
      for (; f < entries.size() && entries[f].key == key; ++f) {
        fn += entries[f].fn; ft += entries[f].ft; wx += entries[f].wx; wy += entries[f].wy;
      }
      pr.body_a = a;
      pr.body_b = b < nb ? b : -(b - nb) - 1;
      pr.fn = fn;
      pr.ft = ft;
      // Force-weighted contact point; an all-zero-force pair (damping
      // clamped) has no meaningful point and is dropped.
      if (!(fn > 0)) { e = f; continue; }
      pr.px = wx / fn;
      pr.py = wy / fn;
      I.pairs.push_back(pr);
      e = f;
    }
  }

  std::swap(I.deep_prev, I.deep_now);
  stored_energy = stored;
  friction_dissipated += fric;
  damping_dissipated += damp;
  wall_work += work;
  I.stats.penetration_now = pen_max;
  I.stats.penetration_rel_now = pen_rel_max;
  I.stats.max_penetration = std::max(I.stats.max_penetration, pen_max);
  I.stats.max_penetration_rel = std::max(I.stats.max_penetration_rel, pen_rel_max);
  I.stats.active_contacts = n_active;
  I.stats.active_pairs = active_pairs;
  I.stats.max_active_pairs = std::max(I.stats.max_active_pairs, active_pairs);
}

Real ContactSystem::stable_step_limit(const Model& model) const {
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
    const Real m = model.nodes.mass[nd];
    if (!(m > 0)) continue;  // masses not assembled yet: no bound from this node
    const Real wc2 = 2 * (1 + smooth_segment_motion_weight) * kscale * S.node_stiffness[bn] / m;
    dt = std::min(dt, 2 / std::sqrt(we[nd] * we[nd] + wc2));
  }
  return dt;
}

const ContactStats& ContactSystem::stats() const { return impl_->stats; }
void ContactSystem::set_record_pair_forces(bool on) { impl_->settings.record_pair_forces = on; }
const std::vector<PairResultant>& ContactSystem::pair_resultants() const { return impl_->pairs; }
Real ContactSystem::skin() const { return impl_->skin; }
Index ContactSystem::n_boundary_segments() const { return impl_->surf.n_segments(); }
Index ContactSystem::n_boundary_nodes() const { return impl_->surf.n_nodes(); }

}  // namespace granfem

// ---- checkpoints (issue 5) ---------------------------------------------------
#include "solver/core/state_blob.hpp"

namespace granfem {
namespace {
constexpr char kContactMagic[9] = "GFCONTC1";
constexpr std::uint32_t kContactVersion = 3;  // 2: smooth-surface padding and rebuild travel; 3: asperity slots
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
  for (const auto* v : {&I.seg_cand.slot_node, &I.seg_cand.slot_body, &I.seg_cand.slot_begin, &I.seg_cand.seg,
                        &I.wall_cand.slot_node, &I.wall_cand.slot_wall, &I.wall_cand.slot_begin,
                        &I.wall_cand.asperity, &I.asp_cand.slot_body, &I.asp_cand.slot_wall,
                        &I.asp_cand.slot_asperity, &I.asp_cand.slot_gid, &I.asp_cand.slot_begin, &I.asp_cand.seg})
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
}

void ContactSystem::restore_state(const std::vector<char>& in) {
  Impl& I = *impl_;
  StateReader r(in, kContactMagic, kContactVersion, "contact state");
  r.expect(I.surf.n_nodes(), "boundary node count");
  r.expect(I.surf.n_segments(), "boundary segment count");
  r.expect(I.skin, "broad-phase skin");
  r.expect(I.n_groups, "contact group count");
  I.built = r.get<std::uint8_t>() != 0;
  r.get_vector(I.seg_cand.slot_node, "segment slots");
  r.get_vector(I.seg_cand.slot_body, "segment slot bodies", I.seg_cand.n_slots());
  r.get_vector(I.seg_cand.slot_begin, "segment slot offsets", I.seg_cand.n_slots() + 1);
  r.get_vector(I.seg_cand.seg, "segment candidates");
  r.get_vector(I.wall_cand.slot_node, "wall slots");
  r.get_vector(I.wall_cand.slot_wall, "wall slot walls", I.wall_cand.n_slots());
  r.get_vector(I.wall_cand.slot_begin, "wall slot offsets", I.wall_cand.n_slots() + 1);
  r.get_vector(I.wall_cand.asperity, "wall candidates");
  r.get_vector(I.asp_cand.slot_body, "asperity slots");
  r.get_vector(I.asp_cand.slot_wall, "asperity slot walls", I.asp_cand.n_slots());
  r.get_vector(I.asp_cand.slot_asperity, "asperity slot asperities", I.asp_cand.n_slots());
  r.get_vector(I.asp_cand.slot_gid, "asperity slot ids", I.asp_cand.n_slots());
  r.get_vector(I.asp_cand.slot_begin, "asperity slot offsets", I.asp_cand.n_slots() + 1);
  r.get_vector(I.asp_cand.seg, "asperity candidates");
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
  r.finish();
  // The candidate slots index into the boundary: refuse any out of range
  // (a corrupt blob must not become an out-of-bounds read in add_forces).
  for (const auto* v : {&I.seg_cand.slot_node, &I.wall_cand.slot_node})
    for (Index n : *v)
      if (n < 0 || n >= I.surf.n_nodes())
        throw Error("contact state: a candidate slot names boundary node " + std::to_string(n) + ", out of range");
  for (const auto* v : {&I.seg_cand.seg, &I.asp_cand.seg})
    for (Index s : *v)
      if (s < 0 || s >= I.surf.n_segments())
        throw Error("contact state: a candidate names segment " + std::to_string(s) + ", out of range");
  for (Index k = 0; k < I.asp_cand.n_slots(); ++k) {
    const Index wl = I.asp_cand.slot_wall[k];
    if (wl < 0 || wl >= static_cast<Index>(I.wall_ux_build.size()) || I.asp_cand.slot_asperity[k] < 0 ||
        I.asp_cand.slot_body[k] < 0 || I.asp_cand.slot_body[k] >= static_cast<Index>(I.surf.body_node_begin.size()))
      throw Error("contact state: asperity slot " + std::to_string(k) + " names a wall, asperity or body out of range");
  }
  for (const auto* v : {&I.seg_cand.slot_begin, &I.wall_cand.slot_begin, &I.asp_cand.slot_begin})
    for (std::size_t k = 1; k < v->size(); ++k)
      if ((*v)[k] < (*v)[k - 1]) throw Error("contact state: candidate offsets out of order (corrupt)");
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
