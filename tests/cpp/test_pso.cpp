// The PSO loop of HHPSO and its ablations: the injection decay, the mutation and injection
// operators and the moves, driven one piece at a time inside a Search.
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

Problem make_problem(const Scenario& s, const PlannerOptions& o) { return Problem(s, o.problem); }

// A PSO inside its search layer, as Search::run drives it.
struct PsoRun {
  Search search;
  Pso pso;
  int iterations;
  PsoRun(const Problem& p, const PlannerOptions& o)
      : search(p, p, o), pso(p, o.decided().pso, o.context()), iterations(o.iterations) {}
  void initialize(std::uint64_t seed) {
    search.reset(seed);
    pso.initialize(search, scheduled_penalty(1.0 / iterations, pso.penalty_schedule()));
  }
  bool better(double fa, double cva, double fb, double cvb, double r) const {
    return search.better(fa, cva, fb, cvb, r);
  }
  const Swarm& swarm() const { return pso.swarm(); }
};

}  // namespace

TEST(Pso, InjectionDecayOfEq33) {
  PlannerOptions o;
  o.pso.first_injection = 12;
  o.pso.injection_decay = 0.8;
  const Problem p = make_problem(paper(1), o);
  const Pso opt(p, o.decided().pso, o.context());
  for (int alpha = 1; alpha <= 25; ++alpha)
    EXPECT_NEAR(opt.injection_count(alpha / 25.0), 12 * std::pow(0.8, alpha - 1), 1e-12);
  o.algorithm = "heuristic-pso";
  const Pso none(p, o.decided().pso, o.context());
  EXPECT_EQ(none.injection_count(0.04), 0.0);
}

TEST(Pso, MutationNeverMakesAParticleWorse) {
  for (bool ff : {false, true}) {
    PlannerOptions o = ff ? PlannerOptions{} : PlannerOptions::paper();
    o.pso.cauchy_scale = 5.0;
    const Problem p = make_problem(paper(4), o);
    PsoRun opt(p, o);
    int accepted_total = 0;
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      opt.initialize(seed);
      for (double r : {0.016, 1.0, 10.0}) {
        const Swarm before = opt.swarm();
        std::vector<int> order(before.size());
        for (int k = 0; k < before.size(); ++k) order[k] = k;
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return opt.better(before.f[a], before.cv[a], before.f[b], before.cv[b], r); });
        const int accepted = opt.pso.mutate(opt.search, r);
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
          Search probe(p, p, o);
          probe.evaluate(after.x.row(k).data(), f, cv);
          EXPECT_EQ(f, after.f[k]);
          EXPECT_EQ(cv, after.cv[k]);
        }
        EXPECT_EQ(changed, accepted);
        // The global best is never worse.
        EXPECT_FALSE(opt.better(before.global_f, before.global_cv, after.global_f, after.global_cv, r));
      }
    }
    EXPECT_GT(accepted_total, 0);  // the operator does something
  }
}

TEST(Pso, InjectionKeepsTheBestNOfSwarmAndNewcomers) {
  // Paper configuration: the search values are the problem's own, so the newcomers can be
  // re-drawn here from the same generator state (initialize draws N particles, inject then
  // draws `count` more).
  for (const std::string alg : {"hhpso", "hybrid-pso"}) {
    PlannerOptions o = PlannerOptions::paper(alg);
    const Problem p = make_problem(paper(3), o);
    const HeuristicInitializer init(p, {o.pso.mission_margin, 1.0, 1.0 / 3.0, o.pso.init_clearance_floor});
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      for (int count : {1, 6, 15, 30}) {
        PsoRun opt(p, o);
        opt.initialize(seed);
        const Swarm before = opt.swarm();
        const double r = 0.4;
        std::mt19937_64 rng(seed);
        Eigen::VectorXd xi(p.dimension());
        Problem::Workspace ws(p);
        auto draw = [&] {
          if (o.pieces().heuristic_init) init.sample(rng, xi.data());
          else sample_uniform(p, rng, xi.data());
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
        const int entered = opt.pso.inject(opt.search, count, r);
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
        std::sort(order.begin(), order.end(),
                  [&](int a, int b) { return before.f[a] + r * before.cv[a] < before.f[b] + r * before.cv[b]; });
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

TEST(Pso, MovesStayInTheBoundsAndRespectTheVelocityClamp) {
  PlannerOptions o;
  o.pso.velocity_clamp = 0.05;
  const Problem p = make_problem(paper(4), o);
  PsoRun opt(p, o);
  opt.initialize(3);
  for (int it = 0; it < 10; ++it) {
    const Swarm before = opt.swarm();
    opt.pso.select_global(opt.search, 1.0);
    opt.pso.move(opt.search, 1.0);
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
