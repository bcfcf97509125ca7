// How one parallel phase of the step (the element pass, the node passes, the
// ledger's node sums) splits its work over threads, and whether it takes a
// team at all.
//
// The work is cut into pieces of at most `piece_items` consecutive items of
// one index range; the pieces do not depend on the thread count. A phase sums
// its reductions per piece and adds the pieces in piece order (LULESH-style
// fixed-order assembly, docs/CONVENTIONS.md, Deterministic assembly), so every
// result has the same bits at any thread count, and whether or not a given
// step ran the phase on a team. Thread t of a team of T starts with the
// pieces whose first item lies in [t W / T, (t + 1) W / T) of the phase's W
// items (contiguous, balanced to within one piece) and then takes what is
// left of the others' shares (run_pieces).
//
// Whether a call takes a team is decided per call (solver/core/team_chooser.hpp):
// never below a floor of work, above it by what each way costs on this
// machine now; with a single thread, or one piece, no OpenMP construct is
// entered at all (a region whose `if` clause is false still wakes the team
// in libgomp).
#pragma once
#include <omp.h>

#include <atomic>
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

  // A thread's share of a team's call (run_pieces): pieces [next, end) left.
  struct alignas(64) Cursor {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  // Sets the T cursors to the T threads' shares (before the team starts).
  void reset_cursors(int T) const;
  Cursor& cursor(int t) const { return cursors_[static_cast<std::size_t>(t)]; }

 private:
  std::vector<WorkPiece> pieces_;
  std::vector<Index> start_{0};  // items before piece p, p = 0 .. n_pieces()
  mutable std::vector<Cursor> cursors_;
};

// Runs body(p) for every piece p of w: on a team of T threads when T > 1,
// else in piece order on the calling thread. body must write only to piece
// p's own outputs. On a team each thread first takes the pieces of its own
// contiguous share (first_piece: the same data as last step, warm in its
// cache), then helps the others through their shares' cursors, so a thread
// that is slower this call (a colder cache, a preempted core) holds the
// barrier up by at most one piece. Every piece runs exactly once, whoever
// takes it: the outputs do not depend on who.
template <class Body>
void run_pieces(const PhaseWork& w, int T, Body&& body) {
  if (T > 1 && w.n_pieces() > 1) {
    w.reset_cursors(T);
#pragma omp parallel num_threads(T)
    {
      // Every one of the T shares, also when the runtime gave fewer threads.
      const int t = omp_get_thread_num();
      for (int k = 0; k < T; ++k)
        for (PhaseWork::Cursor& c = w.cursor((t + k) % T);;) {
          const std::size_t p = c.next.fetch_add(1, std::memory_order_relaxed);
          if (p >= c.end) break;
          body(p);
        }
    }
  } else {
    for (std::size_t p = 0; p < w.n_pieces(); ++p) body(p);
  }
}

}  // namespace granfem
