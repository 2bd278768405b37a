// Trajectory: time-optimal re-timing of a B-spline under speed, acceleration and yaw-rate
// limits, checked against closed forms and on dense samples.
#include <cmath>

#include <gtest/gtest.h>

#include "hhpso/bspline.hpp"
#include "hhpso/error.hpp"
#include "hhpso/trajectory.hpp"

using namespace hhpso;

namespace {

VehicleProfile limits(double v, double a, double w, double scale = 1.0) {
  VehicleProfile p;
  p.name = "test";
  p.v_max = v;
  p.a_max = a;
  p.yaw_rate_max = w;
  p.scale = scale;
  return p;
}

// A bent 3-D path of the planner's kind: S, four interior points, T.
Points bent() {
  Points P(6, 3);
  P << 5, 5, 10, 30, 15, 14, 45, 50, 20, 60, 55, 12, 80, 85, 15, 95, 95, 10;
  return P;
}

}  // namespace

TEST(Trajectory, StraightLineIsTheTrapezoid) {
  // Evenly spaced collinear control points: no curvature, no turning, so the optimum is
  // accelerate at a_max, cruise at v_max, brake at a_max: T = L / v + v / a.
  Points P(6, 3);
  for (int j = 0; j < 6; ++j) P.row(j) = Eigen::RowVector3d(0, 0, 5) + j / 5.0 * Eigen::RowVector3d(60, 80, 0);
  const Trajectory tr(P, limits(4, 2, 1));
  EXPECT_NEAR(tr.length(), 100.0, 1e-9);
  EXPECT_NEAR(tr.duration(), 100.0 / 4 + 4.0 / 2, 1e-6);
  // Short line: never reaches v_max, T = 2 sqrt(L / a).
  const Trajectory short_line(P, limits(4, 2, 1), 0.01);
  EXPECT_NEAR(short_line.length(), 1.0, 1e-12);
  EXPECT_NEAR(short_line.duration(), 2 * std::sqrt(1.0 / 2), 1e-6);
  const TrajectorySample mid = tr.sample(tr.duration() / 2);
  EXPECT_NEAR(mid.velocity.norm(), 4.0, 1e-9);
  EXPECT_NEAR(mid.acceleration.norm(), 0.0, 1e-9);
  EXPECT_NEAR(mid.yaw, std::atan2(80, 60), 1e-12);
  EXPECT_NEAR(tr.sample(0.5).acceleration.norm(), 2.0, 1e-9);
}

TEST(Trajectory, LimitsHoldOnDenseSamples) {
  for (const auto& vehicle : {limits(5, 5.66, M_PI / 2), limits(1, 3.57, M_PI / 2, 0.1), limits(20, 2, 0.3)}) {
    const Trajectory tr(bent(), vehicle);
    const int n = 20000;
    double worst_v = 0, worst_at = 0, worst_an = 0, worst_w = 0;
    for (int i = 0; i <= n; ++i) {
      const TrajectorySample s = tr.sample(tr.duration() * i / n);
      const double v = s.velocity.norm();
      worst_v = std::max(worst_v, v);
      worst_w = std::max(worst_w, std::abs(s.yaw_rate));
      if (v > 1e-9) {
        const Vector3 dir = s.velocity / v;
        const double at = s.acceleration.dot(dir);
        worst_at = std::max(worst_at, std::abs(at));
        worst_an = std::max(worst_an, (s.acceleration - at * dir).norm());
      }
    }
    EXPECT_LE(worst_v, vehicle.v_max * (1 + 1e-9));
    EXPECT_LE(worst_at, vehicle.a_max * (1 + 1e-9));
    EXPECT_LE(worst_an, vehicle.a_max * (1 + 1e-3));
    EXPECT_LE(worst_w, vehicle.yaw_rate_max * (1 + 1e-3));
    // Time-optimal: some limit is active (the profile is not needlessly slow).
    EXPECT_GT(std::max({worst_v / vehicle.v_max, worst_an / vehicle.a_max, worst_w / vehicle.yaw_rate_max}), 0.999);
    EXPECT_NEAR(worst_at, vehicle.a_max, 1e-9 * vehicle.a_max);
  }
}

TEST(Trajectory, StaysOnTheCurveAndStartsAndEndsAtRest) {
  const Points P = bent();
  const double scale = 0.1;
  const Trajectory tr(P, limits(1, 3.57, M_PI / 2), scale);
  const BSpline spline(6, 2);
  const Points scaled = P * scale;
  EXPECT_LT((tr.sample(0).position - scaled.row(0).transpose()).norm(), 1e-12);
  EXPECT_LT((tr.sample(tr.duration()).position - scaled.row(5).transpose()).norm(), 1e-12);
  EXPECT_EQ(tr.sample(0).velocity.norm(), 0.0);
  EXPECT_LT(tr.sample(tr.duration()).velocity.norm(), 1e-12);
  EXPECT_LT(tr.sample(1e9).velocity.norm(), 1e-12);  // clamped to the end
  double previous_u = -1;
  for (int i = 0; i <= 200; ++i) {
    const double t = tr.duration() * i / 200;
    const double u = tr.parameter(t);
    EXPECT_GE(u, previous_u);
    previous_u = u;
    const Vector3 on_curve = spline.derivatives(scaled, u, 0).row(0).transpose();
    EXPECT_LT((tr.sample(t).position - on_curve).norm(), 1e-12);
  }
  // Arc length travelled equals the integral of speed (trapezoid on a fine grid).
  const int n = 20000;
  double travelled = 0, prev = 0;
  for (int i = 0; i <= n; ++i) {
    const double v = tr.sample(tr.duration() * i / n).velocity.norm();
    if (i) travelled += 0.5 * (v + prev) * tr.duration() / n;
    prev = v;
  }
  EXPECT_NEAR(travelled, tr.length(), 1e-4 * tr.length());
}

TEST(Trajectory, DerivativesAreConsistent) {
  // velocity = d position / dt and acceleration = d velocity / dt by central differences,
  // jerk = d acceleration / dt, away from the grid nodes where the acceleration jumps.
  const Trajectory tr(bent(), limits(5, 5.66, M_PI / 2));
  const Eigen::VectorXd& nodes = tr.node_times();
  const double h = 1e-6;
  int checked = 0;
  for (int k = 1; k + 1 < nodes.size(); k += 97) {
    const double t = 0.5 * (nodes[k] + nodes[k + 1]);
    if (nodes[k + 1] - nodes[k] < 10 * h) continue;
    const TrajectorySample a = tr.sample(t - h), b = tr.sample(t + h), s = tr.sample(t);
    EXPECT_LT(((b.position - a.position) / (2 * h) - s.velocity).norm(), 1e-5);
    EXPECT_LT(((b.velocity - a.velocity) / (2 * h) - s.acceleration).norm(), 1e-4);
    EXPECT_LT(((b.acceleration - a.acceleration) / (2 * h) - s.jerk).norm(), 1e-2 * (1 + s.jerk.norm()));
    double da = b.yaw - a.yaw;
    da = std::remainder(da, 2 * M_PI);
    EXPECT_NEAR(da / (2 * h), s.yaw_rate, 1e-4);
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(Trajectory, SamplesAtARate) {
  const Trajectory tr(bent(), limits(5, 5.66, M_PI / 2));
  const TrajectorySamples s = tr.sample_at_rate(10);
  const Eigen::Index n = s.t.size();
  EXPECT_EQ(n, static_cast<Eigen::Index>(std::ceil(tr.duration() * 10)) + 1);
  EXPECT_EQ(s.t[0], 0.0);
  EXPECT_EQ(s.t[n - 1], tr.duration());
  EXPECT_NEAR(s.t[1], 0.1, 1e-15);
  EXPECT_EQ(s.position.rows(), n);
  EXPECT_LT((s.position.row(n - 1) - bent().row(5)).norm(), 1e-12);
  EXPECT_THROW(tr.sample_at_rate(0), InvalidInput);
  EXPECT_THROW(tr.sample_at_rate(std::nan("")), InvalidInput);
}

TEST(Trajectory, BadInputIsRejected) {
  EXPECT_THROW(Trajectory(Points::Zero(3, 3), limits(1, 1, 1)), InvalidInput);
  EXPECT_THROW(Trajectory(bent(), limits(0, 1, 1)), InvalidInput);
  EXPECT_THROW(Trajectory(bent(), limits(1, 1, 1), -1), InvalidInput);
  EXPECT_THROW(Trajectory(bent(), limits(1, 1, 1), 1, 4), InvalidInput);
  Points repeated = bent();
  repeated.row(1) = repeated.row(0);  // r'(0) = 0: no direction of travel at the start
  EXPECT_THROW(Trajectory(repeated, limits(1, 1, 1)), InvalidInput);
  Points nan = bent();
  nan(2, 1) = std::nan("");
  EXPECT_THROW(Trajectory(nan, limits(1, 1, 1)), InvalidInput);
}

TEST(Trajectory, StartsAtAnInitialSpeed) {
  // A straight line of 100 m taken on at 3 m/s: accelerate from 3 to 4, cruise, brake.
  Points P(6, 3);
  for (int j = 0; j < 6; ++j) P.row(j) = Eigen::RowVector3d(0, 0, 5) + j / 5.0 * Eigen::RowVector3d(60, 80, 0);
  const Trajectory rest(P, limits(4, 2, 1));
  const Trajectory moving(P, limits(4, 2, 1), 1.0, Trajectory::kDefaultGridIntervals, 3.0);
  EXPECT_NEAR(moving.initial_speed(), 3.0, 1e-12);
  EXPECT_NEAR(moving.sample(0).velocity.norm(), 3.0, 1e-9);
  EXPECT_NEAR(moving.sample(0).velocity.normalized().dot(Vector3(0.6, 0.8, 0)), 1.0, 1e-12);
  // T = (4 − 3)/2 accelerating over (16 − 9)/4 m, braking 4 m in 2 s, cruising the rest
  // (to 1e-4 s: the switch to cruising falls inside a grid interval, ~5 cm long).
  EXPECT_NEAR(moving.duration(), 0.5 + 2.0 + (100.0 - 1.75 - 4.0) / 4, 1e-4);
  EXPECT_LT(moving.duration(), rest.duration() - 0.5);
  EXPECT_EQ(moving.sample(moving.duration()).velocity.norm(), 0.0);
  // Too fast for the limits: clamped to v_max; too fast to stop within 1 m: to sqrt(2 a L).
  EXPECT_NEAR(Trajectory(P, limits(4, 2, 1), 1.0, 2000, 9.0).initial_speed(), 4.0, 1e-9);
  EXPECT_NEAR(Trajectory(P, limits(4, 2, 1), 0.01, 2000, 4.0).initial_speed(), 2.0, 1e-9);
  // 0 is the trajectory from rest, node for node.
  const Trajectory zero(P, limits(4, 2, 1), 1.0, Trajectory::kDefaultGridIntervals, 0.0);
  EXPECT_EQ(zero.node_times(), rest.node_times());
  EXPECT_EQ(rest.initial_speed(), 0.0);
  EXPECT_THROW(Trajectory(P, limits(4, 2, 1), 1.0, 2000, -1.0), InvalidInput);
  EXPECT_THROW(Trajectory(P, limits(4, 2, 1), 1.0, 2000, std::nan("")), InvalidInput);
}
