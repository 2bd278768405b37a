// CIPDE: plans every built-in scenario in both modes, deterministically; its guide is the
// rank-weighted collective vector of the m best.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "baseline_helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

using namespace hhpso;
using namespace hhpso_test;

TEST(Cipde, PlansEveryBuiltInScenarioInBothModes) { expect_plans_every_scenario("cipde"); }

TEST(Cipde, DeterministicPerSeedAndThreadCount) { expect_deterministic("cipde"); }

TEST(Cipde, CollectiveVectorOfTheMBest) {
  PlannerOptions o = PlannerOptions::paper("cipde");
  const Problem p(paper(2), o.problem);
  Cipde cipde(p, o.cipde, o.context());
  EXPECT_EQ(cipde.mu_f(), 0.7);
  EXPECT_EQ(cipde.mu_cr(), 0.5);
  Search search(p, p, o);
  search.reset(9);
  const double r = 0.4;
  cipde.initialize(search, r);
  for (int g = 0; g < 3; ++g) {
    const AdaptiveDe::Matrix x = cipde.population();
    const Eigen::VectorXd f = cipde.objectives(), cv = cipde.constraint_values();
    std::vector<int> order(x.rows());
    for (int k = 0; k < x.rows(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return search.better(f[a], cv[a], f[b], cv[b], r); });
    // m = 3: weights 3/6, 2/6, 1/6 from the best down.
    const Eigen::VectorXd expected =
        (3.0 * x.row(order[0]) + 2.0 * x.row(order[1]) + 1.0 * x.row(order[2])).transpose() / 6.0;
    cipde.step(search, (g + 1) / 25.0, r);
    EXPECT_LT((cipde.collective() - expected).norm(), 1e-9);
  }
}

TEST(Cipde, BadOptionsNameTheField) {
  PlannerOptions o;
  o.cipde.collective = 0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cipde.collective must be"), std::string::npos) << e.what();
  }
}
