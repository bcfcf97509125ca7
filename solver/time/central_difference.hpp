// The node loops of the explicit step: the fixed-order gather of the element
// corner forces and the damped central-difference update of Kabir & Lovell
// (2008) eq. (1)-(4) with lumped mass M and mass-proportional damping C = alpha M:
//   M (v^{n+1/2} - v^{n-1/2}) / dt = f^n - alpha M (v^{n+1/2} + v^{n-1/2}) / 2
//   =>  v^{n+1/2} = c_old v^{n-1/2} + c_force f^n / m,
//       c_old = (1 - alpha dt/2) / (1 + alpha dt/2),  c_force = dt / (1 + alpha dt/2)
//   x^{n+1} = x^n + dt v^{n+1/2}
#pragma once
#include "solver/core/types.hpp"
#include "solver/model/node_corner_map.hpp"

namespace granfem {

struct CentralDifferenceCoefficients {
  Real dt = 0;       // [s]
  Real c_old = 1;    // [-]
  Real c_force = 0;  // [s]
};
CentralDifferenceCoefficients central_difference_coefficients(Real dt, Real alpha);

// Nodes [begin, end): f_i (+)= sum of the node's corner forces in map order.
// [in] map, cf: corner forces as (fx, fy) pairs, slot s at cf[2 s], cf[2 s + 1]
// [N] (so that the AVX-512 node pass loads a corner with one 16-byte load);
// [in,out] fx, fy [N] (overwritten unless accumulate).
void gather_corner_forces(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate, Real* fx,
                          Real* fy);

// The node arrays of one pass, structure of arrays, node i at index i [N].
// fx, fy: the forces the update divides by the mass (the fused pass writes the
// gathered sums there); mass: read by the damped update only; xy: the
// coordinate mirror, (x, y) pairs at xy[2 i], xy[2 i + 1] (optional, fused
// pass only).
// The arrays do not overlap. The fields are __restrict and the passes take the
// struct by value: GCC then knows the arrays apart and vectorises the loops
// (it gives up on run-time alias checks beyond ten pairs, and it ignores
// __restrict fields reached through a reference).
struct NodeArrays {
  Real* __restrict fx = nullptr;              // [N]
  Real* __restrict fy = nullptr;              // [N]
  const Real* __restrict mass = nullptr;      // [kg]
  const Real* __restrict inv_mass = nullptr;  // [1/kg]
  Real* __restrict vx = nullptr;              // v^{n-1/2} in, v^{n+1/2} out [m/s]
  Real* __restrict vy = nullptr;
  Real* __restrict x = nullptr;  // x^n in, x^{n+1} out [m]
  Real* __restrict y = nullptr;
  Real* __restrict xy = nullptr;  // [m]
};

// The half-step velocity of eq. (3): v^{n+1/2} = c_old v^{n-1/2} + c_force f^n / m,
// written once for every value type (Real, or simd::Real8 for eight nodes) and
// for the ledger's prediction of v^{n+1/2} (same operations, same bits).
template <class V>
[[gnu::always_inline]] inline V next_velocity(CentralDifferenceCoefficients k, V v, V f, V inv_mass) {
  return k.c_old * v + k.c_force * f * inv_mass;
}

// Nodes [begin, end): v <- c_old v + c_force f / m;  x <- x + dt v.
// [in] a.fx, a.fy, a.inv_mass; [in,out] a.vx, a.vy, a.x, a.y.
// Returns the number of nodes whose new velocity or position is not finite.
int central_difference_update(Index begin, Index end, const CentralDifferenceCoefficients& k, NodeArrays a);

// The gather and the undamped update fused in one pass over the nodes (saves
// writing and re-reading f): f_i = (accumulate ? f_i : 0) + sum of corners,
// stored in a.fx, a.fy (for outputs and reactions), then the update as above.
// Same arithmetic in the same order as gather_corner_forces followed by
// central_difference_update, hence the same bits.
// With the padded map on a CPU with AVX-512 (F and DQ) the pass runs an
// intrinsics loop over 8 nodes at a time, each corner pair one 16-byte load
// (the compiler's own vector loop emulates the gather with two scalar loads per
// corner); same operations in the same order, so the same bits as the portable
// loop (test GatherAndUpdate.Avx512LoopHasThePortableBits).
// a.xy (optional): the coordinate mirror read by the quad4_1pt AVX-512 kernel:
// the new positions are stored there too, and with check_xy the pairs found
// there first must be the bits of the positions x, y the pass starts from (the
// ones the element pass read).
// Returns 0; or with 1 set when a new velocity or position is not finite, with 2
// set when the mirror did not hold the starting positions.
int gather_and_update(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                      const CentralDifferenceCoefficients& k, NodeArrays a, bool check_xy = false);

// The portable and the AVX-512 loops of gather_and_update's padded path, for
// the test that they agree bit for bit. The AVX-512 one returns -1 (and does
// nothing) where the CPU lacks AVX-512 F/DQ.
int gather_and_update_padded_portable(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                                      const CentralDifferenceCoefficients& k, NodeArrays a, bool check_xy = false);
int gather_and_update_padded_avx512(Index begin, Index end, const NodeCornerMap& map, const Real* cf, bool accumulate,
                                    const CentralDifferenceCoefficients& k, NodeArrays a, bool check_xy = false);

// As central_difference_update, and returns in *mvv the sum over the nodes of
// m v_bar . v_bar with v_bar = (v^{n-1/2} + v^{n+1/2}) / 2 [kg m^2/s^2] (the
// damping dissipation of the step is alpha dt times it; serial sum in node order).
// [in] a.mass as well.
int central_difference_update_damped(Index begin, Index end, const CentralDifferenceCoefficients& k, NodeArrays a,
                                     Real* mvv);

}  // namespace granfem
