#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "hhpso/types.hpp"

namespace hhpso {

/// The flown states at the history rate: row i of each at time t[i]. Quaternions are
/// (w, x, y, z), body to world; motor speeds in rad/s; reference = the trajectory's position.
struct FlightHistory {
  Eigen::VectorXd t;
  Points position, velocity, body_rates, reference;
  Eigen::MatrixX4d quaternion, motor_speeds;
  Eigen::VectorXd tracking_error;
  Points wind;  ///< the wind at each sample, gusts included (m/s)

  /// Calls visit(name, &FlightHistory::member) for each series, in the order of the CSV and
  /// the Python dict: the one list of them (bindings/sim.cpp binds each from it).
  template <class Visit>
  static void visit_series(Visit&& visit) {
    visit("t", &FlightHistory::t);
    visit("position", &FlightHistory::position);
    visit("velocity", &FlightHistory::velocity);
    visit("quaternion", &FlightHistory::quaternion);
    visit("body_rates", &FlightHistory::body_rates);
    visit("motor_speeds", &FlightHistory::motor_speeds);
    visit("reference", &FlightHistory::reference);
    visit("tracking_error", &FlightHistory::tracking_error);
    visit("wind", &FlightHistory::wind);
  }
};

/// How a flight went. Positions in the vehicle's metres unless named `_scenario`.
struct FlightReport {
  /// Completed: flown to the end. Crashed: the body touched the terrain or its centre went
  /// below the terrain surface. EnteredZone: the body touched a no-fly zone or its centre
  /// entered one. LeftMap: the centre left the map's footprint or rose above its ceiling by
  /// more than Simulator::kMapMargin. Diverged: a non-finite state or control, a runaway
  /// tracking error or a lasting attitude error.
  enum class Outcome { Completed, Crashed, Diverged, EnteredZone, LeftMap };
  Outcome outcome = Outcome::Completed;
  std::string vehicle;
  std::string controller;       ///< "se3" or "mellinger"
  double gust_intensity = 0.0;  ///< σ of the gusts (m/s), 0 without
  double scale = 1.0;
  double step = 0.0;
  double trajectory_duration = 0.0;
  double flight_time = 0.0;  ///< simulated time until the end or the event (s)
  bool reached_goal = false;
  double final_distance = 0.0;      ///< to the goal at the end (m)
  double rms_tracking_error = 0.0;  ///< over every step (m)
  double max_tracking_error = 0.0;
  double min_clearance_scenario = 0.0;  ///< lowest z − terrain height, scenario metres
  int zone_intrusions = 0;              ///< flown segments (at the history rate) touching a zone
  double first_intrusion_time = -1.0;
  int first_intrusion_zone = -1;
  double saturation_time = 0.0;  ///< time with a rotor clamped to [0, ω_max] (s)
  // The crash or divergence: when, where (vehicle metres), with what / why.
  double event_time = -1.0;
  Vector3 event_position = Vector3::Zero();
  std::string event;  ///< "terrain", "no-fly zone 2", "left the map", …
  int steps = 0;
  bool stopped = false;  ///< ended early by Simulator::stop() (a hook)
  FlightHistory history;

  static std::string outcome_name(Outcome o);
  /// Calls visit(key, value) for each field of the report's JSON form (the history aside), in
  /// order: the one list of the report's keys, which to_json() and the Python binding's
  /// to_dict() both write. Values are std::string, double, int, bool, std::optional of those
  /// (none: JSON null) and Vector3 (a list of three). The event's time and place are there
  /// only when the flight did not complete.
  template <class Visit>
  void visit_fields(Visit&& visit) const {
    visit("outcome", outcome_name(outcome));
    visit("vehicle", vehicle);
    visit("controller", controller);
    visit("gust_intensity_m_s", gust_intensity);
    visit("scale", scale);
    visit("step_s", step);
    visit("trajectory_duration_s", trajectory_duration);
    visit("flight_time_s", flight_time);
    visit("reached_goal", reached_goal);
    visit("final_distance_m", final_distance);
    visit("rms_tracking_error_m", rms_tracking_error);
    visit("max_tracking_error_m", max_tracking_error);
    visit("min_clearance_scenario_m", min_clearance_scenario);
    visit("zone_intrusions", zone_intrusions);
    visit("first_intrusion_time_s", first_intrusion_time < 0 ? std::optional<double>() : first_intrusion_time);
    visit("first_intrusion_zone", first_intrusion_zone < 0 ? std::optional<int>() : first_intrusion_zone);
    visit("saturation_time_s", saturation_time);
    if (outcome != Outcome::Completed) {
      visit("event", std::optional<std::string>(event));
      visit("event_time_s", event_time);
      visit("event_position_m", event_position);
    } else {
      visit("event", std::optional<std::string>());
    }
    visit("steps", steps);
    visit("stopped", stopped);
  }
  std::string to_json(int indent = 2) const;  ///< without the history
};

}  // namespace hhpso
