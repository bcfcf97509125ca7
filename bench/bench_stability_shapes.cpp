// The stability battery's grain-shape contact cases: every shape the scene
// builder makes (round, diamond, triangle, rectangle, regular polygon,
// outline), at its default mesh (make_grain_mesh: refine 1, the paper's grain
// area, quad4_1pt), meeting a grain of the same shape or a rough wall's
// asperity with its sharpest corner or its longest flat face. Why corners:
// an acute corner is where a contact law's geometric assumptions break first
// (a corner near an asperity's flank was once taken as penetrating and blew
// up; tests/verification/test_corner_asperity.cpp), and a head-on impact of
// two round grains never shows it.
//
// Configurations (A moves +x, B moves -x, half the closing speed each):
//   corner_on_face    A's sharpest corner into the middle of B's longest face
//   corner_on_corner  A's sharpest corner onto B's
//   edge_on_edge      A's longest face flat onto B's (round: a segment)
//   corner_on_asperity one grain's sharpest corner into the 45 degree flank
//                     of a rigid wall's half-disk asperity (radius = the
//                     equal-area grain radius), along the flank's normal
// The corner is the boundary vertex turning most (ties: farthest from the
// centroid), pointed along its outward bisector; a face is a maximal straight
// run of boundary segments, pointed along its outward normal. A round grain's
// "corner" is thus a boundary vertex and its "face" one boundary segment.
//
// Full product: 6 shapes x 4 configurations x closing speeds 0.01, 0.1, 1,
// 10 m/s x mu 0, 0.5, 1 (grain-grain and grain-wall pairs) = 288 cases.
// Each runs until its contact has ended and stayed ended for kQuiet, or for
// at most the approach time plus kContactCap; whether the contact ended is
// reported ("separated"), not assumed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "bench/bench_stability.hpp"
#include "solver/contact/smooth_segment.hpp"
#include "solver/core/errors.hpp"
#include "solver/mesh/grain_mesh.hpp"
#include "solver/mesh/mesh_quality.hpp"
#include "solver/scene/grain_shapes.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

namespace granfem::bench {
namespace {

constexpr Real kPi = 3.14159265358979323846;
// Time the contact must stay open before the case stops [s]: ~10 contact
// durations (these corner and face contacts last 4-10 us at every speed: the
// penalty is linear), so a grain that bounces, spins and touches again soon
// after is still followed. Grains that glance off each other and still close
// in x (a negative "rebound") may meet again much later; that second contact
// is outside the case.
constexpr Real kQuiet = 5e-5;
// Longest run after the approach [s]: ~100 contact durations.
constexpr Real kContactCap = 1e-3;

struct Shape {
  std::string name;
  GrainMesh mesh;
};

// The scene builder's own meshes of each shape at the defaults.
std::vector<Shape> scene_shapes() {
  std::vector<Shape> out;
  auto add = [&](const char* name, GrainKindSpec k) {
    out.push_back({name, make_grain_mesh(k, kArea, static_cast<Index>(out.size()), MeshQualityLimits{})});
  };
  GrainKindSpec k;
  k.shape = GrainShape::round;
  add("round", k);
  k.shape = GrainShape::diamond;  // 60 degree acute corner (default)
  add("diamond", k);
  k.shape = GrainShape::triangle;
  add("triangle", k);
  k.shape = GrainShape::rectangle;  // aspect 2 (default)
  add("rectangle", k);
  k.shape = GrainShape::polygon;
  k.sides = 5;
  add("pentagon", k);
  // An L (legs 2 x 1): convex 90 degree corners, a reflex corner and flat
  // faces of several lengths, meshed by Gmsh like any outline.
  k.shape = GrainShape::outline;
  k.outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  add("L_outline", k);
  return out;
}

// A boundary feature in the mesh's local frame: nodes a, b (a == b for a
// corner; a face's end corners otherwise), its point (the corner, or the
// face's midpoint) and outward unit direction.
struct Feature {
  Index a = 0, b = 0;
  Real px = 0, py = 0, dx = 0, dy = 0;
};

// Turning angle at each boundary loop vertex [rad] (positive: convex).
std::vector<Real> turning(const GrainMesh& g, const std::vector<Index>& loop) {
  const size_t n = loop.size();
  std::vector<Real> t(n);
  for (size_t i = 0; i < n; ++i) {
    const Index p = loop[(i + n - 1) % n], v = loop[i], q = loop[(i + 1) % n];
    const Real ax = g.x[v] - g.x[p], ay = g.y[v] - g.y[p], bx = g.x[q] - g.x[v], by = g.y[q] - g.y[v];
    t[i] = std::atan2(ax * by - ay * bx, ax * bx + ay * by);
  }
  return t;
}

Feature sharpest_corner(const GrainMesh& g) {
  const std::vector<Index> loop = mesh_boundary_loop(g);
  const std::vector<Real> t = turning(g, loop);
  const size_t n = loop.size();
  size_t best = 0;
  for (size_t i = 1; i < n; ++i) {
    const Index v = loop[i], w = loop[best];
    const bool farther = std::hypot(g.x[v], g.y[v]) > std::hypot(g.x[w], g.y[w]) * (1 + 1e-9);
    if (t[i] > t[best] + 1e-9 || (t[i] > t[best] - 1e-9 && farther)) best = i;
  }
  const Index p = loop[(best + n - 1) % n], v = loop[best], q = loop[(best + 1) % n];
  // Outward bisector: the sum of the two edges' outward normals (e.y, -e.x).
  const Real e1 = std::hypot(g.x[v] - g.x[p], g.y[v] - g.y[p]), e2 = std::hypot(g.x[q] - g.x[v], g.y[q] - g.y[v]);
  Real dx = (g.y[v] - g.y[p]) / e1 + (g.y[q] - g.y[v]) / e2;
  Real dy = -(g.x[v] - g.x[p]) / e1 - (g.x[q] - g.x[v]) / e2;
  const Real len = std::hypot(dx, dy);
  return {v, v, g.x[v], g.y[v], dx / len, dy / len};
}

// The longest straight run of boundary segments (vertices turning less than
// 1e-6 rad are not corners).
Feature longest_face(const GrainMesh& g) {
  const std::vector<Index> loop = mesh_boundary_loop(g);
  const std::vector<Real> t = turning(g, loop);
  std::vector<Index> corners;
  for (size_t i = 0; i < loop.size(); ++i)
    if (std::abs(t[i]) > 1e-6) corners.push_back(loop[i]);
  Feature f;
  Real best = -1;
  for (size_t i = 0; i < corners.size(); ++i) {
    const Index a = corners[i], b = corners[(i + 1) % corners.size()];
    const Real len = std::hypot(g.x[b] - g.x[a], g.y[b] - g.y[a]);
    if (len <= best * (1 + 1e-9)) continue;
    best = len;
    f = {a, b, 0.5 * (g.x[a] + g.x[b]), 0.5 * (g.y[a] + g.y[b]), (g.y[b] - g.y[a]) / len, -(g.x[b] - g.x[a]) / len};
  }
  return f;
}

// Adds the grain rotated so that feature f points along (tx, ty), centroid
// at the origin, moving at (vx, vy); returns the body id.
Index add_pointed(Model& m, const Shape& s, const Feature& f, Real tx, Real ty, Real vx, Real vy) {
  const Real angle = std::atan2(ty, tx) - std::atan2(f.dy, f.dx);
  const Index b = add_grain(m, s.mesh, 0, 0, angle, ElementKind::quad4_1pt, 0, 0, s.name);
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) {
    m.nodes.vx[i] = vx;
    m.nodes.vy[i] = vy;
  }
  return b;
}

void translate(Model& m, Index body, Real dx, Real dy) {
  for (Index i = m.bodies[body].node_begin; i < m.bodies[body].node_end; ++i) {
    m.nodes.x[i] += dx;
    m.nodes.x0[i] += dx;
    m.nodes.y[i] += dy;
    m.nodes.y0[i] += dy;
  }
}

// The feature's point on the placed body [m].
void feature_point(const Model& m, Index body, const Feature& f, Real& x, Real& y) {
  const Index a = m.bodies[body].node_begin + f.a, b = m.bodies[body].node_begin + f.b;
  x = 0.5 * (m.nodes.x[a] + m.nodes.x[b]);
  y = 0.5 * (m.nodes.y[a] + m.nodes.y[b]);
}

// A round grain's smooth contact surface (solver/contact/smooth_segment.hpp)
// lies up to half a vertex inset outside its chords (mid-segment) and one
// inset inside its vertices [m].
Real round_inset() { return regular_polygon_vertex_inset(round_outer_radius(kArea, 16), 16); }

// Clearance between the meshes at the start [m]: 1e-4 R plus the bulge of a
// round grain's surface, so no case starts in contact.
Real start_clearance() { return 1e-4 * std::sqrt(kArea / kPi) + 0.5 * round_inset(); }

// Time to the contact at closing speed v, at most [s]: a node may face the
// other surface at a vertex, one inset further than the meshes' clearance.
Real approach_time(Real v) { return (start_clearance() + round_inset()) / v; }

ContactSettings friction_settings(Real mu) {
  ContactSettings c;
  if (mu > 0) {
    c.friction.push_back({0, 0, {mu, mu, 0}});  // grain-grain
    c.friction.push_back({0, 1, {mu, mu, 0}});  // grain-wall (the wall's group 1)
  }
  return c;
}

struct ContactLog {
  bool touched = false, separated = false;
  Real t_first = -1, t_last = -1;  // first and last step with an active contact [s]
};

// Steps until the contact has begun, ended and stayed open for kQuiet, or
// until t_cap, catching the guards like drive() in bench_stability.cpp.
ContactLog drive_through_contact(Outcome& o, Model& m, ExplicitSolver& s, Real t_cap) {
  ContactLog log;
  drive_case(o, m, s, [&] {
    while (s.time() < t_cap) {
      s.step();
      if (s.contact()->stats().active_contacts > 0) {
        if (!log.touched) log.t_first = s.time();
        log.touched = true;
        log.t_last = s.time();
      } else if (log.touched && s.time() - log.t_last >= kQuiet) {
        log.separated = true;
        break;
      }
    }
  });
  return log;
}

std::string log_json(const ContactLog& log, Real rebound) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "\"touched\":%s,\"separated\":%s,\"contact_s\":%.3e,\"rebound\":%.4f",
                log.touched ? "true" : "false", log.separated ? "true" : "false",
                log.touched ? log.t_last - log.t_first : 0.0, rebound);
  return buf;
}

enum class Config { corner_on_face, corner_on_corner, edge_on_edge, corner_on_asperity };

const char* config_name(Config c) {
  switch (c) {
    case Config::corner_on_face:
      return "corner_on_face";
    case Config::corner_on_corner:
      return "corner_on_corner";
    case Config::edge_on_edge:
      return "edge_on_edge";
    case Config::corner_on_asperity:
      return "corner_on_asperity";
  }
  return "";
}

std::string parameter(const Shape& s, Real v, Real mu) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s, v=%g m/s, mu=%g", s.name.c_str(), v, mu);
  return buf;
}

SolverSettings one_thread() {
  SolverSettings ss;
  ss.threads = 1;  // a few hundred elements: far too few to share
  ss.bulk_viscosity = battery_bulk_viscosity();
  return ss;
}

// Two grains of one shape closing along x at v, features aligned in y.
Outcome pair_case(const Shape& s, Config c, Real v, Real mu) {
  Outcome o = outcome(std::string("shape_") + config_name(c), parameter(s, v, mu));
  const Feature corner = sharpest_corner(s.mesh), face = longest_face(s.mesh);
  const Feature& fa = c == Config::edge_on_edge ? face : corner;
  const Feature& fb = c == Config::corner_on_corner ? corner : face;
  Model m;
  m.materials = {LinearElastic{}};
  const Index a = add_pointed(m, s, fa, 1, 0, v / 2, 0);
  const Index b = add_pointed(m, s, fb, -1, 0, -v / 2, 0);
  // B just clear of A's extreme x, its feature at the height of A's.
  Real ax_max = -1e300, bx_min = 1e300, ax, ay, bx, by;
  for (Index i = m.bodies[a].node_begin; i < m.bodies[a].node_end; ++i) ax_max = std::max(ax_max, m.nodes.x[i]);
  for (Index i = m.bodies[b].node_begin; i < m.bodies[b].node_end; ++i) bx_min = std::min(bx_min, m.nodes.x[i]);
  feature_point(m, a, fa, ax, ay);
  feature_point(m, b, fb, bx, by);
  const Real gap = start_clearance();
  translate(m, b, ax_max + gap - bx_min, ay - by);
  ExplicitSolver solver(m, one_thread(), friction_settings(mu));
  const ContactLog log = drive_through_contact(o, m, solver, approach_time(v) + kContactCap);
  Real vax = 0, vay = 0, vbx = 0, vby = 0;
  if (o.stable) {
    solver.body_mean_velocity(a, vax, vay);
    solver.body_mean_velocity(b, vbx, vby);
  }
  // > 0: apart (the head-on restitution). feature_lead_m: how far either
  // grain reaches beyond its feature towards the other (0: the feature leads).
  const Real lead = std::max(ax_max - ax, bx - bx_min);
  char lead_json[64];
  std::snprintf(lead_json, sizeof lead_json, ",\"feature_lead_m\":%.3e", lead);
  o.extra = log_json(log, (vbx - vax) / v) + lead_json;
  return o;
}

// One grain's sharpest corner driven at v into the 45 degree flank of a
// rigid wall's asperity, along the flank's normal; the wall at rest.
Outcome asperity_case(const Shape& s, Real v, Real mu) {
  Outcome o = outcome("shape_corner_on_asperity", parameter(s, v, mu));
  const Real r = std::sqrt(kArea / kPi);                 // the builder's default: equal-area radius
  const Real nx = -std::sqrt(0.5), ny = std::sqrt(0.5);  // flank normal, up the approach side
  const Feature corner = sharpest_corner(s.mesh);
  Model m;
  m.materials = {LinearElastic{}};
  const Index g = add_pointed(m, s, corner, -nx, -ny, -v * nx, -v * ny);
  const Real gap = start_clearance();
  Real cx, cy;
  feature_point(m, g, corner, cx, cy);
  translate(m, g, (r + gap) * nx - cx, (r + gap) * ny - cy);
  RigidWall w;
  w.name = "bottom";
  w.nx = 0;
  w.ny = 1;
  w.asperity_radius = r;
  w.asperity_s = {0.0};  // centred on the origin
  w.group = 1;
  m.walls = {w};
  Real y_min = 1e300;  // the grain must clear the flat wall beside the asperity
  for (Index i = m.bodies[g].node_begin; i < m.bodies[g].node_end; ++i) y_min = std::min(y_min, m.nodes.y[i]);
  ExplicitSolver solver(m, one_thread(), friction_settings(mu));
  const ContactLog log = drive_through_contact(o, m, solver, approach_time(v) + kContactCap);
  Real vx = 0, vy = 0;
  if (o.stable) solver.body_mean_velocity(g, vx, vy);
  char floor_json[64];
  std::snprintf(floor_json, sizeof floor_json, ",\"floor_clearance_m\":%.3e", y_min);
  o.extra = log_json(log, (vx * nx + vy * ny) / v) + floor_json;
  return o;
}

}  // namespace

std::vector<Outcome> shape_contact_cases() {
  std::vector<Outcome> all;
  for (const Shape& s : scene_shapes())
    for (Config c :
         {Config::corner_on_face, Config::corner_on_corner, Config::edge_on_edge, Config::corner_on_asperity})
      for (Real v : {0.01, 0.1, 1.0, 10.0})
        for (Real mu : {0.0, 0.5, 1.0})
          all.push_back(c == Config::corner_on_asperity ? asperity_case(s, v, mu) : pair_case(s, c, v, mu));
  return all;
}

}  // namespace granfem::bench
