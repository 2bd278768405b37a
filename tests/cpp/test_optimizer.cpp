// The pieces every optimizer shares: options and their validation, bounds handling,
// tightened scenarios, restart seeds and the restart runner.
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/collision.hpp"
#include "hhpso/error.hpp"
#include "hhpso/optimizer.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

// The message of the InvalidInput that validate() throws, or "" if it does not throw.
std::string error_of(const PlannerOptions& o) {
  try {
    o.validate();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PlannerOptions, DefaultsAreThePapersSettings) {
  const PlannerOptions o;
  EXPECT_EQ(o.algorithm, "hhpso");
  EXPECT_EQ(o.particles, 30);
  EXPECT_EQ(o.iterations, 25);
  EXPECT_EQ(o.waypoints, 35);
  EXPECT_EQ(o.w, 1.0);
  EXPECT_EQ(o.c1, 1.5);
  EXPECT_EQ(o.c2, 1.5);
  EXPECT_EQ(o.cauchy_scale, 2.0);
  EXPECT_EQ(o.injection_decay, 0.9);
  EXPECT_NO_THROW(o.validate());
  const PlannerOptions p = PlannerOptions::paper();
  EXPECT_FALSE(p.margins.any());
  EXPECT_FALSE(p.feasibility_first);
  EXPECT_FALSE(p.segment_checks);
  EXPECT_FALSE(p.strict_archive);
  EXPECT_FALSE(p.feasible_archive);
  EXPECT_FALSE(p.repair);
  EXPECT_NO_THROW(p.validate());
}

TEST(PlannerOptions, AlgorithmsAreSetsOfPieces) {
  PlannerOptions o;
  auto p = o.pieces();
  EXPECT_TRUE(p.heuristic_init && p.penalty_schedule && p.mutation && p.injection);
  o.algorithm = "heuristic-pso";
  p = o.pieces();
  EXPECT_TRUE(p.heuristic_init);
  EXPECT_FALSE(p.penalty_schedule || p.mutation || p.injection);
  o.algorithm = "hybrid-pso";
  p = o.pieces();
  EXPECT_FALSE(p.heuristic_init);
  EXPECT_TRUE(p.penalty_schedule && p.mutation && p.injection);
  // An explicit switch wins over the algorithm's default.
  o.heuristic_init = true;
  o.injection = false;
  p = o.pieces();
  EXPECT_TRUE(p.heuristic_init);
  EXPECT_FALSE(p.injection);
  EXPECT_EQ(algorithm_names().size(), 3u);
}

TEST(PlannerOptions, BadOptionsNameTheOptionAndTheValue) {
  struct Case {
    void (*set)(PlannerOptions&);
    const char* expect;
  };
  const Case cases[] = {
      {[](PlannerOptions& o) { o.particles = 0; }, "particles must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.iterations = -3; }, "iterations must be >= 1, got -3"},
      {[](PlannerOptions& o) { o.iterations = 0; }, "iterations must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.algorithm = "pso"; }, "algorithm must be one of"},
      {[](PlannerOptions& o) { o.waypoints = 3; }, "waypoints must be >= 4, got 3"},
      {[](PlannerOptions& o) { o.control_points = 1; }, "control_points must be >= 2, got 1"},
      {[](PlannerOptions& o) { o.time_budget_ms = -5; }, "time_budget_ms must be >= 0, got -5"},
      {[](PlannerOptions& o) { o.time_budget_ms = std::nan(""); }, "time_budget_ms must be finite"},
      {[](PlannerOptions& o) { o.restarts = 0; }, "restarts must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.threads = 0; }, "threads must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.cauchy_scale = 0; }, "cauchy_scale must be > 0, got 0"},
      {[](PlannerOptions& o) { o.injection_decay = 1.5; }, "injection_decay must be <= 1, got 1.5"},
      {[](PlannerOptions& o) { o.first_injection = 31; }, "first_injection must be <= particles"},
      {[](PlannerOptions& o) { o.velocity_clamp = -1; }, "velocity_clamp must be >= 0, got -1"},
      {[](PlannerOptions& o) { o.margins.nfz = -1; }, "margins.nfz must be >= 0, got -1"},
  };
  for (const Case& c : cases) {
    PlannerOptions o;
    c.set(o);
    const std::string msg = error_of(o);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "got: '" << msg << "'";
  }
  PlannerOptions o;
  o.algorithm = "pso";
  EXPECT_NE(error_of(o).find("'pso'"), std::string::npos);
  EXPECT_NE(error_of(o).find("heuristic-pso"), std::string::npos);
}

TEST(BoundsHandling, EveryRuleEndsInsideTheBox) {
  const double lower[3] = {0, -1, 5}, upper[3] = {10, 1, 5};
  std::mt19937_64 rng(1);
  for (BoundsHandling h : {BoundsHandling::Clamp, BoundsHandling::Reflect, BoundsHandling::Random}) {
    for (int t = 0; t < 200; ++t) {
      std::uniform_real_distribution<double> u(-30, 30);
      double x[3] = {u(rng), u(rng), u(rng)}, v[3] = {1, 2, 3};
      const double inside = x[0];
      enforce_bounds(x, v, lower, upper, 3, h, rng);
      for (int d = 0; d < 3; ++d) {
        EXPECT_GE(x[d], lower[d]);
        EXPECT_LE(x[d], upper[d]);
      }
      if (inside >= 0 && inside <= 10) EXPECT_EQ(x[0], inside);  // inside: untouched
    }
  }
  double x[2] = {-2, 13}, v[2] = {-1, 4};
  const double lo[2] = {0, 0}, hi[2] = {10, 10};
  enforce_bounds(x, v, lo, hi, 2, BoundsHandling::Clamp, rng);
  EXPECT_EQ(x[0], 0);
  EXPECT_EQ(x[1], 10);
  EXPECT_EQ(v[0], 0);
  EXPECT_EQ(v[1], 0);
  double y[2] = {-2, 13}, w[2] = {-1, 4};
  enforce_bounds(y, w, lo, hi, 2, BoundsHandling::Reflect, rng);
  EXPECT_EQ(y[0], 2);
  EXPECT_EQ(y[1], 7);
  EXPECT_EQ(w[0], 1);
  EXPECT_EQ(w[1], -4);
  double z[1] = {std::nan("")};
  enforce_bounds(z, nullptr, lo, hi, 1, BoundsHandling::Clamp, rng);
  EXPECT_EQ(z[0], 0);  // a NaN never survives
  EXPECT_EQ(bounds_handling_from_string("reflect"), BoundsHandling::Reflect);
  EXPECT_EQ(to_string(BoundsHandling::Random), "random");
  EXPECT_THROW(bounds_handling_from_string("wrap"), InvalidInput);
}

TEST(TightenedScenario, InflatesZonesAndNarrowsLimits) {
  Scenario s = flat_world();
  s.no_fly_zones = {NoFlyZone::box(50, 50, 4, 2, 0.3), NoFlyZone::cylinder(30, 60, 2),
                    NoFlyZone::polygon((Eigen::MatrixX2d(3, 2) << 70, 20, 80, 20, 75, 30).finished())};
  ConstraintMargins m;
  m.altitude = 1.0;
  m.slope = 0.05;
  m.turn = 0.1;
  m.nfz = 0.5;
  const Scenario t = tightened_scenario(s, m);
  EXPECT_EQ(t.limits.h_safe, s.limits.h_safe + 1.0);
  EXPECT_NEAR(t.limits.theta_max, s.limits.theta_max - 0.1, 1e-15);
  EXPECT_NEAR(t.limits.max_climb(20), s.limits.max_climb(20) - 0.05, 1e-15);
  EXPECT_NEAR(t.limits.min_glide(20), s.limits.min_glide(20) + 0.05, 1e-15);
  EXPECT_NEAR(t.no_fly_zones[0].length(), 5.0, 1e-12);
  EXPECT_NEAR(t.no_fly_zones[0].width(), 3.0, 1e-12);
  EXPECT_NEAR(t.no_fly_zones[1].radius(), 2.5, 1e-12);
  // Every point within 0.5 m of a zone is inside its inflated version.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ang(0, 2 * kPi);
  for (std::size_t k = 0; k < s.no_fly_zones.size(); ++k) {
    const Eigen::MatrixX2d outline = s.no_fly_zones[k].outline();
    for (Eigen::Index i = 0; i < outline.rows(); ++i) {
      const double a = ang(rng);
      const Vector3 p(outline(i, 0) + 0.49 * std::cos(a), outline(i, 1) + 0.49 * std::sin(a), 10);
      EXPECT_TRUE(t.no_fly_zones[k].contains(p)) << "zone " << k;
    }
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
  EXPECT_THROW(run_restarts(3, 2, [](int k) -> Result {
                 if (k == 1) throw InvalidInput("boom");
                 return Result{};
               }),
               InvalidInput);
}
