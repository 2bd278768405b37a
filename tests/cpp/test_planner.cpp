// plan(): determinism, restarts on threads, time budgets, planning every built-in scenario
// with every algorithm, the ablations as pieces of one loop, and bad options.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

void expect_same_plan(const Result& a, const Result& b) {
  EXPECT_EQ(a.waypoints, b.waypoints);
  EXPECT_EQ(a.control_points, b.control_points);
  EXPECT_EQ(a.fitness(), b.fitness());
  EXPECT_EQ(a.history_fitness, b.history_fitness);
  EXPECT_EQ(a.history_constraint_value, b.history_constraint_value);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.restart, b.restart);
}

}  // namespace

TEST(Planner, SameSeedSameResult) {
  for (const std::string alg : {"hhpso", "heuristic-pso", "hybrid-pso"}) {
    PlannerOptions o;
    o.algorithm = alg;
    o.seed = 17;
    const Result a = plan(paper(4), o);
    const Result b = plan(paper(4), o);
    expect_same_plan(a, b);
    o.seed = 18;
    const Result c = plan(paper(4), o);
    EXPECT_NE(a.waypoints, c.waypoints) << alg;
  }
}

TEST(Planner, ThreadCountDoesNotChangeTheResult) {
  PlannerOptions o;
  o.seed = 3;
  o.restarts = 5;
  o.threads = 1;
  const Result one = plan(paper(3), o);
  o.threads = 2;
  const Result two = plan(paper(3), o);
  o.threads = 5;
  const Result five = plan(paper(3), o);
  expect_same_plan(one, two);
  expect_same_plan(one, five);
  EXPECT_EQ(one.seed, 3u);
  // The winner is one of the restarts' own runs, and all restarts' evaluations count.
  PlannerOptions single = o;
  single.restarts = 1;
  single.threads = 1;
  EXPECT_GT(one.evaluations, plan(paper(3), single).evaluations * 4);
}

TEST(Planner, RestartsNeverDoWorseThanTheirFirstRun) {
  PlannerOptions o = PlannerOptions::paper();
  o.seed = 11;
  o.iterations = 8;
  const Result first = [&] {
    const Problem p(paper(4), o.problem);
    Search search(p, p, o);
    Pso opt(p, o.pso, o.context());
    return search.run(opt, restart_seed(11, 0));
  }();
  o.restarts = 4;
  const Result best = plan(paper(4), o);
  EXPECT_FALSE(better_result(first, best));
}

TEST(Planner, EveryAlgorithmPlansEveryBuiltInScenario) {
  for (int k = 1; k <= 4; ++k) {
    for (const std::string& name : algorithm_names()) {
      PlannerOptions o;
      o.algorithm = name;
      o.seed = 0;
      const Result r = plan(paper(k), o);
      const Scenario& s = paper(k);
      EXPECT_EQ(r.algorithm, name);
      EXPECT_EQ(r.scenario, s.name);
      ASSERT_EQ(r.waypoints.rows(), 35);
      // The refinement's finer resolution doubles the polygon: k + 2 → 2k + 1 points.
      const Eigen::Index m = r.control_points.rows(), k = o.problem.control_points;
      ASSERT_TRUE(m == k + 2 || m == 2 * k + 1) << m;
      EXPECT_EQ(Vector3(r.waypoints.row(0).transpose()), s.start);
      EXPECT_LT((Vector3(r.waypoints.row(34).transpose()) - s.goal).norm(), 1e-9);
      EXPECT_TRUE(std::isfinite(r.fitness()));
      EXPECT_EQ(r.iterations, 25);
      EXPECT_EQ(r.history_fitness.size(), 25u);
      EXPECT_EQ(r.history_constraint_value.size(), 25u);
      // The GA spends the fewest: N − 3 elites a generation.
      EXPECT_GE(r.evaluations, 30 + 25 * 27);
      // The reported evaluation is the scenario's own.
      const Evaluation e = CostModel(s).evaluate(r.waypoints);
      EXPECT_EQ(e.constraint_value, r.evaluation.constraint_value);
      EXPECT_EQ(e.strict_success, r.evaluation.strict_success);
      if (o.algorithm == "hhpso") {
        EXPECT_TRUE(r.success()) << "scenario " << k;
        EXPECT_TRUE(r.strict_success()) << "scenario " << k;
      }
    }
  }
}

TEST(Planner, AblationsAreTheSameLoopWithPiecesOff) {
  PlannerOptions o = PlannerOptions::paper("heuristic-pso");
  const Result h = plan(paper(2), o);
  EXPECT_EQ(h.evaluations, 30 + 25 * 30);  // no mutation, no injection: N per iteration
  o.algorithm = "hhpso";
  o.pso.mutation = false;
  o.pso.injection = false;
  o.pso.penalty_schedule = false;
  expect_same_plan(plan(paper(2), o), h);  // HHPSO with the hybrid operators off
  o = PlannerOptions::paper("hhpso");
  o.pso.injection = false;
  EXPECT_EQ(plan(paper(2), o).evaluations, 30 + 25 * (30 + 15));  // + mutation of 15
}

TEST(Planner, HistoryMatchesTheResultInThePaperConfiguration) {
  PlannerOptions o = PlannerOptions::paper();
  o.seed = 4;
  const Result r = plan(paper(4), o);
  ASSERT_EQ(r.history_fitness.size(), 25u);
  EXPECT_DOUBLE_EQ(r.history_fitness.back(), r.fitness());
  EXPECT_DOUBLE_EQ(r.history_constraint_value.back(), r.evaluation.constraint_value);
}

TEST(Planner, TimeBudgetIteratesUntilTimeIsUp) {
  PlannerOptions o;
  o.time_budget_ms = 30;
  o.seed = 1;
  const Result r = plan(paper(4), o);
  EXPECT_GE(r.iterations, 1);
  EXPECT_EQ(r.history_fitness.size(), static_cast<std::size_t>(r.iterations));
  EXPECT_TRUE(std::isfinite(r.fitness()));
  EXPECT_EQ(r.waypoints.rows(), 35);
  o.restarts = 3;
  o.threads = 2;
  const Result k = plan(paper(4), o);
  EXPECT_GE(k.iterations, 1);
}

TEST(Planner, BadOptionsAreInvalidInput) {
  PlannerOptions o;
  o.particles = 0;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  o = PlannerOptions{};
  o.problem.waypoints = 2;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  o = PlannerOptions{};
  o.threads = 0;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  const Problem p(paper(1));
  o = PlannerOptions{};
  o.iterations = -1;
  EXPECT_THROW(Search(p, p, o), InvalidInput);
  EXPECT_THROW(Pso(p, o.pso, o.context()), InvalidInput);
}

TEST(Planner, SmallSwarmsWork) {
  for (int n : {1, 2, 3})
    for (const std::string& name : algorithm_names()) {
      PlannerOptions o;
      o.algorithm = name;
      o.particles = n;  // the default first injection is half the swarm
      o.iterations = 3;
      EXPECT_DOUBLE_EQ(o.first_injection_count(), n / 2.0);
      const Result r = plan(paper(2), o);
      EXPECT_EQ(r.waypoints.rows(), 35) << name << " with " << n;
    }
}

TEST(Restarts, SeedsAreDistinctAndStable) {
  std::set<std::uint64_t> seen;
  for (int k = 0; k < 100; ++k) seen.insert(restart_seed(7, k));
  EXPECT_EQ(seen.size(), 100u);
  EXPECT_EQ(restart_seed(7, 3), restart_seed(7, 3));
  EXPECT_NE(restart_seed(7, 0), restart_seed(8, 0));
}

TEST(Restarts, TheBestWinsWhateverTheThreads) {
  auto run = [](int k) {
    Result r;
    r.evaluation.objective = 10.0 - (k * 7) % 5;  // best objective at k = 2 (7·2 % 5 = 4)
    r.evaluation.success = true;
    r.evaluation.strict_success = k != 2 && k % 2 == 0;  // k = 0, 4, 6: strict
    r.evaluations = 100;
    return r;
  };
  for (int threads : {1, 2, 3, 8}) {
    const Result best = run_restarts(7, threads, run);
    // Strict success ranks first: among k = 0, 4, 6 the objectives are 10, 7, 8 → k = 4.
    EXPECT_EQ(best.restart, 4) << threads;
    EXPECT_EQ(best.evaluations, 700);
  }
  EXPECT_THROW(run_restarts(3, 2,
                            [](int k) -> Result {
                              if (k == 1) throw InvalidInput("boom");
                              return Result{};
                            }),
               InvalidInput);
}

TEST(Planner, ARaisedCancelTokenStopsThePlan) {
  PlannerOptions o;
  auto token = std::make_shared<CancelToken>();
  o.cancel = token;
  EXPECT_NO_THROW(plan(paper(1), o));  // not raised: plans as usual
  token->cancel();
  EXPECT_THROW(plan(paper(1), o), Cancelled);
  // Raised from another thread during a long plan (a one-minute budget, many restarts).
  auto late = std::make_shared<CancelToken>();
  o.cancel = late;
  o.time_budget_ms = 60000;
  o.restarts = 4;
  o.threads = 2;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    late->cancel();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(plan(paper(4), o), Cancelled);
  stopper.join();
  // Well before the budget (a generous bound: the point is that it did not run a minute).
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(30));
}

TEST(Planner, TheBudgetHoldsAcrossManyRestarts) {
  PlannerOptions o;
  o.time_budget_ms = 20;
  o.restarts = 10000;
  const Result r = plan(paper(4), o);
  // Ten thousand full runs would be over ten million evaluations; restarts whose share of
  // the budget is gone are not run.
  EXPECT_LT(r.evaluations, 1000L * 1294);
  EXPECT_TRUE(std::isfinite(r.fitness()));
}

TEST(Planner, OptionsHaveUpperLimits) {
  PlannerOptions o;
  o.problem.waypoints = 1000000;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  o = PlannerOptions{};
  o.restarts = Limits::kMaxRestarts + 1;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = PlannerOptions{};
  o.time_budget_ms = 1e300;
  EXPECT_THROW(o.validate(), InvalidInput);
}

TEST(Planner, ALeadInTurnsThePlanAtTheStart) {
  // Arriving at the start heading south-east while the goal lies north-east: a plan made
  // without the lead-in leaves straight for the goal, a 90° turn at the junction; with it the
  // plan bends so that the turn stays within θ_max.
  const Scenario s = flat_world();
  const Points lead_in =
      points({{s.start.x() - 6, s.start.y() + 6, s.start.z()}, {s.start.x() - 3, s.start.y() + 3, s.start.z()}});
  PlannerOptions o;
  o.seed = 4;
  const Result plain = plan(s, o);
  const CostModel model(s);
  EXPECT_GT(model.evaluate(plain.waypoints, lead_in).g3_turn, deg(30));
  o.problem.lead_in = lead_in;
  const Result led = plan(s, o);
  EXPECT_TRUE(led.evaluation.strict_success);
  EXPECT_LE(led.evaluation.g3_turn, 0.0);
  const Evaluation again = model.evaluate(led.waypoints, lead_in);
  EXPECT_EQ(again.g3_turn, led.evaluation.g3_turn);
  EXPECT_TRUE(again.strict_success);
}
