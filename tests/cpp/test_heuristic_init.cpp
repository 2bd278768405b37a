// Heuristic initialization (paper section 3.2): the rotated frame, the mission space and the
// rules for x^R, y^R and z.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/heuristic_init.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

Problem make_problem(const Scenario& s, int control_points = 6) {
  ProblemOptions o;
  o.control_points = control_points;
  return Problem(s, o);
}

}  // namespace

TEST(HeuristicInit, RotatedFrameOfEq23) {
  Scenario s = flat_world();
  s.start = Vector3(10, 20, 10);
  s.goal = Vector3(70, 100, 10);  // 60 × 80: |ST| = 100, θ = atan2(80, 60)
  const Problem p = make_problem(s, 4);
  const HeuristicInitializer h(p);
  EXPECT_NEAR(h.length(), 100.0, 1e-12);
  EXPECT_NEAR(h.heading(), std::atan2(80.0, 60.0), 1e-12);
  EXPECT_NEAR(h.delta_l(), 100.0 / 5, 1e-12);  // K + 1 = 5 intervals
  const Eigen::Vector2d s_r = h.to_rotated({10, 20}), t_r = h.to_rotated({70, 100});
  EXPECT_NEAR(s_r.norm(), 0.0, 1e-12);
  EXPECT_NEAR(t_r.x(), 100.0, 1e-12);
  EXPECT_NEAR(t_r.y(), 0.0, 1e-12);
  // Eq. 23 written out: x = x^R cos θ − y^R sin θ + x_S, y = x^R sin θ + y^R cos θ + y_S.
  const double c = 0.6, sn = 0.8, xr = 13.0, yr = -7.0;
  const Eigen::Vector2d p_map = h.from_rotated({xr, yr});
  EXPECT_NEAR(p_map.x(), xr * c - yr * sn + 10, 1e-12);
  EXPECT_NEAR(p_map.y(), xr * sn + yr * c + 20, 1e-12);
  EXPECT_NEAR((h.to_rotated(p_map) - Eigen::Vector2d(xr, yr)).norm(), 0.0, 1e-12);
}

TEST(HeuristicInit, MissionSpaceOfEq24And25) {
  Scenario s = flat_world();  // S (5, 5) → T (95, 95): the normal points to (−1, 1)/√2
  Radar left;
  left.position = Vector3(30, 50, 0);  // y^R = (50 − 30)/√2 ≈ 14.14
  left.range = 10;
  Missile right;
  right.position = Vector3(60, 40, 0);  // y^R = (40 − 60)/√2 ≈ −14.14
  right.range = 8;
  s.radars = {left};
  s.missiles = {right};
  s.no_fly_zones = {NoFlyZone::cylinder(50, 50, 3)};  // on the line: y^R = 0 ± 3
  const Problem p = make_problem(s);
  HeuristicInitOptions o;
  o.mission_margin = 2.0;
  const HeuristicInitializer h(p, o);
  const double y = 20.0 / std::sqrt(2.0);
  EXPECT_NEAR(h.y_max(), y + 10 + 2, 1e-9);
  EXPECT_NEAR(h.y_min(), -y - 8 - 2, 1e-9);

  // With every threat on one side, the S–T line (y^R = 0) still bounds the other side.
  s.missiles.clear();
  s.no_fly_zones.clear();
  const Problem q = make_problem(s);
  const HeuristicInitializer g(q, o);
  EXPECT_NEAR(g.y_min(), -2.0, 1e-9);
  EXPECT_NEAR(g.y_max(), y + 10 + 2, 1e-9);
}

class HeuristicInitRules : public ::testing::TestWithParam<int> {};

TEST_P(HeuristicInitRules, SamplesFollowTheRules) {
  const Scenario s = generate_scenario(paper_scenario_options(GetParam()));
  for (int k : {2, 4, 6, 10}) {
    const Problem p = make_problem(s, k);
    const HeuristicInitializer h(p);
    const double dl = h.delta_l();
    std::mt19937_64 rng(42 + k);
    Eigen::VectorXd xi(p.dimension());
    for (int trial = 0; trial < 300; ++trial) {
      h.sample(rng, xi.data());
      ASSERT_TRUE(xi.allFinite());
      double prev_xr = 0.0;  // S
      for (int j = 1; j <= k; ++j) {
        const Eigen::Vector3d c = xi.segment<3>(3 * (j - 1));
        const Eigen::Vector2d r = h.to_rotated(c.head<2>());
        // x^R strictly increasing, within [(j−1)Δl, (j+1)Δl] and so inside [0, |ST|].
        EXPECT_GT(r.x(), prev_xr) << "j=" << j;
        EXPECT_GE(r.x(), (j - 1) * dl - 1e-9);
        EXPECT_LE(r.x(), (j + 1) * dl + 1e-9);
        EXPECT_LE(r.x(), h.length() + 1e-9);
        prev_xr = r.x();
        // y^R in the mission space, the point in the box bounds, z above H_safe.
        EXPECT_GE(r.y(), h.y_min() - 1e-9);
        EXPECT_LE(r.y(), h.y_max() + 1e-9);
        for (int d = 0; d < 3; ++d) {
          EXPECT_GE(c[d], p.lower()[3 * (j - 1) + d] - 1e-9);
          EXPECT_LE(c[d], p.upper()[3 * (j - 1) + d] + 1e-9);
        }
        EXPECT_GE(c.z() - s.terrain.height(c.x(), c.y()), s.limits.h_safe - 1e-9);
      }
      // S and T stay fixed: they are not decision variables.
      const Points control = p.control_polygon(xi);
      EXPECT_EQ(control.rows(), k + 2);
      EXPECT_EQ(Vector3(control.row(0).transpose()), s.start);
      EXPECT_EQ(Vector3(control.row(k + 1).transpose()), s.goal);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, HeuristicInitRules, ::testing::Values(1, 2, 3, 4));

TEST(HeuristicInit, XMeansFollowTheExpectedPositions) {
  const Scenario s = generate_scenario(paper_scenario_options(3));
  const Problem p = make_problem(s, 6);
  const HeuristicInitializer h(p);
  std::mt19937_64 rng(7);
  Eigen::VectorXd xi(p.dimension()), sum = Eigen::VectorXd::Zero(6);
  const int n = 4000;
  for (int t = 0; t < n; ++t) {
    h.sample(rng, xi.data());
    for (int j = 0; j < 6; ++j) sum[j] += h.to_rotated(xi.segment<2>(3 * j)).x();
  }
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(sum[j] / n, (j + 1) * h.delta_l(), 0.05 * h.delta_l());
}

TEST(HeuristicInit, ZFollowsTheTerrainOfEq27) {
  // With Δh → 0 the clearance above ground is carried from S to every control point.
  Scenario s = generate_scenario(paper_scenario_options(4));
  s.bounds.z_max = 500;
  const Problem p = make_problem(s, 6);
  HeuristicInitOptions o;
  o.vertical_spread = 1e-12;
  o.clearance_floor = false;
  const HeuristicInitializer h(p, o);
  const double start_clearance = s.start.z() - s.terrain.height(s.start.x(), s.start.y());
  std::mt19937_64 rng(3);
  Eigen::VectorXd xi(p.dimension());
  for (int t = 0; t < 50; ++t) {
    h.sample(rng, xi.data());
    for (int j = 0; j < 6; ++j) {
      const double clearance = xi[3 * j + 2] - s.terrain.height(xi[3 * j], xi[3 * j + 1]);
      EXPECT_NEAR(clearance, start_clearance, 1e-6);
    }
  }
}

TEST(HeuristicInit, YExtrapolationOfEq26KeepsAStraightLineStraight) {
  // With ΔD → 0, y'_1 = 0 and the extrapolation of points on the S–T line stays on it.
  const Scenario s = generate_scenario(paper_scenario_options(2));
  const Problem p = make_problem(s, 8);
  HeuristicInitOptions o;
  o.lateral_spread = 1e-12;
  const HeuristicInitializer h(p, o);
  std::mt19937_64 rng(5);
  Eigen::VectorXd xi(p.dimension());
  h.sample(rng, xi.data());
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(h.to_rotated(xi.segment<2>(3 * j)).y(), 0.0, 1e-6);
}

TEST(HeuristicInit, SameGeneratorStateSameSample) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p = make_problem(s);
  const HeuristicInitializer h(p);
  std::mt19937_64 a(11), b(11);
  Eigen::VectorXd x(p.dimension()), y(p.dimension());
  h.sample(a, x.data());
  h.sample(b, y.data());
  EXPECT_EQ(x, y);
  h.sample(a, x.data());
  EXPECT_NE(x, y);
}

TEST(HeuristicInit, UniformSamplesFillTheBox) {
  const Scenario s = generate_scenario(paper_scenario_options(1));
  const Problem p = make_problem(s, 5);
  std::mt19937_64 rng(1);
  Eigen::VectorXd xi(p.dimension());
  bool decreasing_seen = false;
  for (int t = 0; t < 200; ++t) {
    sample_uniform(p, rng, xi.data());
    for (int d = 0; d < p.dimension(); ++d) {
      EXPECT_GE(xi[d], p.lower()[d]);
      EXPECT_LE(xi[d], p.upper()[d]);
    }
    for (int j = 1; j < 5; ++j)
      if (xi[3 * j] + xi[3 * j + 1] < xi[3 * (j - 1)] + xi[3 * (j - 1) + 1]) decreasing_seen = true;
  }
  EXPECT_TRUE(decreasing_seen);  // no ordering rule: this is the hybrid-PSO start
}
