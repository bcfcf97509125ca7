// The contact system's active set (ContactSystem::set_active_bodies):
// quiescent grains sleep, and only the active bodies' slots are walked.
//
// A rebuild builds the candidate lists of every body (the *_full lists) and
// takes the active bodies' slots from them. A change of the active set (a
// grain falls asleep or wakes) only takes them again, with the friction
// histories carried by slot key, instead of a rebuild: in a dense cell whose
// grains sleep and wake every few hundred steps that was a rebuild each time.
// The lists stay complete for a woken grain by the Verlet argument of the
// broad phase (broad_phase_grid.hpp), which holds for the positions a list
// was built from, whatever they were: needs_rebuild() measures every active
// node's travel from its build position, the woken grain's included, and
// rebuilds when any has gone farther than the rebuild travel. A sleeping grain
// has no contact (it sleeps only when clear of every other body and wall), so
// leaving its slots out drops no force and no friction history.
#include <utility>

#include "solver/contact/contact_system_impl.hpp"

namespace granfem {

namespace {

// The slots i of list `in` with keep(i), in order, every column carried.
template <class Keep>
CandidateSlots kept_slots(const CandidateSlots& in, Keep keep) {
  CandidateSlots f;
  f.clear();
  const std::pair<const std::vector<Index>*, std::vector<Index>*> columns[] = {{&in.slot_node, &f.slot_node},
                                                                               {&in.slot_body, &f.slot_body},
                                                                               {&in.slot_wall, &f.slot_wall},
                                                                               {&in.slot_asperity, &f.slot_asperity},
                                                                               {&in.slot_gid, &f.slot_gid}};
  for (Index i = 0; i < in.n_slots(); ++i) {
    if (!keep(i)) continue;
    for (const auto& [from, to] : columns)
      if (!from->empty()) to->push_back((*from)[i]);
    for (Index c = in.slot_begin[i]; c < in.slot_begin[i + 1]; ++c) f.item.push_back(in.item[c]);
    f.slot_begin.push_back(static_cast<Index>(f.item.size()));
  }
  return f;
}

// new_hist[j] = the history of the old slot with the same key, else empty.
// Both lists are sorted by key, so the map is one merge pass.
void carry(const std::vector<Index>& old_key, const std::vector<Index>& old_key2,
           const std::vector<SlipHistory>& old_hist, const std::vector<Index>& new_key,
           const std::vector<Index>& new_key2, std::vector<SlipHistory>& new_hist) {
  new_hist.assign(new_key.size(), SlipHistory{});
  std::size_t i = 0, j = 0;
  while (i < old_key.size() && j < new_key.size() && i < old_hist.size()) {
    const auto ko = std::make_pair(old_key[i], old_key2[i]);
    const auto kn = std::make_pair(new_key[j], new_key2[j]);
    if (ko == kn)
      new_hist[j++] = old_hist[i++];
    else if (ko < kn)
      ++i;  // that contact is gone (separated beyond the skin, or its grain asleep)
    else
      ++j;  // a new candidate: no history
  }
}

}  // namespace

void ContactSystem::Impl::keep_old_lists() {
  std::swap(seg_cand, seg_cand_old);
  std::swap(wall_cand, wall_cand_old);
  std::swap(seg_hist, seg_hist_old);
  std::swap(wall_hist, wall_hist_old);
  std::swap(asp_cand, asp_cand_old);
  std::swap(asp_hist, asp_hist_old);
}

void ContactSystem::Impl::adopt_lists() {
  carry(seg_cand_old.slot_node, seg_cand_old.slot_body, seg_hist_old, seg_cand.slot_node, seg_cand.slot_body, seg_hist);
  carry(wall_cand_old.slot_node, wall_cand_old.slot_wall, wall_hist_old, wall_cand.slot_node, wall_cand.slot_wall,
        wall_hist);
  carry(asp_cand_old.slot_body, asp_cand_old.slot_gid, asp_hist_old, asp_cand.slot_body, asp_cand.slot_gid, asp_hist);
  seg_out.resize(seg_cand.n_slots());
  wall_out.resize(wall_cand.n_slots());
  seg_flag.resize(seg_cand.n_slots());
  wall_flag.resize(wall_cand.n_slots());
  asp_out.resize(asp_cand.n_slots());
  asp_flag.resize(asp_cand.n_slots());
  stats.candidate_pairs =
      static_cast<Index>(seg_cand.item.size()) + wall_cand.n_slots() + static_cast<Index>(asp_cand.item.size());
}

// The active bodies' slots of the full lists: a segment slot needs its slave
// node's body and its master body active, a wall or asperity slot its grain.
void ContactSystem::Impl::filter_inactive(const Model& model) {
  const std::vector<std::uint8_t>& on = *active;
  auto node_on = [&](Index bn) { return on[model.nodes.body[surf.node[bn]]] != 0; };
  seg_cand = kept_slots(seg_full, [&](Index i) { return node_on(seg_full.slot_node[i]) && on[seg_full.slot_body[i]]; });
  wall_cand = kept_slots(wall_full, [&](Index i) { return node_on(wall_full.slot_node[i]); });
  asp_cand = kept_slots(asp_full, [&](Index i) { return on[asp_full.slot_body[i]] != 0; });
}

void ContactSystem::Impl::apply_active_set(const Model& model) {
  keep_old_lists();
  filter_inactive(model);
  adopt_lists();
  ++stats.active_set_updates;
}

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
  // With full lists of every body the next add_forces filters them for the
  // new set; otherwise (no lists yet, or built without an active set) it rebuilds.
  if (I.built && I.full_valid && mask)
    I.active_set_changed = true;
  else
    I.built = false;
}

}  // namespace granfem
