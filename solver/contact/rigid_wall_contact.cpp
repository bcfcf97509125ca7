// Candidate lists for node-to-rigid-wall contact (see rigid_wall_contact.hpp).
#include "solver/contact/rigid_wall_contact.hpp"

#include <algorithm>
#include <numeric>

namespace granfem {

void build_wall_candidates(const Model& model, const BoundarySurface& surf, Real skin, WallCandidates& out,
                           Real asperity_reach) {
  if (!(asperity_reach > 0)) asperity_reach = skin;
  out.clear();
  const Index nw = static_cast<Index>(model.walls.size());
  if (nw == 0) return;
  const Real period = model.x_max - model.x_min;
  // Per wall: asperity ids sorted by position along the tangent, for a
  // window search per node.
  std::vector<std::vector<Index>> sorted(nw);
  for (Index w = 0; w < nw; ++w) {
    const auto& s = model.walls[w].asperity_s;
    sorted[w].resize(s.size());
    std::iota(sorted[w].begin(), sorted[w].end(), 0);
    std::sort(sorted[w].begin(), sorted[w].end(), [&](Index a, Index b) { return s[a] < s[b]; });
  }
  std::vector<Index> found;
  for (Index bn = 0; bn < surf.n_nodes(); ++bn) {
    const Index nd = surf.node[bn];
    const Real xs = model.nodes.x[nd], ys = model.nodes.y[nd];
    for (Index w = 0; w < nw; ++w) {
      const RigidWall& wall = model.walls[w];
      const Real tx = -wall.ny, ty = wall.nx;
      const Real rx = xs - (wall.px + wall.ux), ry = ys - (wall.py + wall.uy);
      const Real h = rx * wall.nx + ry * wall.ny;
      const Real r = wall.asperity_radius;
      const bool has_asp = r > 0 && !wall.asperity_s.empty();
      if (h > (has_asp ? std::max(skin, asperity_reach + r) : skin)) continue;  // out of reach of line and tops
      found.clear();
      if (has_asp) {
        const bool wraps = wall_wraps(model, wall);
        const auto& srt = sorted[w];
        const auto& S = wall.asperity_s;
        Real s = rx * tx + ry * ty;
        if (wraps) {  // bring s into [s_min, s_min + period) so images -1, 0, +1 cover the window
          const Real s_min = S[srt.front()];
          s -= period * std::floor((s - s_min) / period);
        }
        const Real reach = r + asperity_reach;
        for (int k = wraps ? -1 : 0; k <= (wraps ? 1 : 0); ++k) {
          const Real lo = s + k * period - reach, hi = s + k * period + reach;
          auto it = std::lower_bound(srt.begin(), srt.end(), lo, [&](Index a, Real v) { return S[a] < v; });
          for (; it != srt.end() && S[*it] <= hi; ++it) {
            const Index a = *it;
            Real nx, ny;
            if (asperity_distance(wall, wraps, period, h, rx * tx + ry * ty, a, nx, ny) <= asperity_reach)
              found.push_back(a);
          }
        }
        std::sort(found.begin(), found.end());
        found.erase(std::unique(found.begin(), found.end()), found.end());
      }
      if (h > skin && found.empty()) continue;
      out.slot_node.push_back(bn);
      out.slot_wall.push_back(w);
      out.item.insert(out.item.end(), found.begin(), found.end());
      out.slot_begin.push_back(static_cast<Index>(out.item.size()));
    }
  }
}

void build_asperity_candidates(const Model& model, const BoundarySurface& surf, const WallCandidates& nodes,
                               AsperityCandidates& out) {
  out.clear();
  const Index nw = static_cast<Index>(model.walls.size());
  std::vector<Index> gid0(nw + 1, 0);  // first global asperity id of each wall
  for (Index w = 0; w < nw; ++w) gid0[w + 1] = gid0[w] + static_cast<Index>(model.walls[w].asperity_s.size());
  const std::vector<Index>& seg_in = surf.node_seg_in;  // per boundary node (boundary_extraction.hpp)
  const std::vector<Index>& seg_out = surf.node_seg_out;
  // (body, gid, segment) triples, then grouped.
  struct Entry {
    Index body, gid, seg;
  };
  std::vector<Entry> e;
  for (Index i = 0; i < nodes.n_slots(); ++i) {
    const Index bn = nodes.slot_node[i];
    const Index body = model.nodes.body[surf.node[bn]];
    const Index w = nodes.slot_wall[i];
    for (Index c = nodes.slot_begin[i]; c < nodes.slot_begin[i + 1]; ++c) {
      const Index g = gid0[w] + nodes.item[c];
      for (const Index sg : {seg_in[bn], seg_out[bn]})
        if (sg >= 0) e.push_back({body, g, sg});
    }
  }
  std::sort(e.begin(), e.end(), [](const Entry& p, const Entry& q) {
    return p.body != q.body ? p.body < q.body : p.gid != q.gid ? p.gid < q.gid : p.seg < q.seg;
  });
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (k > 0 && e[k].body == e[k - 1].body && e[k].gid == e[k - 1].gid) {
      if (e[k].seg != e[k - 1].seg) out.item.push_back(e[k].seg);
      continue;
    }
    if (k > 0) out.slot_begin.push_back(static_cast<Index>(out.item.size()));
    const Index w = static_cast<Index>(std::upper_bound(gid0.begin(), gid0.end(), e[k].gid) - gid0.begin()) - 1;
    out.slot_body.push_back(e[k].body);
    out.slot_wall.push_back(w);
    out.slot_asperity.push_back(e[k].gid - gid0[w]);
    out.slot_gid.push_back(e[k].gid);
    out.item.push_back(e[k].seg);
  }
  if (!e.empty()) out.slot_begin.push_back(static_cast<Index>(out.item.size()));
}

}  // namespace granfem
