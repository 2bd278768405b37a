#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "hhpso/atomic_file.hpp"  // write_file_atomically, long declared here: its users keep compiling
#include "hhpso/no_fly_zone.hpp"
#include "hhpso/terrain.hpp"
#include "hhpso/threats.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// The planning volume: the map's footprint and the highest altitude the planner may use.
struct WorldBox;

struct MapBounds {
  double x_min = 0.0, x_max = 100.0;
  double y_min = 0.0, y_max = 100.0;
  double z_max = 100.0;  ///< absolute ceiling for control points (m)

  /// The box every coordinate of a scenario and of an evaluated path must lie in
  /// (Limits::kWorldMargin). Only meaningful for bounds that passed validation.
  WorldBox world() const;
};

/// The map box grown on every side by Limits::kWorldMargin map extents, the extent being
/// the largest of the map's width, depth and |z_max|. Inside it nothing of the model can
/// overflow; zones are clipped to it for the collision checks.
struct WorldBox {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, z_min = 0, z_max = 0;

  bool contains(double x, double y, double z) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max && z >= z_min && z <= z_max;
  }
  bool contains_xy(double x, double y) const { return x >= x_min && x <= x_max && y >= y_min && y <= y_max; }
  /// "[x0, x1] x [y0, y1] x [z0, z1]" for error messages.
  std::string describe() const;
  /// The largest size along one axis, for lengths (ranges, h_safe) that must fit in it.
  double extent() const;
};

/// The vehicle limits of the constraints (eq. 13–19). The climb and glide coefficients are
/// the paper's; H_safe and θ_max are not given for the numerical scenarios (docs/model.md):
/// H_safe = 5 m is the safe height of the paper's indoor test (section 4.3), θ_max = 45° is
/// hhpso's choice.
struct VehicleLimits {
  double h_safe = 5.0;  ///< minimum clearance above terrain (m)
  /// The vehicle's collision radius (m): the plan keeps this clearance from every zone and
  /// H_safe plus it from the terrain (docs/model.md). 0, the default, is a point vehicle.
  double collision_radius = 0.0;
  double theta_max = 0.7853981633974483;  ///< maximum horizontal turn (rad), 45°
  /// Max climb slope α(z) = c[0] z² + c[1] z + c[2] (eq. 15), z absolute altitude.
  std::array<double, 3> climb = {-1.5377e-10, -2.6997e-5, 0.4211};
  /// Min glide slope β(z) = c[0] z² + c[1] z + c[2] (eq. 16).
  std::array<double, 3> glide = {2.5063e-9, -6.3014e-6, -0.3257};

  /// The clearance above the terrain every flown point keeps: H_safe + the collision radius.
  double terrain_clearance() const { return h_safe + collision_radius; }
  double max_climb(double z) const { return (climb[0] * z + climb[1]) * z + climb[2]; }
  double min_glide(double z) const { return (glide[0] * z + glide[1]) * z + glide[2]; }
};

/// Everything that defines a planning problem of the paper: the world and the preferences.
struct Scenario {
  std::string name = "custom";
  MapBounds bounds;
  Vector3 start = Vector3(5, 5, 10);
  Vector3 goal = Vector3(95, 95, 10);
  Terrain terrain;
  std::vector<Radar> radars;
  std::vector<Missile> missiles;
  std::vector<NoFlyZone> no_fly_zones;
  VehicleLimits limits;
  RadarModel radar_model;
  /// Objective weights ω1..ω5 (eq. 7): length, altitude, radar, missile, smoothness.
  std::array<double, 5> weights = {0.2, 0.1, 0.3, 0.3, 0.1};
  /// The `geo` block of an imported world as compact JSON text (an object), or empty: its
  /// coordinate frame, kept through read and write for the geographic exports
  /// (docs/real-worlds.md). The core does not read its fields.
  std::string geo;

  /// Throws InvalidInput naming the first bad field. Called by from_json.
  void validate() const;

  /// Parse and validate a scenario document (format: docs/scenario-format.md).
  static Scenario from_json(const std::string& text);
  /// Read a scenario file; errors name the file.
  static Scenario load(const std::string& path);
  /// Serialize. With `frozen`, the terrain is written as its explicit height grid, so that
  /// loading the result gives exactly the same height(x, y) whatever produced the terrain.
  std::string to_json(bool frozen = false, int indent = 2) const;
  /// Write atomically (temporary file, then rename): the file is whole or untouched.
  void save(const std::string& path, bool frozen = false) const;

 private:
  static Scenario parse(const std::string& text);  // from_json without the message clean-up
};

}  // namespace hhpso
