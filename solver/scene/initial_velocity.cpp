// Initial grain velocities (see initial_velocity.hpp).
#include "solver/scene/initial_velocity.hpp"

#include <algorithm>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/scene/random_stream.hpp"

namespace granfem {

namespace {
void set_body_velocity(Model& model, Index body, Real vx, Real vy) {
  const Body& b = model.bodies[body];
  for (Index n = b.node_begin; n < b.node_end; ++n) {
    model.nodes.vx[n] = vx;
    model.nodes.vy[n] = vy;
  }
}
}  // namespace

std::vector<Index> apply_initial_velocities(Model& model, const std::vector<Index>& grain_bodies,
                                            const InitialVelocitySpec& spec, std::uint64_t seed) {
  RandomStream rng(seed, stream_velocities);
  std::vector<Index> moving;
  using Mode = InitialVelocitySpec::Mode;
  switch (spec.mode) {
    case Mode::rest:
      break;
    case Mode::k_grains: {
      const Index n = static_cast<Index>(grain_bodies.size());
      if (spec.count < 0 || spec.count > n)
        throw SceneError("initial velocity: k_grains count " + std::to_string(spec.count) + " outside [0, " +
                         std::to_string(n) + "] (the number of grains)");
      // The first `count` of a Fisher-Yates shuffle: every subset equally likely.
      std::vector<Index> pick = grain_bodies;
      for (Index i = 0; i < spec.count; ++i)
        std::swap(pick[i], pick[i + static_cast<Index>(rng.below(static_cast<std::uint64_t>(n - i)))]);
      moving.assign(pick.begin(), pick.begin() + spec.count);
      for (Index b : moving) set_body_velocity(model, b, spec.vx, spec.vy);
      break;
    }
    case Mode::all:
      moving = grain_bodies;
      for (Index b : moving) set_body_velocity(model, b, spec.vx, spec.vy);
      break;
    case Mode::gaussian:
      if (!(spec.sigma >= 0)) throw SceneError("initial velocity: gaussian sigma must be >= 0 [m/s]");
      moving = grain_bodies;
      for (Index b : moving) {
        const Real gx = rng.normal(), gy = rng.normal();
        set_body_velocity(model, b, spec.vx + spec.sigma * gx, spec.vy + spec.sigma * gy);
      }
      break;
  }
  std::sort(moving.begin(), moving.end());
  return moving;
}

}  // namespace granfem
