#pragma once

#include <vector>

#include "hhpso/no_fly_zone.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// Exact, allocation-free segment tests against the no-fly zones (vertical prisms), for use
/// inside a search: a straight segment is clipped to the zone's z range, then against the
/// footprint's edges (box, convex polygon) or its circle (cylinder). Touching counts as a
/// hit, as with FCL. A uniform grid over the zones' footprints and a bounding-box test cull
/// before the exact test. Immutable and safe to share between threads.
class SegmentZoneIntersector {
 public:
  explicit SegmentZoneIntersector(const std::vector<NoFlyZone>& zones);
  /// Does segment a→b touch zone `zone`?
  bool hits(int zone, const Vector3& a, const Vector3& b) const;
  /// The number of segments of the polyline (n points, row-major n × 3) that touch any zone.
  int segments_hit(const double* waypoints, int n) const;
  /// The same for `count` polylines of n points as a structure of arrays (coordinate c of
  /// point i of polyline p at soa[(3 i + c) · stride + p], the layout of
  /// Problem::BatchWorkspace::waypoints): out[p] = segments_hit of polyline p. The broad
  /// phase runs across the polylines, a segment at a time, without branches; the exact test
  /// only where a zone is near. The lanes count..stride−1 may be read (whole vectors), never
  /// used: finite values there are fastest.
  void segments_hit(const double* soa, int n, int stride, int count, int* out) const;
  /// Index of the first segment of the polyline that touches a zone, or −1: the exact
  /// strict check (the same answer as CollisionWorld::first_segment_hit, without FCL).
  int first_segment_hit(const double* waypoints, int n) const;
  bool empty() const { return zones_.empty(); }

 private:
  struct Zone {
    double x0, y0, x1, y1;  // footprint bounding box
    double z0, z1;
    double cx, cy, r2;  // cylinder
    int first, count;   // vertices (counter-clockwise) in vertices_; count 0: cylinder
  };
  bool hits(const Zone& z, const double* a, const double* b) const;
  /// Does the segment from ab[0..2] to ab[3..5] touch any zone (broad phase, then the exact
  /// test)?
  bool segment_hits(const double* ab) const;
  /// Does segment a→b touch any of the zones whose bits are set?
  bool hits_any(unsigned long long zones, const double* a, const double* b) const;
  /// The batch's broad phase (segment_zone_intersector.cpp), once per instruction set.
  void near_zones(const double* ax, int stride, int lanes, unsigned long long* near) const;
  void near_zones_baseline(const double* ax, int stride, int lanes, unsigned long long* near) const;
  void near_zones_avx2(const double* ax, int stride, int lanes, unsigned long long* near) const;
  std::vector<Zone> zones_;
  std::vector<double> vertices_;  // x, y pairs
  // Grid over the union of the footprints: cells_[c] .. cells_[c + 1] index items_.
  double gx0_ = 0, gy0_ = 0, gx1_ = 0, gy1_ = 0, cell_ = 1, inv_cell_ = 1;
  int gnx_ = 0, gny_ = 0;
  std::vector<int> cells_, items_;
  // With at most kMaskZones zones, each cell's zones also as a bit mask: a segment within
  // two cells a side (the usual waypoint segment) ORs its cells' masks, and tests each zone
  // once, with no loop over empty cells.
  static constexpr int kMaskZones = 64;
  std::vector<unsigned long long> masks_;
};

}  // namespace hhpso
