#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hhpso/cost.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// Which constraint of the model a violation breaks (docs/model.md, "Constraints" and
/// "Success"; docs/the-model-made-definite.md for the strict checks).
enum class ViolationKind {
  Climb,           ///< g1 (eq. 13): segment `index` climbs steeper than α(z_i)
  Glide,           ///< g2 (eq. 14): segment `index` descends steeper than β(z_i)
  Turn,            ///< g3 (eq. 18): waypoint `index` turns by more than θ_max (0: after the lead-in)
  Altitude,        ///< g4 (eq. 19): waypoint `index` is less than H_safe above the terrain
  ZoneWaypoint,    ///< h1 (eq. 20): interior waypoint `index` is inside zone `zone`
  ZoneSegment,     ///< strict: segment `index` touches zone `zone` (SegmentZoneIntersector::hits)
  TerrainSegment,  ///< strict: segment `index` comes less than H_safe above the terrain
  // The world itself (index −1): no path of the scenario can be strictly successful.
  StartClearance,      ///< the start is less than H_safe above the terrain
  GoalClearance,       ///< the goal is less than H_safe above the terrain
  ClimbDistance,       ///< the goal is higher than the climb limit allows over the straight distance
  GlideDistance,       ///< the goal is lower than the glide limit allows over the straight distance
  StartZoneClearance,  ///< the start is within the vehicle's collision radius of zone `zone`
  GoalZoneClearance,   ///< the goal is within the vehicle's collision radius of zone `zone`
};

/// The short key of a kind ("climb", "zone_segment", …): what Python and JSON call it.
std::string violation_kind_name(ViolationKind kind);

/// One broken constraint where it breaks. `value` > 0 is how far it is broken, in the unit
/// of the constraint: for the g's the term whose largest is g (a slope, an angle in rad, a
/// height in m), so the largest value of a kind is the evaluation's g; 1 for a zone (h1
/// counts waypoints); for the world's kinds, metres of clearance or of horizontal distance
/// missing. `measured` is the quantity the constraint bounds (the slope, the turning angle,
/// the clearance, the horizontal distance S–T, an end's distance to a zone) and `limit` its
/// bound (α(z_i), β(z_i), θ_max, H_safe, the horizontal distance needed, the collision
/// radius); both NaN for the path's zones.
struct Violation {
  ViolationKind kind = ViolationKind::Climb;
  int index = -1;  ///< the waypoint or segment (segment i joins waypoints i and i + 1); −1: the world
  int zone = -1;   ///< the zone of ZoneWaypoint, ZoneSegment and the ends' zone clearances (its index in the
                   ///< scenario file), else −1
  double value = 0.0;
  double measured = 0.0;
  double limit = 0.0;
};

/// Every term of the constraints along a path, where it is: the values whose largest (or
/// count) the evaluation's g1..g4 and h1 are, and the strict checks segment by segment.
/// Computed by the cost model itself (each term is a CostModel evaluation of the one or
/// three waypoints it depends on), so each term equals the model's to the last bit.
struct ConstraintTerms {
  /// Segment i (n − 1): s_i − α(z_i), β(z_i) − s_i and the bounds α(z_i), β(z_i).
  Eigen::VectorXd climb, glide, climb_limit, glide_limit;
  /// Waypoint i (n): θ_i − θ_max at the interior waypoints (and at waypoint 0 after a
  /// lead-in that gives a heading), NaN where the model sees no turn.
  Eigen::VectorXd turn;
  /// Waypoint i (n): H_safe − (z_i − Map(x_i, y_i)); g4 takes the interior ones (the two
  /// ends for a path of two waypoints), the strict check all of them. `clearance` is
  /// z_i − Map(x_i, y_i) itself.
  Eigen::VectorXd altitude, clearance;
  /// Waypoint i (n): the lowest-indexed zone that holds it, −1 for none (h1 counts the
  /// interior waypoints that are in one).
  Eigen::VectorXi zone;
  /// Per zone k, the waypoints (ends included) inside it (NoFlyZone::contains).
  std::vector<std::vector<int>> zone_waypoints;
  /// Segment i (n − 1): the lowest clearance above the terrain along it (exact).
  Eigen::VectorXd segment_clearance;
  /// Per zone k, the segments that touch it, or come within the vehicle's collision radius of
  /// it (the planner's exact test, CostModel::segment_in_zone).
  std::vector<std::vector<int>> zone_segments;
  /// Per zone k, the index of the zone in the scenario file (zone_sources: the convex pieces
  /// of a non-convex polygon share it). Violations name zones by it.
  std::vector<int> zone_source;
  /// H_safe plus the vehicle's collision radius (VehicleLimits::terrain_clearance).
  double h_safe = 0.0, theta_max = 0.0;
};

/// The terms of `waypoints` (2..Limits::kMaxWaypoints finite points in the world box) flown
/// after `lead_in` (as CostModel::evaluate(waypoints, lead_in)); InvalidInput otherwise.
ConstraintTerms constraint_terms(const CostModel& model, const Points& waypoints, const Points& lead_in = Points(0, 3));

/// Every violation of the path, in the order of ViolationKind, each kind by index (then by
/// zone): empty exactly when CostModel::evaluate(waypoints, lead_in) is strictly successful.
std::vector<Violation> violations(const ConstraintTerms& terms);
std::vector<Violation> violations(const CostModel& model, const Points& waypoints,
                                  const Points& lead_in = Points(0, 3));

/// What keeps every path of the model's scenario from strict success (the world's kinds): a
/// start or goal below H_safe (plus the collision radius), a start or goal within the
/// vehicle's collision radius of a zone (the exact distance, zone_clearance.hpp: one
/// violation a zone of the scenario file, at its nearest convex piece), a climb or descent to
/// the goal steeper over the straight horizontal distance than the limits at either end's
/// altitude allow.
std::vector<Violation> world_violations(const CostModel& model);

/// The index in `v` (a violations() list) of the worst violation: the one behind the largest
/// term of CV (max(0, g)² for g1..g4 at the largest instance of its kind, h1 at the first
/// zone waypoint; eq. 29), else the strict check that fails (the first zone segment, then the
/// segment lowest over the terrain); −1 for none.
int worst_violation(const std::vector<Violation>& v);

}  // namespace hhpso
