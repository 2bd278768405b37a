#pragma once
// Checks every baseline optimizer's test runs (tests/cpp/test_<baseline>.cpp): it plans
// every built-in scenario in both modes and returns a valid result, and it is deterministic
// per seed and independent of the thread count.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/hhpso.hpp"
#include "hhpso/scenario_generator.hpp"

namespace hhpso_test {

/// A valid result of `o` on `s`: n waypoints from S to T, finite fitness, the history of
/// every iteration, the scenario's own evaluation.
inline void expect_valid(const hhpso::Result& r, const hhpso::Scenario& s, const hhpso::PlannerOptions& o) {
  EXPECT_EQ(r.algorithm, o.algorithm);
  ASSERT_EQ(r.waypoints.rows(), o.problem.waypoints);
  // k + 2 points, or 2k + 1 where the refinement's finer resolution won (ResolutionOptions).
  const Eigen::Index m = r.control_points.rows(), k = o.problem.control_points;
  ASSERT_TRUE(m == k + 2 || (o.refine.enabled && m == 2 * k + 1)) << m;
  EXPECT_LT((hhpso::Vector3(r.waypoints.row(0).transpose()) - s.start).norm(), 1e-9);
  EXPECT_LT((hhpso::Vector3(r.waypoints.row(r.waypoints.rows() - 1).transpose()) - s.goal).norm(), 1e-9);
  EXPECT_TRUE(std::isfinite(r.fitness()));
  EXPECT_EQ(r.iterations, o.iterations);
  EXPECT_EQ(r.history_fitness.size(), static_cast<std::size_t>(o.iterations));
  EXPECT_EQ(r.history_constraint_value.size(), static_cast<std::size_t>(o.iterations));
  for (double f : r.history_fitness) EXPECT_TRUE(std::isfinite(f));
  const hhpso::Evaluation e = hhpso::CostModel(s).evaluate(r.waypoints);
  EXPECT_EQ(e.constraint_value, r.evaluation.constraint_value);
}

/// `algorithm` plans every built-in scenario as published (paper) and with the defaults.
inline void expect_plans_every_scenario(const std::string& algorithm) {
  for (int k = 1; k <= 4; ++k)
    for (bool as_published : {true, false}) {
      SCOPED_TRACE("scenario " + std::to_string(k) + (as_published ? " paper" : " defaults"));
      hhpso::PlannerOptions o = as_published ? hhpso::PlannerOptions::paper(algorithm) : hhpso::PlannerOptions{};
      o.algorithm = algorithm;
      o.seed = 3;
      expect_valid(hhpso::plan(paper(k), o), paper(k), o);
    }
}

/// The same seed gives the same plan, on one thread or two (3 restarts); another seed differs.
inline void expect_deterministic(const std::string& algorithm) {
  hhpso::PlannerOptions o;
  o.algorithm = algorithm;
  o.seed = 5;
  o.restarts = 3;
  o.threads = 1;
  const hhpso::Result a = hhpso::plan(paper(3), o);
  o.threads = 2;
  const hhpso::Result b = hhpso::plan(paper(3), o);
  EXPECT_EQ(a.control_points, b.control_points);
  EXPECT_EQ(a.fitness(), b.fitness());
  EXPECT_EQ(a.restart, b.restart);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.history_fitness, b.history_fitness);
  o.seed = 6;
  o.restarts = 1;
  const hhpso::Result c = hhpso::plan(paper(3), o);
  EXPECT_NE(a.control_points, c.control_points);
}

}  // namespace hhpso_test
