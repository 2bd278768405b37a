#pragma once

#include <optional>

#include <Eigen/Core>

#include "hhpso/cost.hpp"
#include "hhpso/flight_report.hpp"
#include "hhpso/polynomial_trajectory.hpp"
#include "hhpso/trajectory.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// Radar and missile exposure (f3, f4 of the cost model, eq. 10–11: the sums of P_R and P_M
/// over the interior waypoints) of a flown path beside its plan's.
///
/// The flown path is taken at the plan's waypoints: its positions (the history, linear
/// between samples, in scenario metres) at the times the reference passes each of the plan's
/// n waypoints (waypoint_times), so the flown f3/f4 sum over the same n − 2 interior points
/// as the plan's and differ from them only by where the vehicle was. A flight that ended
/// early counts the waypoints it reached.
struct FlightExposure {
  double plan_f3_radar = 0.0, plan_f4_missile = 0.0;
  /// None when fewer than two waypoints were reached or the flown path left the world box.
  std::optional<double> flown_f3_radar, flown_f4_missile;
  int exposure_points = 0;  ///< the plan's waypoints the flight reached

  /// Calls visit(key, value) for each field of the JSON form, in order (values double, int
  /// or std::optional<double>): the one list of the keys, as FlightReport::visit_fields.
  template <class Visit>
  void visit_fields(Visit&& visit) const {
    visit("plan_f3_radar", plan_f3_radar);
    visit("plan_f4_missile", plan_f4_missile);
    visit("flown_f3_radar", flown_f3_radar);
    visit("flown_f4_missile", flown_f4_missile);
    visit("exposure_points", exposure_points);
  }
};

/// The plan's waypoints when only its control points are known (the planner's default n).
constexpr int kDefaultPlanWaypoints = 35;

/// When `trajectory` passes a plan's n waypoints: the times at which it reaches the B-spline
/// parameters u_i = i / (n − 1) the waypoints are sampled at (interpolated on its timing
/// grid, on which u and t both increase).
Eigen::VectorXd waypoint_times(const Trajectory& trajectory, int n);

/// When polynomials fitted to the planned trajectory (its Crazyflie file) pass the plan's n
/// waypoints: the times at which their arc length reaches the planned trajectory's fraction
/// of its own at each waypoint. They follow the same path within the fit, on a clock of their
/// own (a file re-timed or slowed to hold the limits).
Eigen::VectorXd waypoint_times(const PolynomialTrajectory& flown, const Trajectory& planned, int n);

/// `values` (one per x of xs, xs increasing) linearly interpolated at x, held constant
/// beyond the ends: numpy.interp's arithmetic, to the bit.
double interpolate(const Eigen::VectorXd& xs, const Eigen::VectorXd& values, double x);

/// The exposure of the flight whose history is `history` (of `trajectory`, in the vehicle's
/// metres) beside the plan's, under `model` (the flight's scenario). `plan_waypoints` are
/// the plan's (n × 3, scenario metres); empty for a plan given by its control points, whose
/// kDefaultPlanWaypoints waypoints are then the planned trajectory's positions at their
/// times. InvalidInput when the plan's waypoints are not valid for the model.
FlightExposure flight_exposure(const CostModel& model, const Trajectory& trajectory, const FlightHistory& history,
                               const Points& plan_waypoints = Points(0, 3));
/// The same for a flight of the polynomials `flown` fitted to `planned`: the flown path taken
/// where the polynomials pass the plan's waypoints (waypoint_times above).
FlightExposure flight_exposure(const CostModel& model, const Trajectory& planned, const PolynomialTrajectory& flown,
                               const FlightHistory& history, const Points& plan_waypoints = Points(0, 3));

}  // namespace hhpso
