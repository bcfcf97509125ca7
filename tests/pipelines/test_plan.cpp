// The plan's schedules and skip list (the skipping itself is proven by
// counters in test_cli_runs.cpp; these check the rules that feed it).
#include <gtest/gtest.h>

#include "pipelines/run/plan.hpp"

using namespace granfem;
using namespace granfem::run;

namespace {
bool skipped(const Plan& p, const std::string& what) {
  for (const auto& s : p.skipped)
    if (s.what == what) return true;
  return false;
}
}  // namespace

TEST(Plan, StepOfTimeLandsDecimalMultiplesOnTheirStep) {
  EXPECT_EQ(step_of_time(0.0, 1e-7), 0);
  EXPECT_EQ(step_of_time(1e-3, 1e-7), 10000);  // 1e-3 / 1e-7 is 9999.999999999998 in doubles
  EXPECT_EQ(step_of_time(1.00001e-3, 1e-7), 10001);
}

TEST(Plan, NothingRequestedSkipsEverything) {
  config::RunConfig c = config::default_run_config();
  c.solver.t_end = 1e-4;
  const Plan p = make_plan(c, 1e-7, -1, true);
  EXPECT_EQ(p.last_step, 1000);
  EXPECT_FALSE(p.any_frames);
  EXPECT_FALSE(p.needs_gl());
  EXPECT_FALSE(p.encoder);
  for (const char* w : {"frames", "von Mises field", "contact pair forces", "GL context", "movie encoder"})
    EXPECT_TRUE(skipped(p, w)) << w;
  for (Step s = 0; s <= p.last_step; ++s) EXPECT_FALSE(p.frame_due(s));
}

TEST(Plan, FringesAtTimesAndEndOnlyThere) {
  config::RunConfig c = config::default_run_config();
  c.solver.t_end = 1e-4;
  c.outputs.fringes.enabled = true;
  c.outputs.fringes.times = {2e-5, 5e-5};
  const Plan p = make_plan(c, 1e-7, -1, true);
  Step n = 0;
  for (Step s = 0; s <= p.last_step; ++s) n += p.frame_due(s);
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(p.frame_due(200) && p.frame_due(500) && p.frame_due(1000));
  EXPECT_TRUE(p.von_mises_field_due(500));
  EXPECT_FALSE(p.chains_due(500, c.outputs));  // no force chains asked for
  EXPECT_TRUE(skipped(p, "contact pair forces"));
  EXPECT_TRUE(p.render_images);
  EXPECT_FALSE(p.encoder);
}

TEST(Plan, ProfilesOnlyInsideTheirWindow) {
  config::RunConfig c = config::default_run_config();
  c.solver.t_end = 1e-4;
  c.outputs.profiles.enabled = true;
  c.outputs.profiles.from = 6e-5;
  c.outputs.profiles.to = 8e-5;
  c.outputs.profiles.every = 1e-5;
  const Plan p = make_plan(c, 1e-7, -1, true);
  std::vector<Step> due;
  for (Step s = 0; s <= p.last_step; ++s)
    if (p.profiles.due(s, p.last_step)) due.push_back(s);
  EXPECT_EQ(due, (std::vector<Step>{600, 700, 800}));
}

// next_due must agree with due(): the first step after s where due() holds
// (jumps between contacts stop there, so a wrong answer skips an output).
// Checked against a brute-force scan over every kind of rule.
TEST(Plan, NextDueIsTheFirstDueStepAfter) {
  run::Schedule a;
  a.active = true;
  a.interval = 7;
  a.from = 10;
  a.to = 60;
  a.steps = {3, 12, 61, 95};
  a.at_end = true;
  run::Schedule off;  // inactive: never due
  off.interval = 5;
  const Step last = 100;
  for (const run::Schedule* sc : {&a, &off})
    for (Step s = -1; s <= last; ++s) {
      Step expect = -1;
      for (Step k = s + 1; k <= last && expect < 0; ++k)
        if (sc->due(k, last)) expect = k;
      EXPECT_EQ(sc->next_due(s, last), expect) << "after step " << s;
    }
}

TEST(Plan, StepsLimitEndsTheRunAndKeepsEndOutputs) {
  config::RunConfig c = config::default_run_config();
  c.solver.t_end = 1e-3;
  c.outputs.movie.enabled = true;
  c.outputs.movie.frames = 5;
  const Plan p = make_plan(c, 1e-7, 40, true);
  EXPECT_EQ(p.last_step, 40);
  EXPECT_TRUE(p.movie.due(40, 40));
  EXPECT_TRUE(p.movie.due(0, 40));
  EXPECT_TRUE(p.encoder);
  const Plan q = make_plan(c, 1e-7, 40, false);  // no render available: listed
  EXPECT_FALSE(q.encoder);
  EXPECT_TRUE(skipped(q, "render stage"));
}
