// Frames of an x-periodic model (pipelines/run/frame_builder.hpp): a body
// that reaches past the cell's edge is drawn a second time, shifted by the
// period, so that a grain on the seam shows on both edges of the picture; the
// VTU frame (no images) keeps the model's own nodes and cells only.
#include <gtest/gtest.h>

#include <cmath>

#include "pipelines/run/frame_builder.hpp"
#include "solver/mesh/grain_mesh.hpp"

namespace granfem {
namespace {
using run::append_periodic_images;
using run::make_frame;

Model periodic_model(Real cx) {
  Model m;
  m.materials = {LinearElastic{210e9, 0.294, 7850.0}};
  m.periodic_x = true;
  m.x_min = 0;
  m.x_max = 0.05;
  const GrainMesh mesh = mesh_round(4.516e-5, 1);
  add_grain(m, mesh, 0.02, 0.01, 0.0, ElementKind::quad4_1pt, 0, 0, "round");  // inside the cell
  add_grain(m, mesh, cx, 0.01, 0.0, ElementKind::quad4_1pt, 0, 0, "round");    // the one under test
  return m;
}

TEST(FrameBuilder, BodyAcrossThePeriodicEdgeIsDrawnAgainOnTheOtherSide) {
  Model m = periodic_model(0.05 - 1e-3);  // radius 3.8 mm: 2.8 mm of it beyond x_max
  ExplicitSolver s(m, SolverSettings{}, std::nullopt);
  std::vector<Real> scratch;
  const frame::Frame plain = make_frame(s, true, false, scratch);
  frame::Frame f = plain;
  append_periodic_images(f, m);
  const Index nn = m.nodes.n_nodes(), per_grain = m.bodies[1].node_end - m.bodies[1].node_begin;
  // Without images: the model's nodes and cells, as before.
  EXPECT_EQ(plain.n_nodes(), nn);
  EXPECT_EQ(plain.n_cells(), 128);
  // With them: grain 1 once more (its nodes and 64 cells), grain 0 not (inside).
  ASSERT_EQ(f.n_nodes(), nn + per_grain);
  ASSERT_EQ(f.n_cells(), 128 + 64);
  for (Index i = 0; i < per_grain; ++i) {
    EXPECT_DOUBLE_EQ(f.x[nn + i], m.nodes.x[m.bodies[1].node_begin + i] - 0.05);
    EXPECT_DOUBLE_EQ(f.y[nn + i], m.nodes.y[m.bodies[1].node_begin + i]);
  }
  const std::vector<double>& vm = f.cell_fields.at("von_mises");
  ASSERT_EQ(vm.size(), 192u);
  for (int c = 0; c < 64; ++c) {
    EXPECT_EQ(f.cell_body[128 + c], 1);
    EXPECT_EQ(vm[128 + c], vm[64 + c]);  // the image carries the body's own field
    // Its cells use the image nodes, in the body's own order.
    for (int k = f.offset[128 + c]; k < f.offset[129 + c]; ++k)
      EXPECT_EQ(f.conn[k], f.conn[f.offset[64 + c] + (k - f.offset[128 + c])] - m.bodies[1].node_begin + nn);
  }
  // A grain wholly inside the cell gets no image.
  Model inside = periodic_model(0.035);
  ExplicitSolver si(inside, SolverSettings{}, std::nullopt);
  frame::Frame g = make_frame(si, false, false, scratch);
  append_periodic_images(g, inside);
  EXPECT_EQ(g.n_cells(), 128);
}

}  // namespace
}  // namespace granfem
