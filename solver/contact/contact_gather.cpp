// The serial gather of one step's slot results (contact_slot.hpp), in slot
// order: forces onto the nodes, energies, the per-wall resultants, penetration statistics, pass-through
// reports, the count of touching body pairs and the per-pair resultants. The
// order is fixed by the slot lists alone, so the sums have the same bits at any
// thread count of the slot loops.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "solver/contact/contact_system_impl.hpp"

namespace granfem {
namespace {

// One touching slot's share of a body pair's resultant; key a * key_base + b,
// b = body id or n_bodies + wall id.
struct PairEntry {
  std::int64_t key;
  Real fn, ft, wx, wy;
};

}  // namespace

// The gather's running sums and bookkeeping over one pass through the slots.
struct ContactSystem::Impl::Gather {
  Impl& I;
  Model& model;
  Real dt;
  Real* FX;
  Real* FY;
  Index nb;               // bodies
  std::int64_t key_base;  // pair key a * key_base + b
  bool record;            // per-pair resultants wanted
  Real stored = 0, fric = 0, damp = 0, work = 0, pen_max = 0, pen_rel_max = 0;
  Index n_active = 0;
  Index cur_body = 0;  // directed pairs noted up to this slave body
  std::vector<PairEntry> entries;

  // Directed (slave body -> master) pairs, unique per slave body, for the
  // pair count; slave bodies arrive in increasing order.
  void note_directed(Index slave_body, Index master) {
    while (cur_body < slave_body) I.dir_begin[++cur_body] = static_cast<Index>(I.dir_master.size());
    if (I.stamp[master] != slave_body) {
      I.stamp[master] = slave_body;
      I.dir_master.push_back(master);
    }
  }
  // A node beyond the pass-through depth: reported when it first gets there.
  void note_deep(Index bn, Index ns, const SlotResult& r, const std::string& where) {
    I.deep_now[bn] = 1;
    if (I.deep_prev[bn]) return;
    ++I.stats.pass_through_events;
    char buf[96];
    std::snprintf(buf, sizeof buf, " by %.3e m (%.2f element sizes)", r.penetration, r.penetration_rel);
    I.stats.last_pass_through = "contact call " + std::to_string(I.stats.calls) + ": node " + std::to_string(ns) +
                                " (body " + std::to_string(model.nodes.body[ns]) + ") " + where + buf;
  }
  // What every touching slot adds alike: energies, penetration, the pair.
  void add_touching(const SlotResult& r, Index slave_body, Index master, std::int64_t key) {
    stored += r.stored;
    fric += r.friction;
    damp += r.damping;
    pen_max = std::max(pen_max, r.penetration);
    pen_rel_max = std::max(pen_rel_max, r.penetration_rel);
    ++n_active;
    note_directed(slave_body, master);
    if (record) entries.push_back({key, r.fn, std::abs(r.ft), r.fn * r.px, r.fn * r.py});
  }
  // An open slot that let its elastic slip go: only its energy (contact_slot.hpp, run_slots).
  void add_released(const SlotResult& r) { fric += r.friction; }
  // The body dashpot's force against a wall: its power on the wall's motion.
  void keep_wall_power(const SlotResult& r, Index w) {
    I.dashpot.wall_power += r.fd * (r.nx * model.walls[w].vx + r.ny * model.walls[w].vy);
  }
  // Power of a driven wall on the grains: F . v_wall; and the wall's resultant.
  void add_wall_work(const SlotResult& r, Index w) {
    work += (r.fx * model.walls[w].vx + r.fy * model.walls[w].vy) * dt;
    I.wall_forces[w].fx += r.fx;
    I.wall_forces[w].fy += r.fy;
  }

  void segment(Index i) {
    if (!I.seg_flag[i]) return;
    const BoundarySurface& S = I.surf;
    const SlotResult& r = I.seg_out[i];
    const Index bn = I.seg_cand.slot_node[i];
    const Index ns = S.node[bn];
    if (r.deep)
      note_deep(bn, ns, r,
                "is inside body " + std::to_string(S.seg_body[r.master]) + " beyond segment " +
                    std::to_string(r.master) + " (pass-through)");
    if (!r.active) return add_released(r);
    // Reaction on the master's four curve nodes with the curve weights (the
    // exact gradient of the gap, smooth_segment.hpp).
    const Index id[4] = {S.seg_a[S.seg_prev[r.master]], S.seg_a[r.master], S.seg_b[r.master],
                         S.seg_b[S.seg_next[r.master]]};
    FX[ns] += r.fx;
    FY[ns] += r.fy;
    for (int q = 0; q < 4; ++q) {
      FX[id[q]] -= r.w[q] * r.fx;
      FY[id[q]] -= r.w[q] * r.fy;
    }
    if (r.fd != 0) {  // the body dashpot's force, distributed as the contact force is
      const Real gx = r.fd * r.nx, gy = r.fd * r.ny;
      I.dashpot.keep(ns, gx, gy);
      for (int q = 0; q < 4; ++q) I.dashpot.keep(id[q], -r.w[q] * gx, -r.w[q] * gy);
    }
    const Index ba = model.nodes.body[ns], bb = S.seg_body[r.master];
    add_touching(r, ba, bb, static_cast<std::int64_t>(std::min(ba, bb)) * key_base + std::max(ba, bb));
  }

  void wall(Index j) {
    if (!I.wall_flag[j]) return;
    const SlotResult& r = I.wall_out[j];
    const Index bn = I.wall_cand.slot_node[j];
    const Index ns = I.surf.node[bn];
    const Index w = I.wall_cand.slot_wall[j];
    if (r.deep) note_deep(bn, ns, r, "is behind wall " + std::to_string(w) + " (" + model.walls[w].name + ")");
    if (!r.active) return add_released(r);
    FX[ns] += r.fx;
    FY[ns] += r.fy;
    if (r.fd != 0) {
      I.dashpot.keep(ns, r.fd * r.nx, r.fd * r.ny);
      keep_wall_power(r, w);
    }
    add_wall_work(r, w);
    // Wall pairs sort after all body pairs of the same body: key (a, nb + w).
    const Index ba = model.nodes.body[ns];
    add_touching(r, ba, nb + w, static_cast<std::int64_t>(ba) * key_base + nb + w);
  }

  void asperity(Index k) {
    if (!I.asp_flag[k]) return;
    const BoundarySurface& S = I.surf;
    const CandidateSlots& AC = I.asp_cand;
    const SlotResult& r = I.asp_out[k];
    const Index body = AC.slot_body[k], w = AC.slot_wall[k];
    if (!r.active && !r.deep) return add_released(r);
    const Index a = S.seg_a[r.master], b = S.seg_b[r.master];
    if (r.deep) {
      const Index bn = static_cast<Index>(std::lower_bound(S.node.begin(), S.node.end(), a) - S.node.begin());
      note_deep(bn, a, r,
                "has asperity " + std::to_string(AC.slot_asperity[k]) + " of wall " + std::to_string(w) + " (" +
                    model.walls[w].name + ") inside beyond segment " + std::to_string(r.master));
    }
    if (!r.active) return add_released(r);
    FX[a] += (1 - r.xi) * r.fx;
    FY[a] += (1 - r.xi) * r.fy;
    FX[b] += r.xi * r.fx;
    FY[b] += r.xi * r.fy;
    if (r.fd != 0) {
      I.dashpot.keep(a, (1 - r.xi) * r.fd * r.nx, (1 - r.xi) * r.fd * r.ny);
      I.dashpot.keep(b, r.xi * r.fd * r.nx, r.xi * r.fd * r.ny);
      keep_wall_power(r, w);
    }
    add_wall_work(r, w);
    add_touching(r, body, nb + w, static_cast<std::int64_t>(body) * key_base + nb + w);
  }

  // Every slot in order. The node slots of both lists are sorted by slave
  // node: merged, so the directed pairs arrive grouped by slave body; an
  // asperity slot comes in body order with them (the directed-pair count
  // needs slave bodies in increasing order).
  void all_slots() {
    const CandidateSlots& SC = I.seg_cand;
    const CandidateSlots& WC = I.wall_cand;
    const CandidateSlots& AC = I.asp_cand;
    Index i = 0, j = 0, q = 0;
    while (i < SC.n_slots() || j < WC.n_slots()) {
      const bool take_seg = j >= WC.n_slots() || (i < SC.n_slots() && SC.slot_node[i] <= WC.slot_node[j]);
      if (q < AC.n_slots()) {
        const Index bn_next = take_seg ? SC.slot_node[i] : WC.slot_node[j];
        const Index body_next = model.nodes.body[I.surf.node[bn_next]];
        while (q < AC.n_slots() && AC.slot_body[q] <= body_next) asperity(q++);
      }
      if (take_seg)
        segment(i++);
      else
        wall(j++);
    }
    while (q < AC.n_slots()) asperity(q++);
    while (cur_body < nb) I.dir_begin[++cur_body] = static_cast<Index>(I.dir_master.size());
  }
};

namespace {

// Per body pair: the summed normal and tangential forces and the
// force-weighted contact point, from the entries sorted by key.
void sum_pair_resultants(std::vector<PairEntry>& entries, std::int64_t key_base, Index nb,
                         std::vector<PairResultant>& pairs) {
  std::stable_sort(entries.begin(), entries.end(),
                   [](const PairEntry& p, const PairEntry& q) { return p.key < q.key; });
  for (std::size_t e = 0; e < entries.size();) {
    PairResultant pr;
    const std::int64_t key = entries[e].key;
    const Index a = static_cast<Index>(key / key_base), b = static_cast<Index>(key % key_base);
    Real wx = 0, wy = 0, fn = 0, ft = 0;
    std::size_t f = e;
    for (; f < entries.size() && entries[f].key == key; ++f) {
      fn += entries[f].fn;
      ft += entries[f].ft;
      wx += entries[f].wx;
      wy += entries[f].wy;
    }
    pr.body_a = a;
    pr.body_b = b < nb ? b : -(b - nb) - 1;
    pr.fn = fn;
    pr.ft = ft;
    // Force-weighted contact point; an all-zero-force pair (damping clamped)
    // has no meaningful point and is dropped.
    if (!(fn > 0)) {
      e = f;
      continue;
    }
    pr.px = wx / fn;
    pr.py = wy / fn;
    pairs.push_back(pr);
    e = f;
  }
}

}  // namespace

// Undirected active pairs: A-B counted once whether A's nodes touch B, B's
// touch A, or both; body-wall pairs once each.
Index ContactSystem::Impl::count_active_pairs(Index nb) const {
  Index active_pairs = 0;
  for (Index a = 0; a < nb; ++a)
    for (Index d = dir_begin[a]; d < dir_begin[a + 1]; ++d) {
      const Index m = dir_master[d];
      if (m >= nb || a < m) {
        ++active_pairs;
        continue;
      }
      bool seen = false;  // A > B: counted already if B's list holds A
      for (Index e = dir_begin[m]; e < dir_begin[m + 1] && !seen; ++e) seen = dir_master[e] == a;
      if (!seen) ++active_pairs;
    }
  return active_pairs;
}

void ContactSystem::Impl::gather(Model& model, Real dt, Real& stored_energy, Real& friction_dissipated,
                                 Real& damping_dissipated, Real& wall_work) {
  const Index nb = model.n_bodies();
  const std::int64_t key_base = static_cast<std::int64_t>(nb) + static_cast<std::int64_t>(model.walls.size()) + 1;
  Gather g{*this,
           model,
           dt,
           model.nodes.fx.data(),
           model.nodes.fy.data(),
           nb,
           key_base,
           settings.record_pair_forces,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           {}};
  pairs.clear();
  wall_forces.assign(model.walls.size(), WallResultant{});
  stamp.assign(nb + model.walls.size(), -1);
  dir_begin.assign(nb + 1, 0);
  dir_master.clear();
  std::fill(deep_now.begin(), deep_now.end(), 0);
  g.all_slots();
  const Index active_pairs = count_active_pairs(nb);
  if (g.record && !g.entries.empty()) sum_pair_resultants(g.entries, key_base, nb, pairs);

  std::swap(deep_prev, deep_now);
  stored_energy = g.stored;
  friction_dissipated += g.fric;
  damping_dissipated += g.damp;
  wall_work += g.work;
  stats.penetration_now = g.pen_max;
  stats.penetration_rel_now = g.pen_rel_max;
  stats.max_penetration = std::max(stats.max_penetration, g.pen_max);
  stats.max_penetration_rel = std::max(stats.max_penetration_rel, g.pen_rel_max);
  stats.active_contacts = g.n_active;
  stats.active_pairs = active_pairs;
  stats.max_active_pairs = std::max(stats.max_active_pairs, active_pairs);
}

}  // namespace granfem
