// The local refinement (refine.hpp) and the budget's portfolio that uses it: never less
// strict than the start, never a worse plan for a larger budget, the same result for a
// seed whatever the thread count (with restarts: Planner.ThreadCountDoesNotChangeTheResult,
// which refines as every default plan does), and the paper configuration untouched.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"
#include "hhpso/refine.hpp"
#include "hhpso/search.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

PlannerOptions unrefined(std::uint64_t seed) {
  PlannerOptions o;
  o.seed = seed;
  o.refine.enabled = false;
  return o;
}

// A refinement of `start` on scenario s in a fresh search seeded `seed`.
Result refined(const Scenario& s, const Result& start, std::uint64_t seed, long evaluations) {
  const PlannerOptions o = unrefined(seed);
  const SearchProblems problems(s, o);
  Search search(problems.search(), problems.report(), o);
  search.reset(seed);
  Refiner refiner(search.dimension(), o.refine);
  return refine_result(search, refiner, start, evaluations, Search::Clock::time_point::max(), true);
}

bool same_plan(const Result& a, const Result& b) {
  return a.fitness() == b.fitness() && a.evaluations == b.evaluations && a.waypoints == b.waypoints;
}

}  // namespace

TEST(Refine, FromAStrictPlanStaysStrictAndNeverRaisesF) {
  for (int k = 1; k <= 4; ++k) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const Result start = plan(paper(k), unrefined(seed));
      const Result r = refined(paper(k), start, seed, 3000);
      EXPECT_GE(r.strict_success(), start.strict_success()) << "scenario " << k << " seed " << seed;
      if (start.strict_success()) EXPECT_LE(r.fitness(), start.fitness()) << "scenario " << k;
      // What it returns is what the full evaluation says of its waypoints.
      EXPECT_EQ(CostModel(paper(k)).evaluate(r.waypoints).strict_success, r.strict_success());
    }
  }
}

TEST(Refine, FromAnyPointNeverReturnsAWorsePlan) {
  // Uniform points of scenario 4: mostly not strict; the refinement either makes them strict
  // or returns a plan no worse (better_result) than the start.
  const Scenario& s = paper(4);
  const Problem p(s);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::VectorXd xi(p.dimension());
    for (int d = 0; d < p.dimension(); ++d)
      xi[d] = p.lower()[d] + (p.upper()[d] - p.lower()[d]) * std::uniform_real_distribution<double>(0, 1)(rng);
    const Result start = make_result(p, xi.data(), "hhpso", 0);
    const Result r = refined(s, start, trial, 2000);
    EXPECT_FALSE(better_result(start, r)) << trial;
    EXPECT_GE(r.strict_success(), start.strict_success()) << trial;
  }
}

TEST(Refine, IsDeterministicForASeed) {
  const Result start = plan(paper(3), unrefined(2));
  EXPECT_TRUE(same_plan(refined(paper(3), start, 5, 2000), refined(paper(3), start, 5, 2000)));
}

TEST(Refine, TheDefaultsRefineEveryRunWithinTheirEvaluations) {
  PlannerOptions o;
  o.seed = 1;
  const Result r = plan(paper(4), o);
  const Result base = plan(paper(4), unrefined(1));
  EXPECT_TRUE(r.strict_success());
  EXPECT_LE(r.fitness(), base.fitness());
  EXPECT_GT(r.evaluations, base.evaluations);
  // Each refinement within its evaluations, + the strict checks.
  EXPECT_LE(r.evaluations, base.evaluations + o.refine.evaluations +
                               o.resolution.unbudgeted_doublings * o.resolution.evaluations + 16);
}

TEST(Resolution, FinerResolutionsNeverLoseToTheFirst) {
  for (int k = 1; k <= 4; ++k) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      PlannerOptions o;
      o.seed = seed;
      o.resolution.doublings = 0;
      const Result coarse = plan(paper(k), o);
      o.resolution.doublings = 2;
      o.resolution.unbudgeted_doublings = 2;
      const Result fine = plan(paper(k), o);
      EXPECT_GE(fine.strict_success(), coarse.strict_success()) << k << " " << seed;
      EXPECT_LE(fine.fitness(), coarse.fitness()) << k << " " << seed;
      const Eigen::Index m = fine.control_points.rows();
      EXPECT_TRUE(m == 6 || m == 9 || m == 15) << m;
      // The plan is the scenario's own evaluation of its control polygon, whatever its size.
      const Problem p(paper(k), ProblemOptions{35, static_cast<int>(m) - 2});
      EXPECT_LT((p.spline().evaluate(fine.control_points) - fine.waypoints).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(Resolution, NoFinerResolutionAboveTheCap) {
  PlannerOptions o;
  o.evaluation_budget = 8000;
  EXPECT_EQ(plan(paper(2), o).control_points.rows(), 15);  // 13 decision points won here
  o.resolution.max_control_points = 12;                    // 4 -> 7, not 13
  const Result r = plan(paper(2), o);
  EXPECT_TRUE(r.control_points.rows() == 6 || r.control_points.rows() == 9) << r.control_points.rows();
  o.resolution.max_control_points = 0;
  EXPECT_THROW(o.validate(), InvalidInput);
}

TEST(Refine, SwarmRunsRefineTheBestOfThemAndCountEveryEvaluation) {
  PlannerOptions o;
  o.refine.swarm_runs = 3;
  const Result three = plan(paper(2), o);
  // Three swarm runs, one refinement of at most its evaluations (and its few checks).
  const long swarms = 3 * o.matched_evaluations();
  EXPECT_GT(three.evaluations, swarms);
  EXPECT_LE(three.evaluations, swarms + o.refine.evaluations + 100);
  EXPECT_TRUE(three.strict_success());
  o.refine.swarm_runs = 0;
  EXPECT_THROW(o.validate(), InvalidInput);
}

TEST(Portfolio, ALargerEvaluationBudgetIsNeverWorse) {
  for (int k : {1, 4}) {
    for (std::uint64_t seed = 0; seed < 2; ++seed) {
      PlannerOptions o;
      o.seed = seed;
      Result prev;
      bool first = true;
      for (long budget : {1500L, 4000L, 10000L, 25000L}) {
        o.evaluation_budget = budget;
        const Result r = plan(paper(k), o);
        EXPECT_LE(r.evaluations, budget + budget / 10) << budget;
        if (!first) {
          EXPECT_GE(r.strict_success(), prev.strict_success()) << "scenario " << k << " budget " << budget;
          if (r.strict_success() == prev.strict_success())
            EXPECT_LE(r.fitness(), prev.fitness()) << "scenario " << k << " budget " << budget;
        }
        prev = r;
        first = false;
      }
    }
  }
}

TEST(Portfolio, AnEvaluationBudgetGivesTheSamePlanOnAnyThreadCount) {
  PlannerOptions o;
  o.seed = 2;
  o.evaluation_budget = 8000;
  const Result one = plan(paper(4), o);
  o.threads = 4;
  EXPECT_TRUE(same_plan(one, plan(paper(4), o)));
}

// The paper configuration's plans as they were before the refinement and the portfolio
// existed (commit 2840ef5): fitness to the last bit and evaluation count.
TEST(Paper, PlansAreUnchangedBitForBit) {
  struct Golden {
    int scenario;
    const char* algorithm;
    std::uint64_t seed;
    double fitness;
    long evaluations;
  };
  const std::vector<Golden> golden = {
#include "paper_golden.inc"
  };
  ASSERT_FALSE(golden.empty());
  for (const Golden& g : golden) {
    const Result r = plan(paper(g.scenario), [&] {
      PlannerOptions o = PlannerOptions::paper(g.algorithm);
      o.seed = g.seed;
      return o;
    }());
    EXPECT_EQ(r.fitness(), g.fitness) << g.scenario << " " << g.algorithm << " " << g.seed;
    EXPECT_EQ(r.evaluations, g.evaluations) << g.scenario << " " << g.algorithm << " " << g.seed;
  }
}
