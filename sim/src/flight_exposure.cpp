#include "hhpso/flight_exposure.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/error.hpp"

namespace hhpso {

double interpolate(const Eigen::VectorXd& xs, const Eigen::VectorXd& values, double x) {
  // As numpy.interp (numpy/core/src/multiarray/compiled_base.c): the ends beyond the range,
  // a sample's own value where x is one, else slope · (x − x_j) + y_j with the slope of
  // the interval [x_j, x_{j+1}) that holds x; a NaN from an infinite slope retried from the
  // right end of the interval.
  const Eigen::Index n = xs.size();
  if (!(x <= xs[n - 1])) return values[n - 1];
  if (x < xs[0]) return values[0];
  const Eigen::Index j = std::upper_bound(xs.data(), xs.data() + n, x) - xs.data() - 1;
  if (j == n - 1 || xs[j] == x) return values[j];
  const double slope = (values[j + 1] - values[j]) / (xs[j + 1] - xs[j]);
  double y = slope * (x - xs[j]) + values[j];
  if (std::isnan(y)) {
    y = slope * (x - xs[j + 1]) + values[j + 1];
    if (std::isnan(y) && values[j] == values[j + 1]) y = values[j];
  }
  return y;
}

Eigen::VectorXd waypoint_times(const Trajectory& trajectory, int n) {
  if (n < 2) throw InvalidInput("a plan has at least 2 waypoints, got " + std::to_string(n));
  // u_i = i / (n − 1), as numpy.linspace(0, 1, n) computes it (i · step, the last exactly 1).
  const double step = 1.0 / (n - 1);
  Eigen::VectorXd times(n);
  for (int i = 0; i < n; ++i) {
    const double u = i + 1 == n ? 1.0 : i * step;
    times[i] = interpolate(trajectory.node_parameters(), trajectory.node_times(), u);
  }
  return times;
}

Eigen::VectorXd waypoint_times(const PolynomialTrajectory& flown, const Trajectory& planned, int n) {
  const Eigen::VectorXd planned_times = waypoint_times(planned, n);
  // The planned arc length at each waypoint, as a fraction of the whole.
  const double planned_length = planned.length();
  Eigen::VectorXd fraction(n);
  for (int i = 0; i < n; ++i)
    fraction[i] = planned_length > 0
                      ? interpolate(planned.node_times(), planned.node_arc_lengths(), planned_times[i]) / planned_length
                      : static_cast<double>(i) / (n - 1);
  // The polynomials' arc length on a fine grid (a millisecond, at least 20 000 intervals).
  const auto intervals = static_cast<Eigen::Index>(std::max(20000.0, std::ceil(flown.duration() * 1000.0)));
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(intervals + 1, 0.0, flown.duration());
  const Eigen::MatrixX4d p = flown.evaluate(t, 0);
  Eigen::VectorXd arc(intervals + 1);
  arc[0] = 0.0;
  for (Eigen::Index k = 1; k <= intervals; ++k)
    arc[k] = arc[k - 1] + (p.row(k).head<3>() - p.row(k - 1).head<3>()).norm();
  const double flown_length = arc[intervals];
  Eigen::VectorXd times(n);
  for (int i = 0; i < n; ++i)
    times[i] = flown_length > 0 ? interpolate(arc, t, fraction[i] * flown_length) : fraction[i] * flown.duration();
  return times;
}

namespace {

// The exposure of the flight whose history passes the plan's waypoints at `flown_times`,
// beside the plan's (its waypoints given, or the planned trajectory's at their times).
FlightExposure exposure_at(const CostModel& model, const Trajectory& planned, const FlightHistory& history,
                           const Points& plan_waypoints, const Eigen::VectorXd& flown_times) {
  const double scale = planned.scale();
  const bool given = plan_waypoints.rows() > 0;
  const auto n = static_cast<int>(flown_times.size());
  const Points plan = given ? plan_waypoints : Points(planned.sample(waypoint_times(planned, n)).position / scale);
  FlightExposure out;
  const Evaluation evaluated = model.evaluate(plan);
  out.plan_f3_radar = evaluated.f3_radar;
  out.plan_f4_missile = evaluated.f4_missile;
  const Eigen::VectorXd& t = history.t;
  if (t.size() == 0) return out;
  // The waypoints reached: those the reference passes by the flight's last sample.
  int reached = 0;
  while (reached < n && flown_times[reached] <= t[t.size() - 1] + 1e-9) ++reached;
  Points flown(reached, 3);
  for (int c = 0; c < 3; ++c) {
    const Eigen::VectorXd column = history.position.col(c);
    for (int i = 0; i < reached; ++i) flown(i, c) = interpolate(t, column, flown_times[i]) / scale;
  }
  out.exposure_points = reached;
  if (reached < 2 || !flown.allFinite()) return out;
  Evaluation e;
  try {
    e = model.evaluate(flown);
  } catch (const InvalidInput&) {  // a diverged flight far outside the world box
    return out;
  }
  out.flown_f3_radar = e.f3_radar;
  out.flown_f4_missile = e.f4_missile;
  return out;
}

int waypoint_count(const Points& plan_waypoints) {
  return plan_waypoints.rows() > 0 ? static_cast<int>(plan_waypoints.rows()) : kDefaultPlanWaypoints;
}

}  // namespace

FlightExposure flight_exposure(const CostModel& model, const Trajectory& trajectory, const FlightHistory& history,
                               const Points& plan_waypoints) {
  return exposure_at(model, trajectory, history, plan_waypoints,
                     waypoint_times(trajectory, waypoint_count(plan_waypoints)));
}

FlightExposure flight_exposure(const CostModel& model, const Trajectory& planned, const PolynomialTrajectory& flown,
                               const FlightHistory& history, const Points& plan_waypoints) {
  return exposure_at(model, planned, history, plan_waypoints,
                     waypoint_times(flown, planned, waypoint_count(plan_waypoints)));
}

}  // namespace hhpso
