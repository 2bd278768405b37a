// mWPS: plans every built-in scenario in both modes, deterministically; it spends HHPSO's
// number of fitness evaluations, and its lead wolf is the pack's best.
#include <gtest/gtest.h>

#include "baseline_helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

using namespace hhpso;
using namespace hhpso_test;

TEST(Mwps, PlansEveryBuiltInScenarioInBothModes) { expect_plans_every_scenario("mwps"); }

TEST(Mwps, DeterministicPerSeedAndThreadCount) { expect_deterministic("mwps"); }

TEST(Mwps, SpendsHhpsosEvaluations) {
  PlannerOptions o = PlannerOptions::paper("mwps");
  EXPECT_EQ(o.matched_evaluations(), 1294);
  // HHPSO as published spends exactly that many (no archives, checks or repair).
  PlannerOptions h = PlannerOptions::paper("hhpso");
  EXPECT_EQ(plan(paper(3), h).evaluations, 1294);
  const Result r = plan(paper(3), o);
  EXPECT_LE(r.evaluations, 1294);
  EXPECT_GT(r.evaluations, 1294 - o.mwps.directions);
}

TEST(Mwps, LeadIsTheBestOfThePack) {
  PlannerOptions o = PlannerOptions::paper("mwps");
  const Problem p(paper(4), o.problem);
  Mwps mwps(p, o.mwps, o.context());
  EXPECT_NEAR(mwps.evaluations_per_step(), (1294.0 - 30) / 25, 1e-12);
  Search search(p, p, o);
  search.reset(2);
  const double r = 10.0;
  mwps.initialize(search, r);
  double lead = mwps.best().f + r * mwps.best().cv;
  for (int g = 1; g <= 25; ++g) {
    mwps.step(search, g / 25.0, r);
    const BestPoint b = mwps.best();
    const double now = b.f + r * b.cv;
    EXPECT_LE(now, lead);  // under a fixed penalty the lead never gets worse
    lead = now;
    double f, cv;
    search.evaluate(b.x, f, cv);  // the lead's values are its own
    EXPECT_EQ(f, b.f);
    EXPECT_EQ(cv, b.cv);
  }
}

TEST(Mwps, BadOptionsNameTheField) {
  PlannerOptions o;
  o.mwps.scouts = -1;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("mwps.scouts must be"), std::string::npos) << e.what();
  }
}
