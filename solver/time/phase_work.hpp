// How one parallel phase of the step (the element pass, the node passes, the
// ledger's node sums) splits its work over threads, and whether it takes a
// team at all.
//
// The work is cut into pieces of at most `piece_items` consecutive items of
// one index range; the pieces do not depend on the thread count. A phase sums
// its reductions per piece and adds the pieces in piece order (LULESH-style
// fixed-order assembly, docs/CONVENTIONS.md, Deterministic assembly), so every
// result has the same bits at any thread count, and whether or not a given
// step ran the phase on a team. Thread t of a team of T takes the pieces whose
// first item lies in [t W / T, (t + 1) W / T) of the phase's W items
// (contiguous, balanced to within one piece).
//
// Whether a call takes a team is decided per call (solver/core/team_chooser.hpp):
// never below a floor of work, above it by what each way costs on this
// machine now; with a single thread, or one piece, no OpenMP construct is
// entered at all (a region whose `if` clause is false still wakes the team
// in libgomp).
#pragma once
#include <omp.h>

#include <cstddef>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

// Piece sizes [items]: large enough that a kernel call's set-up and its
// AVX-512 tail (up to 7 elements one at a time) are small beside it, small
// enough that a dense cell's active range splits evenly over a few threads.
constexpr Index kElementPiece = 256;
constexpr Index kNodePiece = 512;

// The floors below which a phase never takes a team [active elements,
// active nodes in the step]: on an idle machine a two-thread team costs ~3 us
// per region (bench/results/kernel.md: at 1,024 quad4_1pt elements the
// two-thread step, two regions, takes 12 us against 6 us at one thread),
// and half of 2,048 elements' work (5.5 ns each) is about that.
constexpr Index kTeamElements = 2048;
constexpr Index kTeamNodes = 2048;

// One piece: items [begin, end) of group `group` (the element block for the
// element pass, 0 for node passes).
struct WorkPiece {
  Index group;
  Index begin, end;
};

class PhaseWork {
 public:
  void clear();
  // Appends the range [begin, end) of group g, cut into pieces of at most
  // piece_items (> 0) items.
  void add_range(Index group, Index begin, Index end, Index piece_items);
  std::size_t n_pieces() const { return pieces_.size(); }
  Index n_items() const { return start_.back(); }
  const WorkPiece& piece(std::size_t p) const { return pieces_[p]; }
  // The first piece of thread t (0 <= t <= T; t = T gives n_pieces()).
  std::size_t first_piece(int t, int T) const;

 private:
  std::vector<WorkPiece> pieces_;
  std::vector<Index> start_{0};  // items before piece p, p = 0 .. n_pieces()
};

// Runs body(p) for every piece p of w: on a team of T threads when T > 1
// (each thread its contiguous share, first_piece), else in piece order on the
// calling thread. body must write only to piece p's own outputs.
template <class Body>
void run_pieces(const PhaseWork& w, int T, Body&& body) {
  if (T > 1 && w.n_pieces() > 1) {
#pragma omp parallel num_threads(T)
    {
      const int n = omp_get_num_threads(), t = omp_get_thread_num();
      for (std::size_t p = w.first_piece(t, n), e = w.first_piece(t + 1, n); p < e; ++p) body(p);
    }
  } else {
    for (std::size_t p = 0; p < w.n_pieces(); ++p) body(p);
  }
}

}  // namespace granfem
