#pragma once

#include <memory>

#include "hhpso/collision.hpp"
#include "hhpso/evaluation.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/segment_zone_intersector.hpp"
#include "hhpso/zone_clearance.hpp"

namespace hhpso {

namespace detail {
struct BroadPhaseGrid;
}

/// Throws InvalidInput unless waypoints are 2..Limits::kMaxWaypoints finite points inside
/// `box` (the checks every evaluation and the certification make of a path).
void check_waypoints(const Points& waypoints, const WorldBox& box);

/// The five objectives and four constraints of the paper over a list of waypoints.
///
/// Built once per scenario; evaluating allocates nothing. A uniform grid over the map
/// (the broad phase) lists for each cell the threats and zones that can reach it, so a
/// waypoint is tested exactly only against those. The segment-level checks of strict success
/// use the exact analytic SegmentZoneIntersector (FCL's CollisionWorld, which gives the same
/// answers ~50 times slower, stays for cross-checks and queries); for a vehicle with a
/// collision radius r, the exact distance test (ZoneClearanceTest) and H_safe + r above the
/// terrain. Safe to use from several threads at once.
class CostModel {
 public:
  explicit CostModel(const Scenario& scenario);

  const Scenario& scenario() const { return scenario_; }
  const CollisionWorld& collision_world() const { return world_; }
  const SegmentZoneIntersector& segment_test() const { return segment_test_; }

  /// Hot path: everything but strict_success, for n waypoints stored row-major (n × 3).
  void evaluate(const double* waypoints, int n, Evaluation& out) const;
  /// Batch form of the hot path: `count` paths of n waypoints each as a structure of arrays,
  /// coordinate c of waypoint i of path p at soa[(3 i + c) · stride + p] (stride >= count),
  /// so that the loops over the paths vectorize. Gives out[p] equal, to the last bit, to
  /// evaluate() of path p: with stride 1 and one path the layout is the row-major n × 3
  /// array, and both run the same code. The lanes count..stride−1 of each row may be read
  /// (whole vectors are cheaper than remainders) but never change out[0, count): a stride
  /// rounded up to a multiple of kBatchBlock with finite values there is fastest.
  void evaluate_batch(const double* soa, int n, int stride, int count, Evaluation* out) const;
  /// evaluate_batch's vector loops run over whole blocks of this many paths where the stride
  /// has room (8: two AVX2 vectors of doubles, four SSE2 ones).
  static constexpr int kBatchBlock = 8;
  /// Full evaluation including the strict (segment-level) checks. Validates the array:
  /// it must be (n, 3) with n >= 2 and finite, else InvalidInput.
  Evaluation evaluate(const Points& waypoints) const;
  /// The strict checks alone; fills first_segment_in_nfz and min_polyline_clearance and
  /// returns whether both pass. Validates the array like evaluate().
  bool polyline_clear(const Points& waypoints, Evaluation& out) const;
  /// The strict zone check of one segment against zone k (an index of the scenario's
  /// no_fly_zones): does a→b touch it, or come within the vehicle's collision radius of it?
  bool segment_in_zone(int zone, const Vector3& a, const Vector3& b) const;
  /// How many segments of the polyline (n points, row-major n × 3) fail the strict zone check.
  int segments_in_zones(const double* waypoints, int n) const;
  /// The box every waypoint must lie in (MapBounds::world()).
  const WorldBox& world_box() const { return world_box_; }
  /// Throws InvalidInput unless waypoints are 2..Limits::kMaxWaypoints finite points inside
  /// the world box.
  void check_waypoints(const Points& waypoints) const;

  // A lead-in: fixed points flown before the path's first waypoint (the paper's replanning,
  // section 4.3: "we add the last three points of the previous plan to the next plan, and
  // calculate the turning angle according to (12)"). Only the turning terms see it: the
  // turn at the first waypoint, between the heading the vehicle arrives with and the first
  // segment, joins the turns at the interior waypoints. The lead-in's own turns are the past
  // and count for nothing; length, altitude, threats, slopes and zones stay those of the path.

  /// The horizontal heading (x, y) a lead-in gives at `first`: the direction of the last
  /// segment of the polyline lead_in + [first] that has a horizontal length, or (0, 0) when
  /// none has (no lead-in, or a vertical one).
  static Eigen::Vector2d lead_in_heading(const Points& lead_in, const Vector3& first);
  /// Add the turn at the first waypoint after `heading` to a hot-path evaluation `e` of the n
  /// waypoints: θ_0 by eq. 12 (0 when the heading or the first segment has no horizontal
  /// length), f5 the mean over the n − 1 turns θ_0..θ_{n−2}, g3 their largest minus θ_max;
  /// CV, F, success (and a strict_success already set) follow. Reads only the first two
  /// waypoints (n is the path's count). Allocation-free.
  void add_lead_in_turn(const double* waypoints, int n, const Eigen::Vector2d& heading, Evaluation& e) const;
  /// Full evaluation of `waypoints` flown after `lead_in` (0..Limits::kMaxLeadIn finite points
  /// in the world box, else InvalidInput); an empty lead-in gives evaluate(waypoints).
  Evaluation evaluate(const Points& waypoints, const Points& lead_in) const;
  /// Throws InvalidInput unless `lead_in` holds at most Limits::kMaxLeadIn finite points
  /// inside the world box.
  void check_lead_in(const Points& lead_in) const;

 private:
  /// polyline_clear() of n checked waypoints (row-major n × 3).
  bool polyline_clear(const double* waypoints, int n, Evaluation& out) const;
  /// The batch kernel built for each instruction set (hhpso/isa.hpp), in cost_kernels.cpp.
  struct Kernels;

  Scenario scenario_;
  WorldBox world_box_;
  CollisionWorld world_;
  SegmentZoneIntersector segment_test_;
  // With a collision radius: the exact distance test (the intersector answers for radius 0).
  ZoneClearanceTest clearance_test_;
  // The broad phase (cpp/src/cost_grid.hpp): built once, read-only, shared by copies.
  std::shared_ptr<const detail::BroadPhaseGrid> grid_;
};

}  // namespace hhpso
