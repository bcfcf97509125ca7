// The typed description of a shear-cell scene (filled by pipelines/ from JSON,
// or by tests). build_scene() turns it into a Model. SI units throughout.
//
// Geometry of the cell: x in [0, length], the bottom wall line at y = 0 (its
// normal +y), the top wall line at y = gap (normal -y); with periodic_x the
// grains leaving at x = length re-enter at x = 0, otherwise side walls at
// x = 0 (normal +x) and x = length (normal -x) close the cell. Rough walls
// carry half-disk asperities centred on the wall line (rough_wall.hpp), which
// protrude into the cell; the solid fraction is always grain area over
// length x gap (the paper's cell: 52 x 0.07 in^2 / (12 in x 1.7 in) = 0.178, where the
// paper states 0.55), asperities not subtracted.
//
// Every field below: meaning [unit], default. The geometric defaults are the
// paper's Fig. 3a cell (Kabir & Lovell 2008): 12 in x 1.7 in, steel grains of
// 0.07 in^2; walls default to smooth and at rest and grains to rest (the
// paper's rough bottom moving at U and its 16 moving grains are set by the
// config).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "solver/core/types.hpp"
#include "solver/materials/linear_elastic.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/model/element_block.hpp"
#include "solver/model/model.hpp"

namespace granfem {

enum class GrainShape { round, diamond, triangle, rectangle, polygon, outline };

// One kind of grain in the mix. All grains of a scene have the same area
// (SceneSpec::grain_area); a kind fixes shape, mesh, element, material, group.
struct GrainKindSpec {
  GrainShape shape = GrainShape::round;      // default round
  Real weight = 1;                           // share of the grain count in the mix [-] (> 0), default 1
  int refine = 1;                            // mesh refinement factor [-], default 1 (round: 64 refine^2 quads;
                                             //   diamond 9 refine^2; triangle 12 refine^2 quads / 6 refine^2 tri3)
  Real aspect_ratio = 2;                     // rectangle: long/short side [-] (>= 1), default 2
  Real diamond_angle = pi / 3;               // diamond: acute corner angle [rad] in (0, pi/2], default 60 deg
  int sides = 6;                             // polygon: number of sides (>= 3), default 6
  std::vector<std::array<Real, 2>> outline;  // outline: simple polygon's corners [m], either orientation,
                                             //   any scale and position (scaled to grain_area, centred); default empty
  Real element_size = 0;                     // rectangle/polygon/outline target element size [m];
                                             //   0 = automatic (rectangle: equal-area diameter / (6 refine);
                                             //   polygon/outline: sized by `elements`)
  Index elements = 0;                        // polygon/outline: target element count [-] when element_size
                                             //   is 0; 0 = automatic: the round grain's, 64 refine^2 quads
                                             //   (128 refine^2 tri3), so the step matches the disk's
  ElementKind element = ElementKind::quad4_1pt;  // element kind, default quad4_1pt; tri3 makes triangles
  Index material = 0;                            // index into SceneSpec::materials, default 0
  Index group = 0;                               // contact group (index into SceneSpec::group_names), default 0 "grain"
};

// rigid: a RigidWall line (smooth or rough); deformable: a meshed elastic
// strip behind the wall line (solver/scene/deformable_wall.hpp).
enum class WallKind { rigid, deformable };

// Roughness and motion of one wall.
struct WallSpec {
  bool present = true;       // false: no wall there (top/bottom only; grains are still placed
                             //   within y in [0, gap]), default true
  Real roughness = 0;        // R in [0, 1], default 0 = smooth (definition in scene/rough_wall.hpp)
  Real asperity_radius = 0;  // half-disk radius [m]; 0 = automatic: the grains' equal-area radius
  // Touching asperities: pitch = 2 r_a, no clear gap (the bumpy wall of the
  // molecular-dynamics Couette literature). R = 0 stays "smooth"; this is
  // how a wall with no gap between its asperities is asked for (roughness
  // must then be 0). Default false.
  bool touching_asperities = false;
  Real vx = 0, vy = 0;  // prescribed velocity [m/s], default at rest
  Index group = 1;      // contact group, default 1 "wall"
  // Deformable walls (kind = deformable; top/bottom only; roughness > 0
  // meshes the asperities into the strip; see solver/scene/deformable_wall.hpp).
  // Ignored by rigid walls.
  WallKind kind = WallKind::rigid;  // default rigid (today's wall, bit for bit)
  Real thickness = 0;               // strip thickness behind the wall line [m]; 0 = automatic: d / 2
  int elements_through = 3;         // elements through the thickness [-] (>= 1), default 3 (smooth strips;
                                    //   a rough strip's Gmsh mesh sets its own from element_size)
  Real element_size = 0;            // element length along the wall [m] (rough: Gmsh's target size);
                                    //   0 = automatic: the first grain kind's mean boundary segment length
  Index material = -1;              // index into SceneSpec::materials; -1 = the first grain kind's material
  ElementKind element = ElementKind::quad4_1pt;  // element kind of the strip, default quad4_1pt
};

struct CellSpec {
  Real length = 0.3048;    // x extent [m], default 0.3048 (12 in)
  Real gap = 0.04318;      // wall-to-wall distance, bottom to top wall line [m], default 0.04318 (1.7 in)
  bool periodic_x = true;  // default true; false: closed by smooth stationary side walls
  WallSpec bottom, top;    // default both smooth and at rest
  WallSpec left, right;    // side walls, used when !periodic_x (roughness ignored: always smooth)
};

enum class PackingMethod {
  automatic,          // random sequential addition; if it jams, the hexagonal lattice + shaking when
                      //   the lattice has the sites, else grow_and_relax (default)
  random_sequential,  // random sequential addition only (jams near 0.5 for disks)
  lattice_shaken,     // hexagonal lattice sites, random vacancies, then Monte Carlo shaking
  grow_and_relax,     // grains shrunk to half size placed at random, then shaken and grown to full size
};

struct PackingSpec {
  int count = 0;              // number of grains; 0 = from solid_fraction. Default 0
  Real solid_fraction = 0;    // target grain area / (length x gap) [-]; used when count == 0. Default 0
  std::uint64_t seed = 1;     // random seed (positions, orientations, kinds, velocities), default 1
  Real min_gap = 0;           // smallest clearance between grains, and grain to wall, at t = 0 [m];
                              //   0 = automatic: 0.01 x equal-area diameter
  int max_attempts = 200000;  // random placement tries before giving up (then lattice or a clear error)
  PackingMethod method = PackingMethod::automatic;
  int shake_sweeps = 50;           // lattice_shaken: Monte Carlo sweeps (moves per grain) [-], default 50
  int grow_rounds = 3000;          // grow_and_relax: most shake-and-grow rounds before a clear error, default 3000
  bool random_orientation = true;  // random rotation of non-round grains, default true
};

struct InitialVelocitySpec {
  enum class Mode {
    rest,      // all grains at rest (default)
    k_grains,  // `count` grains picked from the seed get (vx, vy) (the paper: 16 of 52 at U along x)
    all,       // every grain gets (vx, vy)
    gaussian,  // every grain gets (vx, vy) + independent normal components of deviation sigma
  } mode = Mode::rest;
  int count = 0;        // k_grains: how many grains, default 0
  Real vx = 0, vy = 0;  // velocity (mean for gaussian) [m/s], default 0
  Real sigma = 0;       // gaussian: standard deviation per component [m/s], default 0
};

struct SceneSpec {
  CellSpec cell;
  Real grain_area = 0.07 * 0.0254 * 0.0254;               // area of every grain [m^2], default 0.07 in^2 = 4.516e-5
  std::vector<GrainKindSpec> grains = {GrainKindSpec{}};  // the mix, default one round kind
  PackingSpec packing;
  InitialVelocitySpec initial;
  std::vector<Material> materials = {LinearElastic{}};  // default steel (E 210 GPa, nu 0.294, rho 7850)
  PlaneMode plane = PlaneMode::plane_strain;            // default plane strain
  Real thickness = 1.0;  // out-of-plane thickness [m], default 1 (forces, masses per metre)
  std::vector<std::string> group_names = {"grain", "wall"};  // contact groups, default grain (0), wall (1)
  MeshQualityLimits mesh_quality;                            // every generated mesh must meet these (mesh_quality.hpp)
};

// What the builder did, for report.json.
struct SceneReport {
  Index particles = 0, elements = 0, nodes = 0;
  Real solid_fraction = 0;           // achieved: total grain area / (length x gap) [-]
  Real grain_diameter = 0;           // equivalent round diameter sqrt(4 A / pi) [m]
  std::vector<std::string> notes;    // e.g. roughness definition used, packing method
  std::string packing_method;        // "random_sequential", "lattice_shaken" or "grow_and_relax"
  Real min_gap = 0;                  // clearance used [m]
  Real roughness_bottom = 0;         // achieved R of the bottom wall [-] (pitch rounded to tile the cell)
  Real roughness_top = 0;            // achieved R of the top wall [-]
  Real pitch_bottom = 0;             // achieved asperity pitch of the bottom wall [m]; 0 = smooth
  Real pitch_top = 0;                // ... of the top wall [m]
  Real asperity_radius_bottom = 0;   // [m]
  Real asperity_radius_top = 0;      // [m]
  Real min_angle_deg = 180;          // worst element angle over all grain kinds [deg]
  Real max_aspect_ratio = 1;         // worst element aspect ratio over all grain kinds [-]
  // Per grain kind, in the mix's order: its mesh and the explicit step it allows.
  struct GrainKindMesh {
    std::string shape;             // "round", "outline", ...
    std::string element;           // "quad4_1pt", "quad4_full" or "tri3"
    Index elements = 0, nodes = 0;  // per grain
    Real min_courant_length = 0;   // smallest element Courant length [m] (mesh_quality.hpp)
    Real courant_step = 0;         // that / the material's dilatational wave speed [s]
    Real min_angle_deg = 0;        // [deg]
  };
  std::vector<GrainKindMesh> grain_kinds;
  std::vector<Index> moving_grains;  // bodies given an initial velocity (k_grains/all/gaussian)
  // One entry per deformable (meshed) wall, in the order bottom, top.
  struct DeformableWall {
    std::string name;               // "bottom" or "top"
    Index body = -1;                // its body id (after every grain)
    Index elements = 0, nodes = 0;  // element and node counts of the strip
    Index prescribed_nodes = 0;     // outer-face nodes carrying the wall velocity
    Real thickness = 0;             // [m]
    Real element_size = 0;          // along the wall [m] (smooth: the length divided evenly; rough: Gmsh target)
    std::string element;            // element kind: "quad4_1pt", "quad4_full" or "tri3"
  };
  std::vector<DeformableWall> deformable_walls;
};

// Builds the model. Throws SceneError naming the grain or setting on failure
// (impossible packing, bad mesh quality). [out] report, when given.
Model build_scene(const SceneSpec& spec, SceneReport* report = nullptr);

}  // namespace granfem
