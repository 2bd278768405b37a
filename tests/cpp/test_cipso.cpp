// CIPSO: plans every built-in scenario in both modes, deterministically; its chaotic
// logistic-map initialization stays in the bounds.
#include <cmath>

#include <gtest/gtest.h>

#include "baseline_helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

using namespace hhpso;
using namespace hhpso_test;

TEST(Cipso, PlansEveryBuiltInScenarioInBothModes) { expect_plans_every_scenario("cipso"); }

TEST(Cipso, DeterministicPerSeedAndThreadCount) { expect_deterministic("cipso"); }

TEST(Cipso, LogisticMapInitializationInsideTheBounds) {
  PlannerOptions o = PlannerOptions::paper("cipso");
  const Problem p(paper(4), o.problem);
  Cipso cipso(p, o.cipso, o.context());
  Search search(p, p, o);
  search.reset(3);
  cipso.initialize(search, 0.016);
  const auto& x = cipso.positions();
  int chaotic = 0, pairs = 0;
  for (int d = 0; d < p.dimension(); ++d) {
    const double lo = p.lower()[d], range = p.upper()[d] - lo;
    for (int k = 0; k < x.rows(); ++k) {
      EXPECT_GE(x(k, d), lo);
      EXPECT_LE(x(k, d), p.upper()[d]);
      if (k == 0) continue;
      // Particle k continues particle k − 1's chaotic sequence: z_k = 4 z_{k−1} (1 − z_{k−1}).
      const double z0 = (x(k - 1, d) - lo) / range, z1 = (x(k, d) - lo) / range;
      ++pairs;
      chaotic += std::abs(z1 - 4 * z0 * (1 - z0)) < 1e-6;
    }
  }
  EXPECT_EQ(chaotic, pairs);
  EXPECT_EQ(search.evaluations(), 30);
  EXPECT_EQ(plan(paper(1), o).evaluations, 30 + 25 * 30);
}

TEST(Cipso, BadOptionsNameTheField) {
  PlannerOptions o;
  o.cipso.velocity_clamp = 0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cipso.velocity_clamp must be"), std::string::npos) << e.what();
  }
}
