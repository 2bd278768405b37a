#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "hhpso/no_fly_zone.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// The no-fly zones as FCL collision objects in a dynamic-AABB-tree broad phase.
/// Used for the exact segment-level checks (strict success) and to cross-check the
/// analytic point tests of the hot path. Immutable after construction and safe to query
/// from several threads.
class CollisionWorld {
 public:
  explicit CollisionWorld(const std::vector<NoFlyZone>& zones);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  std::size_t size() const;
  /// Index of a zone holding point p (FCL query), or −1.
  int zone_containing(const Vector3& p) const;
  /// Index of a zone that the segment a→b (a capsule of the given radius) touches, or −1.
  int zone_hit_by_segment(const Vector3& a, const Vector3& b, double radius = 0.0) const;
  /// Index of the first segment of the polyline that touches a zone, or −1.
  int first_segment_hit(const Points& polyline, double radius = 0.0) const;
  /// FCL's distance from the capsule of the given radius (at least 1e-9) along a→b to the
  /// nearest zone: 0 when it touches one, +inf with no zone; that zone's index in `zone`
  /// (−1 with none). FCL's GJK runs to 1e-9 m: the distance is within 1e-6 m of the exact one
  /// (zone_clearance.hpp). Only distances below `cutoff` are sought: a zone whose bounding
  /// box is no nearer is not measured, and with none nearer the value is `cutoff` (zone −1).
  double capsule_distance(const Vector3& a, const Vector3& b, double radius, int* zone = nullptr,
                          double cutoff = INFINITY) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hhpso
