// Node -> corner CSR (see node_corner_map.hpp): counting sort by node.
#include "solver/model/node_corner_map.hpp"

#include <algorithm>
#include <cstddef>

namespace granfem {

NodeCornerMap build_node_corner_map(Index n_nodes, const std::vector<const std::vector<Index>*>& conn,
                                    const std::vector<Index>& corner_base) {
  NodeCornerMap m;
  m.offset.assign(static_cast<std::size_t>(n_nodes) + 1, 0);
  for (const auto* c : conn)
    for (Index node : *c) ++m.offset[node + 1];
  for (Index i = 0; i < n_nodes; ++i) m.offset[i + 1] += m.offset[i];
  m.corner.resize(m.offset[n_nodes]);
  std::vector<Index> fill(m.offset.begin(), m.offset.end() - 1);
  for (std::size_t b = 0; b < conn.size(); ++b) {
    const auto& c = *conn[b];
    for (std::size_t k = 0; k < c.size(); ++k) m.corner[fill[c[k]]++] = corner_base[b] + static_cast<Index>(k);
  }
  m.zero_slot = m.offset[n_nodes];
  Index width = 0;
  for (Index i = 0; i < n_nodes; ++i) width = std::max(width, m.offset[i + 1] - m.offset[i]);
  m.padded_width = width <= NodeCornerMap::kPaddedWidth       ? NodeCornerMap::kPaddedWidth
                   : width <= NodeCornerMap::kWidePaddedWidth ? NodeCornerMap::kWidePaddedWidth
                                                              : 0;
  if (m.padded_width > 0) {
    const std::size_t nn = static_cast<std::size_t>(n_nodes);
    m.padded.assign(static_cast<std::size_t>(m.padded_width) * nn, m.zero_slot);
    for (Index i = 0; i < n_nodes; ++i)
      for (Index k = m.offset[i]; k < m.offset[i + 1]; ++k)
        m.padded[static_cast<std::size_t>(k - m.offset[i]) * nn + i] = m.corner[k];
  }
  return m;
}

}  // namespace granfem
