// The flown path's deviation from the planned one (path_deviation.hpp) on known geometry,
// and a flight of Crazyflie polynomials against the trajectory of the same line: the
// simulator flies them, they pass the plan's waypoints where the arc length says, and the
// flown path stays by the planned one.
#include "hhpso/path_deviation.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/flight_exposure.hpp"
#include "hhpso/polynomial_trajectory.hpp"
#include "hhpso/simulator.hpp"

namespace hhpso {
namespace {

TEST(PathDeviation, DistancesToThePolylineAreTheLargestAndTheRms) {
  Points path(3, 3);
  path << 0, 0, 0, 10, 0, 0, 10, 10, 0;
  Points points(4, 3);
  points << 5, 1, 0,  // 1 from the first segment
      11, 5, 0,       // 1 from the second
      -3, 4, 0,       // 5 from the first vertex
      10, 0, 2;       // 2 above the corner
  const PathDeviation d = path_deviation(points, path);
  EXPECT_DOUBLE_EQ(d.max, 5.0);
  EXPECT_DOUBLE_EQ(d.rms, std::sqrt((1.0 + 1.0 + 25.0 + 4.0) / 4.0));
  points(3, 0) = std::numeric_limits<double>::quiet_NaN();  // skipped
  EXPECT_DOUBLE_EQ(path_deviation(points, path).rms, std::sqrt(27.0 / 3.0));
  EXPECT_THROW(path_deviation(points, Points(0, 3)), InvalidInput);
}

TEST(PathDeviation, TheChunkedSearchIsTheExhaustiveOne) {
  // A random walk of 700 vertices and points scattered about it and far off: the nearest
  // distance found through the chunks' spheres against every segment tried.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Points path(700, 3), points(400, 3);
  path.row(0).setZero();
  for (Eigen::Index k = 1; k < path.rows(); ++k)
    path.row(k) = path.row(k - 1) + Eigen::RowVector3d(n(rng), n(rng), 0.3 * n(rng));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    points.row(i) =
        path.row((i * 7) % path.rows()) + (i % 5 == 0 ? 30.0 : 2.0) * Eigen::RowVector3d(n(rng), n(rng), n(rng));
  double max = 0.0, sum_sq = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 1; k < path.rows(); ++k) {
      const Points one = path.middleRows(k - 1, 2);
      best = std::min(best, path_deviation(points.middleRows(i, 1), one).max);
    }
    max = std::max(max, best);
    sum_sq += best * best;
  }
  const PathDeviation d = path_deviation(points, path);
  EXPECT_DOUBLE_EQ(d.max, max);
  EXPECT_NEAR(d.rms, std::sqrt(sum_sq / points.rows()), 1e-12 * d.rms);
  const Points single = path.topRows(1);  // a path of one point: the distance to it
  EXPECT_DOUBLE_EQ(path_deviation(points.topRows(1), single).max, (points.row(0) - path.row(0)).norm());
}

Scenario open_field() {
  Scenario s;
  s.terrain = Terrain::flat(0, 0, 100, 100, 10);
  return s;
}

// One piece from a to b in `duration` s, rest to rest: the minimum-jerk polynomial
// a + (b − a)(10σ³ − 15σ⁴ + 6σ⁵), σ = τ / duration, heading along the line.
PolynomialTrajectory minimum_jerk(const Vector3& a, const Vector3& b, double duration) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, 32);
  for (int axis = 0; axis < 3; ++axis) {
    const double d = b[axis] - a[axis];
    c(0, 8 * axis) = a[axis];
    c(0, 8 * axis + 3) = 10 * d / std::pow(duration, 3);
    c(0, 8 * axis + 4) = -15 * d / std::pow(duration, 4);
    c(0, 8 * axis + 5) = 6 * d / std::pow(duration, 5);
  }
  c(0, 24) = std::atan2(b.y() - a.y(), b.x() - a.x());
  return PolynomialTrajectory((Eigen::VectorXd(1) << duration).finished(), c);
}

TEST(PathDeviation, PolynomialsOfThePlannedLineAreFlownAlongIt) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  const Vector3 a(10, 50, 20), b(90, 50, 20);
  Points control(6, 3);
  for (int i = 0; i < 6; ++i) control.row(i) = (a + (b - a) * (i / 5.0)).transpose();
  const Trajectory planned(control, v);
  // Slower than the planned trajectory: another clock on the same path.
  const PolynomialTrajectory poly = minimum_jerk(a * v.scale, b * v.scale, 1.5 * planned.duration());
  Simulator sim(open_field(), v);
  const FlightReport r = sim.fly(poly);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  EXPECT_TRUE(r.reached_goal);
  EXPECT_NEAR(r.trajectory_duration, poly.duration(), 1e-12);
  EXPECT_NEAR(r.flight_time, poly.duration() + 1.0, 2e-3);
  EXPECT_LT(r.max_tracking_error, v.scale * 1.0);
  EXPECT_GT(r.max_tracking_error, 0.0);
  const PathDeviation d = path_deviation(r.history, planned);
  EXPECT_LE(d.max, r.max_tracking_error + 1e-9);  // off the line by no more than off the reference
  EXPECT_LE(d.rms, d.max);
  // The waypoints: where the polynomials have flown the planned fraction of the line.
  const int n = 9;
  const Eigen::VectorXd t = waypoint_times(poly, planned, n);
  EXPECT_NEAR(t[0], 0.0, 1e-9);
  EXPECT_NEAR(t[n - 1], poly.duration(), 1e-6);
  const Eigen::VectorXd planned_t = waypoint_times(planned, n);
  for (int i = 1; i < n; ++i) {
    EXPECT_GT(t[i], t[i - 1]);
    const double along_poly = (poly.sample(t[i]).position - a * v.scale).norm();
    const double along_plan = (planned.sample(planned_t[i]).position - a * v.scale).norm();
    EXPECT_NEAR(along_poly, along_plan, 1e-3 * planned.length()) << i;
  }
}

}  // namespace
}  // namespace hhpso
