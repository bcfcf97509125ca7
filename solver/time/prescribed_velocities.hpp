// Prescribed velocities (Model::prescribed), merged per node: the components
// a scene fixes override the central-difference update, and a reaction force
// supplies the difference. Its work enters the energy ledger as external
// work, with the exact discrete form of the balance (explicit_solver.cpp):
//   reaction  R = m (v+ - v-) / dt - f + alpha m (v- + v+) / 2    [N]
//   work of a step  R (v- + v+) / 2 dt,   ledger tail  dt/2 R v-.
#pragma once
#include <vector>

#include "solver/core/types.hpp"
#include "solver/model/model.hpp"
#include "solver/time/central_difference.hpp"
#include "solver/time/coordinate_mirror.hpp"

namespace granfem {

class PrescribedVelocities {
 public:
  struct Fix {
    Index node;
    bool fx, fy;  // which components are prescribed
    Real vx, vy;  // [m/s]
  };

  // Merges the model's entries per node (a later entry wins per component).
  // Throws SceneError for a node that does not exist.
  void merge(const Model& model);
  // Prescribed nodes start at their prescribed velocity.
  void start(Nodes& nodes) const;
  const std::vector<Fix>& fixes() const { return fixes_; }
  bool empty() const { return fixes_.empty(); }
  std::size_t size() const { return fixes_.size(); }

  // Reaction of a prescribed component [N] (above).
  static Real reaction(Real m, Real v_old, Real v_new, Real f, Real dt, Real alpha) {
    return m * (v_new - v_old) / dt - f + alpha * m * 0.5 * (v_old + v_new);
  }

  // Before the node update: keeps x^n and v^{n-1/2} of the prescribed nodes.
  void save(const Nodes& nodes);
  // After it: the prescribed components override the update (from the saved
  // state), their reaction's work is added to reaction_work [J], and with
  // damping the step-mean |v_bar|^2 sum mvv is corrected to the prescribed
  // v^{n+1/2} [kg m^2/s^2]. The mirror (when written this step) follows.
  // The reactions of the step are kept (body_reaction).
  void apply(Nodes& nodes, Real dt, Real alpha, CoordinateMirror* mirror, Real& mvv, Real& reaction_work);
  // Sum of the reactions of the last apply() over the prescribed nodes of one
  // body [N]: the force the drive exerted on it during step n -> n + 1 (a
  // deformable wall strip's face; 0 before the first step).
  // [in] nodes: for the body of each node. [out] rx, ry.
  void body_reaction(const Nodes& nodes, Index body, Real& rx, Real& ry) const;
  // The ledger terms at state n (f^n in nodes.fx/fy): the true v^{n+1/2} of a
  // prescribed component is the prescribed value, so the kinetic term and the
  // damping tail are corrected, and the reaction tail is formed [J].
  void ledger_terms(const Nodes& nodes, const CentralDifferenceCoefficients& cd, const std::vector<Real>& inv_mass,
                    Real alpha, Real& kinetic, Real& damping_tail, Real& reaction_tail) const;

 private:
  struct Saved {
    Real x, y, vx, vy;
  };
  std::vector<Fix> fixes_;
  std::vector<Saved> saved_;       // per fix, reused every step
  std::vector<Real> reaction_xy_;  // per fix: the last step's reaction (x, y) [N]
};

}  // namespace granfem
