// GA: plans every built-in scenario in both modes, deterministically; elitism keeps the best.
#include <gtest/gtest.h>

#include "baseline_helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

using namespace hhpso;
using namespace hhpso_test;

TEST(Ga, PlansEveryBuiltInScenarioInBothModes) { expect_plans_every_scenario("ga"); }

TEST(Ga, DeterministicPerSeedAndThreadCount) { expect_deterministic("ga"); }

TEST(Ga, ElitesAreKeptAndNotReEvaluated) {
  PlannerOptions o = PlannerOptions::paper("ga");
  const Problem p(paper(3), o.problem);
  Ga ga(p, o.ga, o.context());
  EXPECT_EQ(ga.elites(), 3);  // fr = 10 % of 30
  Search search(p, p, o);
  search.reset(7);
  const double r = 10.0;  // a fixed penalty: the best can only improve
  ga.initialize(search, r);
  double best = ga.best().f + r * ga.best().cv;
  for (int g = 1; g <= 10; ++g) {
    ga.step(search, g / 10.0, r);
    const double now = ga.best().f + r * ga.best().cv;
    EXPECT_LE(now, best);
    best = now;
  }
  EXPECT_EQ(search.evaluations(), 30 + 10 * 27);
  EXPECT_EQ(plan(paper(2), o).evaluations, 30 + 25 * 27);
}

TEST(Ga, BadOptionsNameTheField) {
  PlannerOptions o;
  o.ga.mutation = 2;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("ga.mutation must be"), std::string::npos) << e.what();
  }
  o = PlannerOptions{};
  o.ga.elite_percent = 101;
  EXPECT_THROW(o.validate(), InvalidInput);
}
