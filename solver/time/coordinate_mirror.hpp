// The coordinate mirror: the (x, y) pairs of every node [m], interleaved, a
// second copy of the positions. The fused node pass writes it
// (gather_and_update, central_difference.hpp) and the quad4_1pt AVX-512
// element kernel reads it, one 16-byte load per corner instead of two
// gathers. In use only where it pays: the CPU has the AVX-512 loops, some
// block is quad4_1pt and the padded corner map exists.
//
// It holds the positions only at the start of the step after a fused pass
// (step()). The steps that write positions otherwise (ledger and damped steps,
// jumps, wakes, restores, invalidate_forces) leave it stale, and the element
// pass reads the separate arrays; the node pass checks the pairs it finds
// against the positions it starts from, so a change made behind the solver's
// back stops the run instead of going unseen.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "solver/core/simd_avx512.hpp"
#include "solver/core/types.hpp"
#include "solver/elements/element_reference.hpp"
#include "solver/model/node_corner_map.hpp"

namespace granfem {

class CoordinateMirror {
 public:
  // In use when wanted (SolverSettings::coordinate_mirror) and it pays (above).
  void init(bool wanted, const NodeCornerMap& map, const std::vector<ElementReference>& refs, Index n_nodes) {
    use_ = wanted && cpu_has_avx512_loops() && !map.padded.empty() &&
           std::any_of(refs.begin(), refs.end(),
                       [](const ElementReference& r) { return r.kind == ElementKind::quad4_1pt; });
    if (use_) xy_.assign(2 * static_cast<std::size_t>(n_nodes), 0.0);
  }
  bool in_use() const { return use_; }
  // Whether the pairs hold the positions of every active node at the start of step n.
  bool holds(Step n) const { return step_ == n; }
  void written_for(Step n) { step_ = n; }
  void invalidate() { step_ = -1; }
  Real* pairs() { return xy_.data(); }
  const Real* pairs() const { return xy_.data(); }
  void set_x(Index i, Real x) { xy_[2 * static_cast<std::size_t>(i)] = x; }
  void set_y(Index i, Real y) { xy_[2 * static_cast<std::size_t>(i) + 1] = y; }
  // Element passes that read it (a diagnostic; since construction or restore).
  void note_read() { ++reads_; }
  Step reads() const { return reads_; }

 private:
  std::vector<Real> xy_;
  bool use_ = false;
  Step step_ = -1;
  Step reads_ = 0;
};

}  // namespace granfem
