// PhaseWork: a phase's pieces and their split over a team (phase_work.hpp).
#include "solver/time/phase_work.hpp"

#include <algorithm>

namespace granfem {

void PhaseWork::clear() {
  pieces_.clear();
  start_.assign(1, 0);
}

void PhaseWork::add_range(Index group, Index begin, Index end, Index piece_items) {
  for (Index b = begin; b < end; b += piece_items) {
    const Index e = std::min(end, b + piece_items);
    pieces_.push_back({group, b, e});
    start_.push_back(start_.back() + (e - b));
  }
}

std::size_t PhaseWork::first_piece(int t, int T) const {
  if (t >= T) return pieces_.size();
  // The first piece whose first item s has s T >= t W (64-bit: W T may pass 2^31).
  const long long target = static_cast<long long>(n_items()) * t;
  const auto it = std::lower_bound(start_.begin(), start_.end() - 1, target,
                                   [T](Index s, long long v) { return static_cast<long long>(s) * T < v; });
  return static_cast<std::size_t>(it - start_.begin());
}

void PhaseWork::reset_cursors(int T) const {
  if (cursors_.size() < static_cast<std::size_t>(T)) cursors_ = std::vector<Cursor>(static_cast<std::size_t>(T));
  std::size_t begin = 0;  // first_piece(0, T)
  for (int t = 0; t < T; ++t) {
    const std::size_t end = first_piece(t + 1, T);
    cursors_[t].next.store(begin, std::memory_order_relaxed);
    cursors_[t].end = end;
    begin = end;
  }
}

}  // namespace granfem
