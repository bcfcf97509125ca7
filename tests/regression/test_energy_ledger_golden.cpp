// Golden energy-ledger regression of a tiny colliding scene
// (tests/data/regression/tiny_collisions.json; 6 grains, 384 elements, 4000
// steps at 1 thread): every ledger term and the contact figures at the end are
// compared with tests/data/regression/tiny_collisions_golden.json, each with
// its own named tolerance (OpenRadioss ref.extract + test_files.json style).
//
// Regenerate (after an intended change of the physics, say which in the commit):
//   GRANFEM_REGENERATE_GOLDEN=1 build/tests/test_regression_test_energy_ledger_golden
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "pipelines/run/prepare.hpp"
#include "solver/scene/scene_spec.hpp"
#include "solver/time/explicit_solver.hpp"

using nlohmann::json;

namespace {

constexpr granfem::Step n_steps = 4000;
const std::string config_path = std::string(GRANFEM_TEST_DATA_DIR) + "/regression/tiny_collisions.json";
const std::string golden_path = std::string(GRANFEM_TEST_DATA_DIR) + "/regression/tiny_collisions_golden.json";

// Tolerances, relative to the initial total energy E0 (all terms are J/m).
// Roundoff differences (1e-16) between compilers or a reordered sum grow
// through the collisions (a few contacts, ~4000 steps) by orders of magnitude
// but stay far below 1e-7 E0; a change of physics (penalty, friction law,
// damping, hourglass coefficient) moves the terms it touches by percent.
struct Tolerance {
  const char* term;
  double rel_to_e0;
};
constexpr Tolerance tolerances[] = {
    {"kinetic", 1e-7},
    {"internal", 1e-7},
    {"hourglass", 1e-7},
    {"contact", 1e-7},
    {"friction_dissipated", 1e-7},
    {"damping_dissipated", 1e-7},
    {"external_work", 1e-7},
    // The balance error is itself relative; 1e-7 absolute catches a ledger
    // term that stops being accounted (which moves it to ~1e-2 or more).
    {"balance_error", 1e-7},
};

json simulate() {
  auto runs = granfem::run::prepare_runs(config_path, {});
  const granfem::config::RunConfig& c = runs.at(0).config;
  granfem::SceneReport rep;
  granfem::Model model = granfem::build_scene(c.scene, &rep);
  granfem::ExplicitSolver solver(model, c.solver, c.contact);
  solver.set_threads(1);
  for (granfem::Step k = 0; k < n_steps; ++k) solver.step();
  solver.update_energy();
  const granfem::EnergyLedger& l = solver.energy();
  const granfem::ContactStats& cs = solver.contact()->stats();
  return {{"settings",
           {{"steps", solver.step_count()},
            {"dt", solver.dt()},
            {"elements", rep.elements},
            {"particles", rep.particles},
            {"threads", solver.threads()}}},
          {"ledger",
           {{"kinetic", l.kinetic},
            {"internal", l.internal},
            {"hourglass", l.hourglass},
            {"contact", l.contact},
            {"friction_dissipated", l.friction_dissipated},
            {"damping_dissipated", l.damping_dissipated},
            {"external_work", l.external_work},
            {"initial_total", l.initial_total},
            {"balance_error", l.balance_error()}}},
          {"contact", {{"max_active_pairs", cs.max_active_pairs}, {"max_penetration", cs.max_penetration}}}};
}

}  // namespace

TEST(EnergyLedgerGolden, TinyCollidingSceneMatchesGoldenPerTerm) {
  const json now = simulate();
  if (std::getenv("GRANFEM_REGENERATE_GOLDEN")) {
    std::ofstream(golden_path) << now.dump(2) << "\n";
    GTEST_SKIP() << "regenerated " << golden_path;
  }
  std::ifstream in(golden_path);
  ASSERT_TRUE(in) << "no golden file " << golden_path << " (regenerate: see the file comment)";
  const json gold = json::parse(in);
  // The settings the golden depends on (MFEM test_sedov style): a different
  // scene or step would make the comparison meaningless rather than failing.
  EXPECT_EQ(now["settings"]["steps"], gold["settings"]["steps"]);
  EXPECT_EQ(now["settings"]["elements"], gold["settings"]["elements"]);
  EXPECT_EQ(now["settings"]["particles"], gold["settings"]["particles"]);
  EXPECT_EQ(now["settings"]["threads"], 1);
  EXPECT_NEAR(now["settings"]["dt"].get<double>(), gold["settings"]["dt"].get<double>(),
              1e-12 * gold["settings"]["dt"].get<double>());  // the stable step is a closed form of the mesh
  // Validity: the scene really exercises contact and friction.
  ASSERT_GT(gold["contact"]["max_active_pairs"].get<int>(), 0) << "golden scene has no contact: proves nothing";
  ASSERT_GT(gold["ledger"]["friction_dissipated"].get<double>(), 0) << "golden scene has no friction work";
  const double e0 = gold["ledger"]["initial_total"];
  ASSERT_GT(e0, 0);
  for (const auto& t : tolerances)
    EXPECT_NEAR(now["ledger"][t.term].get<double>(), gold["ledger"][t.term].get<double>(),
                t.term == std::string("balance_error") ? t.rel_to_e0 : t.rel_to_e0 * e0)
        << t.term;
  EXPECT_EQ(now["contact"]["max_active_pairs"], gold["contact"]["max_active_pairs"]);
}
