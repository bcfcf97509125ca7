// Initial grain velocities (Kabir & Lovell 2008: 16 of the 52 grains
// start at the wall speed U along x, the others at rest).
#pragma once
#include <vector>

#include "solver/model/model.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {

// Sets the node velocities of the chosen grain bodies; every node of a body
// gets the body's velocity (rigid translation). [in] grain_bodies: the body
// ids that are grains (walls excluded); spec; seed (picks for k_grains and the
// gaussian draws, stream stream_velocities). [out] model.nodes.vx/vy; returns
// the bodies that were given a velocity, ascending. Throws SceneError when
// k_grains asks for more grains than exist or for a negative count or sigma.
std::vector<Index> apply_initial_velocities(Model& model, const std::vector<Index>& grain_bodies,
                                            const InitialVelocitySpec& spec, std::uint64_t seed);

}  // namespace granfem
