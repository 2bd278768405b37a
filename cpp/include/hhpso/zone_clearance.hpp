#pragma once

#include <vector>

#include "hhpso/no_fly_zone.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// Euclidean distance from point p to the zone's prism (0 inside or on it), exact: the
/// prism is the product of its footprint and its z range, so the distance is the root of
/// the footprint's and the z range's squared distances. The z range is clipped to
/// ±Limits::kMaxCoordinate, as in the collision checks.
double zone_distance(const NoFlyZone& zone, const Vector3& p);

/// Euclidean distance from the segment a→b to the zone's prism. The distance along a line
/// to a convex set is convex, so a golden-section search over the segment finds its
/// minimum; it stops when |b − a| times the bracket is below kZoneDistanceTolerance, which
/// bounds the error of the value returned.
double zone_distance(const NoFlyZone& zone, const Vector3& a, const Vector3& b);
constexpr double kZoneDistanceTolerance = 1e-9;

/// The strict zone check for a vehicle of collision radius r > 0: a segment fails when it
/// comes within r of a zone (distance <= r: touching the capsule counts, as with FCL). The
/// zones' footprint boxes grown by r cull before the exact distance. For r = 0 the exact
/// segment test (SegmentZoneIntersector) answers the same faster. Immutable, thread-safe.
class ZoneClearanceTest {
 public:
  ZoneClearanceTest(const std::vector<NoFlyZone>& zones, double radius);
  double radius() const { return radius_; }
  /// Does segment a→b come within the radius of any zone?
  bool segment_within(const double* a, const double* b) const;
  /// Index of the first segment of the polyline (n points, row-major n × 3) within the
  /// radius of a zone, or −1.
  int first_segment_within(const double* waypoints, int n) const;
  /// How many of its segments are.
  int segments_within(const double* waypoints, int n) const;

 private:
  std::vector<NoFlyZone> zones_;
  double radius_ = 0;
};

}  // namespace hhpso
