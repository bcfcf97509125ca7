// Deformable (meshed) walls built by the scene builder (WallSpec kind
// deformable, solver/scene/deformable_wall.hpp): the strip's node and element
// counts, its outer face carrying the wall velocity, its inner face on the
// wall line, its place after the grains, the refusals, and rigid walls left
// exactly as before by the new WallSpec fields.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/scene/deformable_wall.hpp"
#include "solver/scene/rough_wall.hpp"
#include "solver/scene/scene_spec.hpp"

namespace granfem {
namespace {

constexpr Real inch = 0.0254;                    // [m]
constexpr Real paper_area = 0.07 * inch * inch;  // 0.07 in^2 [m^2]
constexpr Real U = 0.7 * inch;                   // the paper's wall speed [m/s]

// The paper's cell (12 in x 1.7 in), 8 grains (enough to check the order of
// bodies, cheap to pack), bottom wall moving at U.
SceneSpec cell_with_grains() {
  SceneSpec s;
  s.cell.length = 12 * inch;
  s.cell.gap = 1.7 * inch;
  s.grain_area = paper_area;
  s.cell.bottom.vx = U;
  s.packing.count = 8;
  s.initial.mode = InitialVelocitySpec::Mode::k_grains;
  s.initial.count = 3;
  s.initial.vx = U;
  return s;
}

std::string message_of(const SceneSpec& s) {
  try {
    build_scene(s);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(DeformableWallScene, BottomStripCountsFacesAndPrescribedVelocity) {
  SceneSpec spec = cell_with_grains();
  spec.cell.bottom.kind = WallKind::deformable;
  SceneReport rep;
  const Model m = build_scene(spec, &rep);
  ASSERT_EQ(rep.deformable_walls.size(), 1u);
  const SceneReport::DeformableWall& w = rep.deformable_walls[0];
  EXPECT_EQ(w.name, "bottom");
  // The strip comes after the grains: grain ids stay 0 .. count - 1.
  EXPECT_EQ(w.body, rep.particles);
  EXPECT_EQ(m.n_bodies(), rep.particles + 1);
  for (Index g : rep.moving_grains) EXPECT_LT(g, rep.particles);
  // Defaults, computed here independently: thickness d / 2; the element
  // length is the grain's boundary segment, a chord of the 16-gon of
  // mesh_round's outer radius (2 R sin(pi / 16)), rounded to divide 12 in.
  const Real d = std::sqrt(4 * paper_area / pi);
  const Real chord = 2 * round_outer_radius(paper_area, 16) * std::sin(pi / 16);
  const Index nx = static_cast<Index>(std::lround(12 * inch / chord));
  ASSERT_GT(nx, 100);  // ~205 for the paper's grain (1.49 mm chords)
  EXPECT_DOUBLE_EQ(w.thickness, d / 2);
  EXPECT_EQ(w.elements, nx * 3);
  EXPECT_EQ(w.nodes, (nx + 1) * 4);
  EXPECT_EQ(w.prescribed_nodes, nx + 1);
  EXPECT_DOUBLE_EQ(w.element_size, 12 * inch / nx);
  EXPECT_EQ(w.element, "quad4_1pt");
  EXPECT_EQ(rep.elements, 8 * 64 + nx * 3);  // model totals include the strip
  // No rigid bottom wall; the top one is still there.
  ASSERT_EQ(m.walls.size(), 1u);
  EXPECT_EQ(m.walls[0].name, "top");
  // Geometry: x in [0, L], y in [-t, 0]; the inner face exactly on y = 0.
  const Body& b = m.bodies[w.body];
  EXPECT_EQ(b.group, 1);
  EXPECT_EQ(b.shape, "deformable_wall");
  Index on_line = 0;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    EXPECT_GE(m.nodes.y[i], -w.thickness);
    EXPECT_LE(m.nodes.y[i], 0.0);
    EXPECT_GE(m.nodes.x[i], 0.0);
    EXPECT_LE(m.nodes.x[i], 12 * inch * (1 + 1e-15));
    on_line += m.nodes.y[i] == 0.0;
    // Every strip node starts at the wall velocity (rigid translation at t = 0).
    EXPECT_EQ(m.nodes.vx[i], U);
    EXPECT_EQ(m.nodes.vy[i], 0.0);
  }
  EXPECT_EQ(on_line, nx + 1);
  // The outer face: exactly the nx + 1 nodes at y = -t, both components at (U, 0).
  ASSERT_EQ(m.prescribed.size(), static_cast<std::size_t>(nx + 1));
  for (const PrescribedVelocity& p : m.prescribed) {
    EXPECT_EQ(m.nodes.body[p.node], w.body);
    EXPECT_EQ(m.nodes.y[p.node], -w.thickness);
    EXPECT_TRUE(p.fix_x && p.fix_y);
    EXPECT_EQ(p.vx, U);
    EXPECT_EQ(p.vy, 0.0);
  }
  // Stress arrays sized for every element of the block (grains + strip).
  const ElementBlock& blk = m.blocks[b.block];
  EXPECT_EQ(blk.sxx.size(), static_cast<std::size_t>(blk.n_elements()));
  EXPECT_EQ(b.elem_end - b.elem_begin, nx * 3);
}

TEST(DeformableWallScene, TopStripLiesAboveTheGapWithItsUpperFacePrescribed) {
  SceneSpec spec = cell_with_grains();
  spec.cell.top.kind = WallKind::deformable;
  spec.cell.top.thickness = 2e-3;
  spec.cell.top.elements_through = 2;
  spec.cell.top.element_size = 1.5e-3;
  spec.cell.top.vy = -0.01;
  spec.cell.top.element = ElementKind::tri3;
  SceneReport rep;
  const Model m = build_scene(spec, &rep);
  ASSERT_EQ(rep.deformable_walls.size(), 1u);
  const SceneReport::DeformableWall& w = rep.deformable_walls[0];
  const Index nx = static_cast<Index>(std::lround(12 * inch / 1.5e-3));
  EXPECT_EQ(w.name, "top");
  EXPECT_EQ(w.elements, 2 * nx * 2);  // tri3: two per cell
  EXPECT_EQ(w.nodes, (nx + 1) * 3);
  EXPECT_EQ(w.element, "tri3");
  const Real gap = 1.7 * inch;
  const Body& b = m.bodies[w.body];
  Index on_line = 0;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    EXPECT_GE(m.nodes.y[i], gap);
    EXPECT_LE(m.nodes.y[i], gap + 2e-3);
    on_line += m.nodes.y[i] == gap;
  }
  EXPECT_EQ(on_line, nx + 1);
  ASSERT_EQ(m.prescribed.size(), static_cast<std::size_t>(nx + 1));
  for (const PrescribedVelocity& p : m.prescribed) {
    EXPECT_EQ(m.nodes.y[p.node], gap + 2e-3);
    EXPECT_EQ(p.vx, 0.0);
    EXPECT_EQ(p.vy, -0.01);
  }
  ASSERT_EQ(m.walls.size(), 1u);
  EXPECT_EQ(m.walls[0].name, "bottom");
}

TEST(DeformableWallScene, MaterialDefaultsToTheFirstGrainKindsAndCanBeNamed) {
  SceneSpec spec = cell_with_grains();
  spec.materials = {LinearElastic{}, LinearElastic{70e9, 0.33, 2700.0}};
  spec.grains[0].material = 1;
  spec.cell.bottom.kind = WallKind::deformable;
  SceneReport rep;
  Model m = build_scene(spec, &rep);
  EXPECT_EQ(m.blocks[m.bodies[rep.deformable_walls[0].body].block].material, 1);
  spec.cell.bottom.material = 0;
  m = build_scene(spec, &rep);
  EXPECT_EQ(m.blocks[m.bodies[rep.deformable_walls[0].body].block].material, 0);
}

// The deformable-only fields must not change a rigid wall: a scene with them
// set to other values is the same model, bit for bit, as the default one.
TEST(DeformableWallScene, RigidWallsIgnoreTheDeformableFields) {
  const SceneSpec base = cell_with_grains();
  SceneSpec other = base;
  for (WallSpec* w : {&other.cell.bottom, &other.cell.top}) {
    w->thickness = 1;
    w->elements_through = 7;
    w->element_size = 1e-2;
    w->material = 0;
    w->element = ElementKind::tri3;
  }
  SceneReport ra, rb;
  const Model a = build_scene(base, &ra), b = build_scene(other, &rb);
  EXPECT_TRUE(ra.deformable_walls.empty());
  EXPECT_TRUE(a.prescribed.empty());
  EXPECT_EQ(a.n_bodies(), ra.particles);
  ASSERT_EQ(a.nodes.n_nodes(), b.nodes.n_nodes());
  EXPECT_EQ(a.nodes.x, b.nodes.x);
  EXPECT_EQ(a.nodes.y, b.nodes.y);
  EXPECT_EQ(a.nodes.vx, b.nodes.vx);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  EXPECT_EQ(a.blocks[0].conn, b.blocks[0].conn);
  ASSERT_EQ(a.walls.size(), 2u);
  ASSERT_EQ(b.walls.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(a.walls[k].py, b.walls[k].py);
    EXPECT_EQ(a.walls[k].vx, b.walls[k].vx);
  }
  EXPECT_EQ(ra.notes, rb.notes);
}

TEST(DeformableWallScene, UnsupportedCombinationsAreRefusedClearly) {
  SceneSpec s = cell_with_grains();
  s.cell.periodic_x = false;
  s.cell.left.kind = WallKind::deformable;
  EXPECT_NE(message_of(s).find("side walls (left, right) must be rigid"), std::string::npos) << message_of(s);

  s = cell_with_grains();
  s.cell.bottom.kind = WallKind::deformable;
  s.cell.bottom.roughness = 1.5;  // the rigid wall's refusal, same text
  EXPECT_NE(message_of(s).find("bottom wall: roughness R = 1.5 outside [0, 1]"), std::string::npos) << message_of(s);

  s = cell_with_grains();
  s.cell.periodic_x = false;
  s.cell.bottom.kind = WallKind::deformable;  // moving at U along x in a closed cell
  EXPECT_NE(message_of(s).find("would run into a side wall"), std::string::npos) << message_of(s);
  s.cell.bottom.vx = 0;  // at rest: allowed
  EXPECT_EQ(message_of(s), "");

  s = cell_with_grains();
  s.cell.top.kind = WallKind::deformable;
  s.cell.top.thickness = 1e-4;  // 3 elements of 33 um under 1.5 mm: aspect ratio 45 > 8
  EXPECT_NE(message_of(s).find("top wall (deformable): elements of"), std::string::npos) << message_of(s);

  s = cell_with_grains();
  s.cell.top.kind = WallKind::deformable;
  s.cell.top.material = 3;
  EXPECT_NE(message_of(s).find("material 3 not in the 1 materials"), std::string::npos) << message_of(s);

  s = cell_with_grains();
  s.cell.bottom.kind = WallKind::deformable;
  s.cell.bottom.elements_through = 0;
  EXPECT_NE(message_of(s).find("elements_through must be >= 1"), std::string::npos) << message_of(s);
}

// A rough deformable wall: the rigid wall's asperity layout (rough_wall.hpp)
// meshed into the strip by Gmsh. Checked: the achieved R and the packing
// obstacles are the rigid wall's; the strip's area is the rectangle plus the
// polygonised half-disks; its outer face (y = -t) is exactly the prescribed
// set; every asperity top reaches r above the wall line; no node lies
// outside the strip's outline band.
TEST(DeformableWallScene, RoughStripCarriesTheRigidWallsAsperities) {
  SceneSpec spec = cell_with_grains();
  spec.cell.bottom.kind = WallKind::deformable;
  spec.cell.bottom.roughness = 1;
  SceneReport rep;
  const Model m = build_scene(spec, &rep);
  SceneSpec rigid = cell_with_grains();
  rigid.cell.bottom.roughness = 1;
  SceneReport rep_rigid;
  const Model mr = build_scene(rigid, &rep_rigid);
  EXPECT_EQ(rep.roughness_bottom, rep_rigid.roughness_bottom);
  // Same obstacles for the packing: the grains are placed where they are
  // with the rigid rough wall (same seed).
  ASSERT_GE(m.nodes.n_nodes(), mr.nodes.n_nodes());
  for (Index i = 0; i < mr.nodes.n_nodes(); ++i) ASSERT_EQ(m.nodes.x[i], mr.nodes.x[i]);
  ASSERT_EQ(rep.deformable_walls.size(), 1u);
  const SceneReport::DeformableWall& w = rep.deformable_walls[0];
  const Body& b = m.bodies[w.body];
  const Real d = std::sqrt(4 * paper_area / pi), r = d / 2, t = w.thickness;
  const RoughWallLayout lay = layout_rough_wall(1, d, 0, 12 * inch, true, "check");
  ASSERT_EQ(lay.centres_x.size(), 20u);  // 12 in / (2 d) = 20.1 -> 20
  // Area: rectangle L t plus n half-disks polygonised into ceil(pi r / h)
  // chords (exact polygon area: n_arc / 2 r^2 sin(pi / n_arc) each); the
  // mesh of a polygon is exact (its corners are nodes): 1e-9 relative.
  const int n_arc = static_cast<int>(std::ceil(pi * r / (2 * round_outer_radius(paper_area, 16) * std::sin(pi / 16))));
  const Real area = 12 * inch * t + 20 * 0.5 * n_arc * r * r * std::sin(pi / n_arc);
  EXPECT_NEAR(b.area0 / area, 1.0, 1e-9);
  Real ymax = -1;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    EXPECT_GE(m.nodes.y[i], -t);
    EXPECT_LE(m.nodes.y[i], r * (1 + 1e-12));
    ymax = std::max(ymax, m.nodes.y[i]);
  }
  Real top = 0;  // the highest polygon corner of a half-disk
  for (int j = 0; j <= n_arc; ++j) top = std::max(top, r * std::sin(pi * j / n_arc));
  EXPECT_NEAR(ymax, top, 1e-12 * r);
  Index outer = 0;
  for (Index i = b.node_begin; i < b.node_end; ++i) outer += m.nodes.y[i] == -t;
  EXPECT_EQ(static_cast<Index>(m.prescribed.size()), outer);
  EXPECT_EQ(w.prescribed_nodes, outer);
  EXPECT_GT(outer, 12 * inch / (2 * w.element_size));  // Gmsh puts about L / h nodes (or more) on the face
  for (const PrescribedVelocity& p : m.prescribed) EXPECT_EQ(m.nodes.body[p.node], w.body);
}

// The top wall's rough strip is the bottom one mirrored: asperities pointing
// down into the cell from y = gap, the outer face at gap + t prescribed.
TEST(DeformableWallScene, RoughTopStripIsTheMirrorImage) {
  SceneSpec spec = cell_with_grains();
  spec.cell.top.kind = WallKind::deformable;
  spec.cell.top.roughness = 1;
  spec.cell.top.vx = -U;
  SceneReport rep;
  const Model m = build_scene(spec, &rep);
  ASSERT_EQ(rep.deformable_walls.size(), 1u);
  const SceneReport::DeformableWall& w = rep.deformable_walls[0];
  const Body& b = m.bodies[w.body];
  const Real gap = 1.7 * inch, r = std::sqrt(paper_area / pi), t = w.thickness;
  Real ymin = 1e300, ymax = -1e300;
  for (Index i = b.node_begin; i < b.node_end; ++i) {
    ymin = std::min(ymin, m.nodes.y[i]);
    ymax = std::max(ymax, m.nodes.y[i]);
  }
  EXPECT_EQ(ymax, gap + t);
  EXPECT_GE(ymin, gap - r * (1 + 1e-12));  // asperity tips at most r below the wall line
  EXPECT_LT(ymin, gap - 0.9 * r);
  ASSERT_EQ(static_cast<Index>(m.prescribed.size()), w.prescribed_nodes);
  for (const PrescribedVelocity& p : m.prescribed) {
    EXPECT_EQ(m.nodes.y[p.node], gap + t);
    EXPECT_EQ(p.vx, -U);
  }
  EXPECT_GT(rep.roughness_top, 0.9);  // R = 1 requested, pitch rounded to tile 12 in
}

}  // namespace
}  // namespace granfem
