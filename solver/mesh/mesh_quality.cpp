// Mesh quality measures and the refusal of a bad mesh (see mesh_quality.hpp).
#include "solver/mesh/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "solver/core/errors.hpp"

namespace granfem {

Real element_courant_length(const GrainMesh& mesh, Index e) {
  const int npe = mesh.nodes_per_element;
  const Index* c = mesh.conn.data() + static_cast<std::size_t>(e) * npe;
  Real a2 = 0;  // twice the signed area (shoelace)
  for (int k = 0; k < npe; ++k) a2 += mesh.x[c[k]] * mesh.y[c[(k + 1) % npe]] - mesh.x[c[(k + 1) % npe]] * mesh.y[c[k]];
  Real longest = 0;  // quads: the diagonals; triangles: the edges
  const int span = npe == 4 ? 2 : 1;
  for (int k = 0; k < (npe == 4 ? 2 : 3); ++k) {
    const Index i = c[k], j = c[(k + span) % npe];
    longest = std::max(longest, std::hypot(mesh.x[j] - mesh.x[i], mesh.y[j] - mesh.y[i]));
  }
  // Quad: area / longest diagonal = (a2 / 2) / d; triangle: 2 area / longest edge = a2 / l.
  return longest > 0 ? (npe == 4 ? a2 / 2 : a2) / longest : 0;
}

MeshQuality measure_mesh_quality(const GrainMesh& mesh) {
  MeshQuality q;
  const int npe = mesh.nodes_per_element;
  const Index ne = mesh.n_elements();
  if (ne == 0) throw SceneError("measure_mesh_quality: mesh has no elements");
  const Real mean_area = std::abs(mesh_area(mesh)) / ne;
  q.min_jacobian_rel = std::numeric_limits<Real>::max();
  for (Index e = 0; e < ne; ++e) {
    Real lmin = std::numeric_limits<Real>::max(), lmax = 0;
    for (int c = 0; c < npe; ++c) {
      const Index p = mesh.conn[e * npe + (c + npe - 1) % npe];
      const Index i = mesh.conn[e * npe + c];
      const Index n = mesh.conn[e * npe + (c + 1) % npe];
      const Real ax = mesh.x[n] - mesh.x[i], ay = mesh.y[n] - mesh.y[i];  // to next corner
      const Real bx = mesh.x[p] - mesh.x[i], by = mesh.y[p] - mesh.y[i];  // to previous corner
      // Corner Jacobian: e_next x e_prev, positive for a convex CCW corner.
      const Real jac = ax * by - ay * bx;
      const Real la = std::hypot(ax, ay);  // each edge is "next" of one corner
      lmin = std::min(lmin, la);
      lmax = std::max(lmax, la);
      // Interior angle from atan2(|cross|, dot); a reflex corner (jac < 0)
      // is 360 deg minus that.
      Real ang = std::atan2(std::abs(jac), ax * bx + ay * by) * 180 / pi;
      if (jac < 0) ang = 360 - ang;
      const Real jrel = jac / mean_area;
      if (jrel < q.min_jacobian_rel) {
        q.min_jacobian_rel = jrel;
        q.min_jacobian_element = e;
      }
      if (ang < q.min_angle_deg) {
        q.min_angle_deg = ang;
        q.min_angle_element = e;
      }
      if (ang > q.max_angle_deg) {
        q.max_angle_deg = ang;
        q.max_angle_element = e;
      }
    }
    const Real lc = element_courant_length(mesh, e);
    if (q.min_courant_element < 0 || lc < q.min_courant_length) {
      q.min_courant_length = lc;
      q.min_courant_element = e;
    }
    const Real ar = lmin > 0 ? lmax / lmin : std::numeric_limits<Real>::infinity();
    if (ar > q.max_aspect_ratio) {
      q.max_aspect_ratio = ar;
      q.max_aspect_element = e;
    }
  }
  q.min_courant_length_rel = q.min_courant_length / std::sqrt(mean_area);
  return q;
}

MeshQuality check_mesh_quality(const GrainMesh& mesh, const MeshQualityLimits& limits, const std::string& who) {
  const MeshQuality q = measure_mesh_quality(mesh);
  std::ostringstream msg;
  msg.precision(4);
  if (!(q.min_jacobian_rel > 0)) {
    msg << who << ": element " << q.min_jacobian_element << " has a non-positive corner Jacobian ("
        << q.min_jacobian_rel << " x mean element area): inverted or degenerate element";
  } else if (q.min_angle_deg < limits.min_angle_deg) {
    msg << who << ": element " << q.min_angle_element << " has minimum angle " << q.min_angle_deg << " deg < limit "
        << limits.min_angle_deg << " deg";
  } else if (q.max_angle_deg > limits.max_angle_deg) {
    msg << who << ": element " << q.max_angle_element << " has maximum angle " << q.max_angle_deg << " deg > limit "
        << limits.max_angle_deg << " deg";
  } else if (q.max_aspect_ratio > limits.max_aspect_ratio) {
    msg << who << ": element " << q.max_aspect_element << " has aspect ratio " << q.max_aspect_ratio << " > limit "
        << limits.max_aspect_ratio;
  } else if (q.min_courant_length_rel < limits.min_courant_length_rel) {
    msg << who << ": element " << q.min_courant_element << " has Courant length " << q.min_courant_length_rel
        << " x the mean element side < limit " << limits.min_courant_length_rel
        << " (its explicit step would be that fraction of the mean element's)";
  } else {
    return q;
  }
  throw SceneError("mesh quality: " + msg.str());
}

}  // namespace granfem
