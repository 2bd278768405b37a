// HHPSO: the penalty schedule, the mutation and injection operators, the comparisons,
// determinism, restarts on threads, time budgets and planning every built-in scenario.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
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

const Scenario& paper(int k) {
  static const Scenario s[4] = {generate_scenario(paper_scenario_options(1)),
                                generate_scenario(paper_scenario_options(2)),
                                generate_scenario(paper_scenario_options(3)),
                                generate_scenario(paper_scenario_options(4))};
  return s[k - 1];
}

Problem make_problem(const Scenario& s, const PlannerOptions& o) {
  ProblemOptions po;
  po.waypoints = o.waypoints;
  po.control_points = o.control_points;
  return Problem(s, po);
}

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

TEST(Hhpso, PenaltyScheduleOfEq31) {
  const PlannerOptions o;
  const Problem p = make_problem(paper(1), o);
  const Hhpso opt(p, p, o);
  for (int alpha = 1; alpha <= 25; ++alpha) {
    EXPECT_DOUBLE_EQ(opt.penalty(alpha / 25.0), 10.0 * alpha * alpha / 625.0);
    EXPECT_DOUBLE_EQ(opt.penalty(alpha / 25.0), penalty_factor(alpha, 25));
  }
  EXPECT_DOUBLE_EQ(opt.penalty(1.0), 10.0);
  EXPECT_LT(opt.penalty(0.5), opt.penalty(0.6));  // increasing (eq. 30)
  PlannerOptions fixed = o;
  fixed.penalty_schedule = false;
  const Hhpso plain(p, p, fixed);
  EXPECT_DOUBLE_EQ(plain.penalty(0.04), 10.0);
  EXPECT_DOUBLE_EQ(plain.penalty(1.0), 10.0);
}

TEST(Hhpso, InjectionDecayOfEq33) {
  PlannerOptions o;
  o.first_injection = 12;
  o.injection_decay = 0.8;
  const Problem p = make_problem(paper(1), o);
  const Hhpso opt(p, p, o);
  for (int alpha = 1; alpha <= 25; ++alpha)
    EXPECT_NEAR(opt.injection_count(alpha / 25.0), 12 * std::pow(0.8, alpha - 1), 1e-12);
  o.algorithm = "heuristic-pso";
  const Hhpso none(p, p, o);
  EXPECT_EQ(none.injection_count(0.04), 0.0);
}

TEST(Hhpso, FeasibilityFirstComparison) {
  PlannerOptions o;
  const Problem p = make_problem(paper(1), o);
  o.feasibility_first = true;
  const Hhpso ff(p, p, o);
  EXPECT_TRUE(ff.better(5.0, 0.0, 1.0, 1e-9, 10));   // feasible beats infeasible
  EXPECT_FALSE(ff.better(1.0, 1e-9, 5.0, 0.0, 10));
  EXPECT_TRUE(ff.better(1.0, 0.0, 2.0, 0.0, 10));    // both feasible: objective
  EXPECT_TRUE(ff.better(1.0, 0.1, 1.5, 0.1, 10));    // both infeasible: penalized fitness
  EXPECT_TRUE(ff.better(2.0, 0.1, 1.0, 0.3, 10));
  o.feasibility_first = false;
  const Hhpso pen(p, p, o);
  EXPECT_TRUE(pen.better(1.0, 1e-3, 1.5, 0.0, 10));  // pure penalty: 1.01 < 1.5
}

TEST(Hhpso, MutationNeverMakesAParticleWorse) {
  for (bool ff : {false, true}) {
    PlannerOptions o = ff ? PlannerOptions{} : PlannerOptions::paper();
    o.cauchy_scale = 5.0;
    const Problem p = make_problem(paper(4), o);
    Hhpso opt(p, p, o);
    int accepted_total = 0;
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      opt.initialize(seed);
      for (double r : {0.016, 1.0, 10.0}) {
        const Swarm before = opt.swarm();
        std::vector<int> order(before.size());
        for (int k = 0; k < before.size(); ++k) order[k] = k;
        std::sort(order.begin(), order.end(), [&](int a, int b) {
          return opt.better(before.f[a], before.cv[a], before.f[b], before.cv[b], r);
        });
        const int accepted = opt.mutate(r);
        accepted_total += accepted;
        const Swarm& after = opt.swarm();
        ASSERT_EQ(after.size(), before.size());
        int changed = 0;
        for (int i = 0; i < before.size(); ++i) {
          const int k = order[i];
          const bool moved = after.x.row(k) != before.x.row(k);
          if (i < before.size() - before.size() / 2) {
            EXPECT_FALSE(moved) << "the better half is not mutated";
            continue;
          }
          // Never worse than before; a replaced particle has its velocity reset.
          EXPECT_FALSE(opt.better(before.f[k], before.cv[k], after.f[k], after.cv[k], r));
          if (moved) {
            ++changed;
            EXPECT_TRUE(opt.better(after.f[k], after.cv[k], before.f[k], before.cv[k], r));
            EXPECT_TRUE(after.v.row(k).isZero());
          }
          // The stored values are those of the stored position.
          double f, cv;
          Hhpso probe(p, p, o);
          probe.evaluate(after.x.row(k).data(), f, cv);
          EXPECT_EQ(f, after.f[k]);
          EXPECT_EQ(cv, after.cv[k]);
        }
        EXPECT_EQ(changed, accepted);
        // The global best is never worse.
        EXPECT_FALSE(opt.better(before.global_f, before.global_cv, after.global_f,
                                after.global_cv, r));
      }
    }
    EXPECT_GT(accepted_total, 0);  // the operator does something
  }
}

TEST(Hhpso, InjectionKeepsTheBestNOfSwarmAndNewcomers) {
  // Paper configuration: the search values are the problem's own, so the newcomers can be
  // re-drawn here from the same generator state (initialize draws N particles, inject then
  // draws `count` more).
  for (const char* alg : {"hhpso", "hybrid-pso"}) {
    PlannerOptions o = PlannerOptions::paper(alg);
    const Problem p = make_problem(paper(3), o);
    const HeuristicInitializer init(p, {o.mission_margin, 1.0, 1.0 / 3.0, o.init_clearance_floor});
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      for (int count : {1, 6, 15, 30}) {
        Hhpso opt(p, p, o);
        opt.initialize(seed);
        const Swarm before = opt.swarm();
        const double r = 0.4;
        std::mt19937_64 rng(seed);
        Eigen::VectorXd xi(p.dimension());
        Problem::Workspace ws(p);
        auto draw = [&] {
          if (o.pieces().heuristic_init)
            init.sample(rng, xi.data());
          else
            sample_uniform(p, rng, xi.data());
        };
        for (int k = 0; k < before.size(); ++k) draw();
        std::vector<std::pair<double, double>> all;  // (f, cv) of the union
        for (int k = 0; k < before.size(); ++k) all.emplace_back(before.f[k], before.cv[k]);
        for (int j = 0; j < count; ++j) {
          draw();
          Evaluation e;
          p.evaluate(xi.data(), ws, e);
          all.emplace_back(e.objective, e.constraint_value);
        }
        const int entered = opt.inject(count, r);
        const Swarm& after = opt.swarm();
        ASSERT_EQ(after.size(), before.size());  // population size kept
        EXPECT_GE(entered, 0);
        EXPECT_LE(entered, count);
        // The swarm now holds the best N of the union (as fitness values under r).
        auto fit = [&](const std::pair<double, double>& a) { return a.first + r * a.second; };
        std::vector<double> expected, got;
        for (const auto& a : all) expected.push_back(fit(a));
        std::sort(expected.begin(), expected.end());
        expected.resize(before.size());
        for (int k = 0; k < after.size(); ++k) got.push_back(after.f[k] + r * after.cv[k]);
        std::sort(got.begin(), got.end());
        for (int k = 0; k < after.size(); ++k) EXPECT_DOUBLE_EQ(got[k], expected[k]) << k;
        // The replaced particles were the worst ones; newcomers start at rest with
        // themselves as their personal best.
        std::vector<int> order(before.size());
        for (int k = 0; k < before.size(); ++k) order[k] = k;
        std::sort(order.begin(), order.end(), [&](int a, int b) {
          return before.f[a] + r * before.cv[a] < before.f[b] + r * before.cv[b];
        });
        for (int i = 0; i < before.size(); ++i) {
          const int k = order[i];
          const bool replaced = after.x.row(k) != before.x.row(k);
          EXPECT_EQ(replaced, i >= before.size() - entered) << "rank " << i;
          if (replaced) {
            EXPECT_TRUE(after.v.row(k).isZero());
            EXPECT_EQ(after.best_x.row(k), after.x.row(k));
          }
        }
      }
    }
  }
}

TEST(Hhpso, MovesStayInTheBoundsAndRespectTheVelocityClamp) {
  PlannerOptions o;
  o.velocity_clamp = 0.05;
  const Problem p = make_problem(paper(4), o);
  Hhpso opt(p, p, o);
  opt.initialize(3);
  for (int it = 0; it < 10; ++it) {
    const Swarm before = opt.swarm();
    opt.select_global(1.0);
    opt.move(1.0);
    const Swarm& s = opt.swarm();
    for (int k = 0; k < s.size(); ++k)
      for (int d = 0; d < s.dimension(); ++d) {
        const double range = p.upper()[d] - p.lower()[d];
        EXPECT_GE(s.x(k, d), p.lower()[d]);
        EXPECT_LE(s.x(k, d), p.upper()[d]);
        EXPECT_LE(std::abs(s.v(k, d)), 0.05 * range + 1e-12);
        EXPECT_LE(std::abs(s.x(k, d) - before.x(k, d)), 0.05 * range + 1e-9);
        // Personal bests only improve.
        EXPECT_FALSE(opt.better(before.best_f[k], before.best_cv[k], s.best_f[k], s.best_cv[k], 1.0));
      }
  }
}

TEST(Hhpso, SameSeedSameResult) {
  for (const char* alg : {"hhpso", "heuristic-pso", "hybrid-pso"}) {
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

TEST(Hhpso, ThreadCountDoesNotChangeTheResult) {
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

TEST(Hhpso, RestartsNeverDoWorseThanTheirFirstRun) {
  PlannerOptions o = PlannerOptions::paper();
  o.seed = 11;
  o.iterations = 8;
  const Result first = [&] {
    ProblemOptions po;
    po.control_points = o.control_points;
    const Problem p(paper(4), po);
    Hhpso opt(p, p, o);
    return opt.run(restart_seed(11, 0));
  }();
  o.restarts = 4;
  const Result best = plan(paper(4), o);
  EXPECT_FALSE(better_result(first, best));
}

TEST(Hhpso, EveryAlgorithmPlansEveryBuiltInScenario) {
  for (int k = 1; k <= 4; ++k) {
    for (const std::string& alg : algorithm_names()) {
      PlannerOptions o;
      o.algorithm = alg;
      o.seed = 0;
      const Result r = plan(paper(k), o);
      const Scenario& s = paper(k);
      EXPECT_EQ(r.algorithm, alg);
      EXPECT_EQ(r.scenario, s.name);
      ASSERT_EQ(r.waypoints.rows(), 35);
      ASSERT_EQ(r.control_points.rows(), o.control_points + 2);
      EXPECT_EQ(Vector3(r.waypoints.row(0).transpose()), s.start);
      EXPECT_LT((Vector3(r.waypoints.row(34).transpose()) - s.goal).norm(), 1e-9);
      EXPECT_TRUE(std::isfinite(r.fitness()));
      EXPECT_EQ(r.iterations, 25);
      EXPECT_EQ(r.history_fitness.size(), 25u);
      EXPECT_EQ(r.history_constraint_value.size(), 25u);
      EXPECT_GT(r.evaluations, 30 * 25);
      // The reported evaluation is the scenario's own.
      const Evaluation e = CostModel(s).evaluate(r.waypoints);
      EXPECT_EQ(e.constraint_value, r.evaluation.constraint_value);
      EXPECT_EQ(e.strict_success, r.evaluation.strict_success);
      if (alg == "hhpso") {
        EXPECT_TRUE(r.success()) << "scenario " << k;
        EXPECT_TRUE(r.strict_success()) << "scenario " << k;
      }
    }
  }
}

TEST(Hhpso, AblationsAreTheSameLoopWithPiecesOff) {
  PlannerOptions o = PlannerOptions::paper("heuristic-pso");
  const Result h = plan(paper(2), o);
  EXPECT_EQ(h.evaluations, 30 + 25 * 30);  // no mutation, no injection: N per iteration
  o.algorithm = "hhpso";
  o.mutation = false;
  o.injection = false;
  o.penalty_schedule = false;
  expect_same_plan(plan(paper(2), o), h);  // HHPSO with the hybrid operators off
  o = PlannerOptions::paper("hhpso");
  o.injection = false;
  EXPECT_EQ(plan(paper(2), o).evaluations, 30 + 25 * (30 + 15));  // + mutation of 15
}

TEST(Hhpso, HistoryMatchesTheResultInThePaperConfiguration) {
  PlannerOptions o = PlannerOptions::paper();
  o.seed = 4;
  const Result r = plan(paper(4), o);
  ASSERT_EQ(r.history_fitness.size(), 25u);
  EXPECT_DOUBLE_EQ(r.history_fitness.back(), r.fitness());
  EXPECT_DOUBLE_EQ(r.history_constraint_value.back(), r.evaluation.constraint_value);
}

TEST(Hhpso, TimeBudgetIteratesUntilTimeIsUp) {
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

TEST(Hhpso, BadOptionsAreInvalidInput) {
  PlannerOptions o;
  o.particles = 0;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  o = PlannerOptions{};
  o.algorithm = "ga";
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  o = PlannerOptions{};
  o.waypoints = 2;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  o = PlannerOptions{};
  o.threads = 0;
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
  const Problem p = make_problem(paper(1), PlannerOptions{});
  o = PlannerOptions{};
  o.iterations = -1;
  EXPECT_THROW(Hhpso(p, p, o), InvalidInput);
}

TEST(Hhpso, SmallSwarmsWork) {
  for (int n : {1, 2, 3}) {
    PlannerOptions o;
    o.particles = n;  // the default first injection is half the swarm
    o.iterations = 3;
    EXPECT_DOUBLE_EQ(o.first_injection_count(), n / 2.0);
    const Result r = plan(paper(2), o);
    EXPECT_EQ(r.waypoints.rows(), 35);
  }
}
