// Typed settings of the fidelity ladder: which model advances each grain.
//   fem    every element updated every step (the reference)
//   modal  a co-rotational reduced model: the grain's rigid translation and
//          rotation plus its K lowest free-free elastic modes in the rotating
//          frame (solver/fidelity/reduced_grains.hpp)
//   rigid  K = 0, the discrete-element limit, with the same contact law
// The model is chosen per grain shape (Body::shape), with a default for the rest.
#pragma once
#include <string>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem {

enum class GrainModelKind { fem, modal, rigid };

// How a reduced grain's stresses are recovered for outputs (the dynamics are
// the same either way; residual_flexibility.hpp):
//   static_correction  the kept modes plus the truncated modes' static
//                      response to the contact loads (mode acceleration):
//                      the local contact stress; a rigid grain then carries
//                      the quasi-static stress of its loads
//   kept_modes         the kept modes alone (a rigid grain is stress-free)
enum class StressRecovery { static_correction, kept_modes };

inline const char* grain_model_name(GrainModelKind k) {
  return k == GrainModelKind::fem ? "fem" : k == GrainModelKind::modal ? "modal" : "rigid";
}

struct GrainModelChoice {
  GrainModelKind model = GrainModelKind::fem;
  Index modes = 8;  // K, elastic modes kept by a modal grain [-]
};

struct ShapeModelChoice {
  std::string shape;  // Body::shape ("round", "diamond", ...)
  GrainModelChoice choice;
};

struct FidelitySettings {
  GrainModelChoice grains;               // every grain whose shape is not listed below
  std::vector<ShapeModelChoice> shapes;  // per grain shape
  // The contact penalty's bound on a reduced grain's step counts this many of
  // its boundary nodes engaged at once (each adds its spring to the grain's
  // few degrees of freedom, where an element grain spreads them over its
  // nodes). The largest number engaged in the run is reported; above this one
  // the bound no longer holds and the energy alarms are the guard [-].
  Real engaged_nodes = 8;
  // A reduced grain's contact springs carry in series the static compliance
  // its truncated modes would add at each boundary node (reduced_grains.hpp,
  // residual flexibility); false: the penalty spring alone.
  bool contact_compliance = true;
  StressRecovery stress_recovery = StressRecovery::static_correction;

  const GrainModelChoice& choice_for(const std::string& shape) const {
    for (const ShapeModelChoice& s : shapes)
      if (s.shape == shape) return s.choice;
    return grains;
  }
  bool any_reduced() const {
    bool r = grains.model != GrainModelKind::fem;
    for (const ShapeModelChoice& s : shapes) r = r || s.choice.model != GrainModelKind::fem;
    return r;
  }
};

}  // namespace granfem
