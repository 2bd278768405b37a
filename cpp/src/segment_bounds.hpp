// Cheap exact lower bounds on the distance from a segment to a region, with which the
// certification skips FCL's distance queries that cannot give the least distance
// (terrain_surface.cpp, collision.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>

namespace hhpso::detail {

/// A bound skips an FCL query only when it is farther than the least distance so far by this
/// much: FCL's distances stray from the exact ones (which the bounds bound) by up to ~1e-6 m
/// (hhpso/certification.hpp's kCertificationTolerance is 1e-5), so whatever FCL could put
/// nearer than the least is still measured and the least is FCL's own.
constexpr double kBoundSlack = 1e-5;

/// Narrow [t0, t1] to the parameters where p + t·dp lies in [lo, hi]; false when none does.
inline bool clip_to_slab(double lo, double hi, double p, double dp, double& t0, double& t1) {
  if (dp == 0) return p >= lo && p <= hi;
  double ta = (lo - p) / dp, tb = (hi - p) / dp;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

/// sqrt(x² + y²) without std::hypot's care for overflow, which no coordinate within the
/// limits (1e10 m) needs, at a fraction of its cost.
inline double norm2(double x, double y) { return std::sqrt(x * x + y * y); }

inline double point_rect_distance(double x, double y, double x0, double x1, double y0, double y1) {
  return norm2(std::max({x0 - x, 0.0, x - x1}), std::max({y0 - y, 0.0, y - y1}));
}

/// Distance from (x, y) to the segment (ax, ay) + t·(dx, dy), t in [0, 1].
inline double point_segment_distance(double x, double y, double ax, double ay, double dx, double dy) {
  const double length2 = dx * dx + dy * dy;
  const double t = length2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / length2, 0.0, 1.0) : 0.0;
  return norm2(ax + t * dx - x, ay + t * dy - y);
}

/// Distance in the plane from the segment (ax, ay) + t·(dx, dy), t in [0, 1], to the
/// rectangle [x0, x1] × [y0, y1]: 0 when they meet, else the least of the ends' distances to
/// the rectangle and the corners' to the segment (two disjoint convex polygons are nearest
/// at a vertex of one of them).
inline double segment_rect_distance(double ax, double ay, double dx, double dy, double x0, double x1, double y0,
                                    double y1) {
  double t0 = 0, t1 = 1;
  if (clip_to_slab(x0, x1, ax, dx, t0, t1) && clip_to_slab(y0, y1, ay, dy, t0, t1)) return 0.0;
  double d =
      std::min(point_rect_distance(ax, ay, x0, x1, y0, y1), point_rect_distance(ax + dx, ay + dy, x0, x1, y0, y1));
  for (const double cx : {x0, x1})
    for (const double cy : {y0, y1}) d = std::min(d, point_segment_distance(cx, cy, ax, ay, dx, dy));
  return d;
}

/// Distance between the intervals [a0, a1] and [b0, b1] (0 when they overlap).
inline double interval_gap(double a0, double a1, double b0, double b1) { return std::max({b0 - a1, a0 - b1, 0.0}); }

}  // namespace hhpso::detail
