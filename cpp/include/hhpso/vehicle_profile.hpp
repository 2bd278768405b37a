#pragma once

#include <map>
#include <string>
#include <vector>

#include "hhpso/vehicle_body.hpp"

namespace hhpso {

/// What a vehicle can fly, and at what scale it flies a scenario. Profiles are JSON data
/// (the built-in ones ship as data/vehicles/<name>.json and are compiled in):
///
///   {"name": "crazyflie", "description": "...", "scale": 0.1,
///    "limits": {"v_max": 1.0, "a_max": 3.57, "j_max": 20.5, "yaw_rate_max_deg": 90},
///    "sources": {"v_max": "where the number comes from", ...}}
///
/// `scale` maps scenario metres to the vehicle's metres (0.1: 10 scenario m = 1 m). Limits
/// are in the vehicle's metres and seconds: speed v_max (m/s), tangential and normal
/// acceleration a_max (m/s², each), heading rate yaw_rate_max (rad/s, or
/// `yaw_rate_max_deg` in °/s), and optionally jerk j_max (m/s³, > 0: what the smooth timing
/// and the Crazyflie export's checks need; docs/trajectories-lcm-and-the-crazyflie.md).
/// Unknown keys are rejected. Two optional sections, `body` and `controller`, describe the
/// vehicle for the simulator (hhpso::sim): hhpso/vehicle_body.hpp.
struct VehicleProfile {
  std::string name = "custom";
  std::string description;
  double scale = 1.0;
  double v_max = 0.0;
  double a_max = 0.0;
  double yaw_rate_max = 0.0;
  /// The jerk limit (m/s³); 0 when the profile gives none.
  double j_max = 0.0;
  bool has_j_max() const { return j_max > 0; }
  /// The body and the controller (both given or both absent).
  bool has_body = false;
  VehicleBody body;
  ControllerGains controller;
  /// Per field, where its value comes from (free text).
  std::map<std::string, std::string> sources;

  /// Throws InvalidInput naming the first bad field (all limits and the scale > 0, finite).
  void validate() const;

  static VehicleProfile from_json(const std::string& text);
  static VehicleProfile load(const std::string& path);
  /// A built-in profile: "generic" or "crazyflie". InvalidInput for other names.
  static VehicleProfile builtin(const std::string& name);
  static std::vector<std::string> builtin_names();
  /// A built-in name, else a profile file.
  static VehicleProfile named_or_file(const std::string& name_or_path);

  std::string to_json(int indent = 2) const;
};

}  // namespace hhpso
