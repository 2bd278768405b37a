// Exact distances to the no-fly zones (hhpso/zone_clearance.hpp): the strict check of a
// vehicle with a collision radius (docs/model.md), and what FCL's certification is checked
// against (tests/cpp/test_certification.cpp).
#include "hhpso/zone_clearance.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/limits.hpp"

namespace hhpso {

namespace {

/// Distance from (x, y) to the footprint (0 inside).
double footprint_distance(const NoFlyZone& zone, double x, double y) {
  if (zone.shape() == NoFlyZone::Shape::Cylinder) {
    const double d = std::hypot(x - zone.center().x(), y - zone.center().y()) - zone.radius();
    return std::max(d, 0.0);
  }
  if (zone.contains_xy(x, y)) return 0.0;
  const Eigen::MatrixX2d& v = zone.vertices();
  const Eigen::Index k = v.rows();
  double best = INFINITY;
  for (Eigen::Index i = k - 1, j = 0; j < k; i = j++) {
    const double ex = v(j, 0) - v(i, 0), ey = v(j, 1) - v(i, 1);
    const double px = x - v(i, 0), py = y - v(i, 1);
    const double ee = ex * ex + ey * ey;
    const double t = ee > 0 ? std::min(std::max((px * ex + py * ey) / ee, 0.0), 1.0) : 0.0;
    best = std::min(best, std::hypot(px - t * ex, py - t * ey));
  }
  return best;
}

}  // namespace

double zone_distance(const NoFlyZone& zone, const Vector3& p) {
  const double z0 = std::max(zone.z_min(), -Limits::kMaxCoordinate);
  const double z1 = std::min(zone.z_max(), Limits::kMaxCoordinate);
  const double dz = std::max({z0 - p.z(), p.z() - z1, 0.0});
  return std::hypot(footprint_distance(zone, p.x(), p.y()), dz);
}

double zone_distance(const NoFlyZone& zone, const Vector3& a, const Vector3& b) {
  const Vector3 d = b - a;
  const double length = d.norm();
  auto f = [&](double t) { return zone_distance(zone, a + t * d); };
  double best = std::min(f(0.0), f(1.0));
  if (!(length * 1.0 > kZoneDistanceTolerance) || best == 0.0) return best;
  // Golden section on the convex f over [0, 1]: the minimiser stays in [lo, hi], where f is
  // |b − a|-Lipschitz, so f(c) is within |b − a| · (hi − lo) of the minimum.
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double c = hi - g * (hi - lo), e = lo + g * (hi - lo);
  double fc = f(c), fe = f(e);
  while (length * (hi - lo) > kZoneDistanceTolerance && hi - lo > 1e-16) {
    if (fc <= fe) {
      hi = e;
      e = c;
      fe = fc;
      c = hi - g * (hi - lo);
      fc = f(c);
    } else {
      lo = c;
      c = e;
      fc = fe;
      e = lo + g * (hi - lo);
      fe = f(e);
    }
    if (std::min(fc, fe) == 0.0) return 0.0;
  }
  return std::min({best, fc, fe});
}

ZoneClearanceTest::ZoneClearanceTest(const std::vector<NoFlyZone>& zones, double radius)
    : zones_(zones), radius_(radius) {}

bool ZoneClearanceTest::segment_within(const double* a, const double* b) const {
  const double r = radius_;
  for (const NoFlyZone& z : zones_) {
    // The footprint's box and the z range grown by r first.
    if (std::max(a[0], b[0]) < z.lower().x() - r || std::min(a[0], b[0]) > z.upper().x() + r ||
        std::max(a[1], b[1]) < z.lower().y() - r || std::min(a[1], b[1]) > z.upper().y() + r ||
        std::max(a[2], b[2]) < z.z_min() - r || std::min(a[2], b[2]) > z.z_max() + r)
      continue;
    if (zone_distance(z, Vector3(a[0], a[1], a[2]), Vector3(b[0], b[1], b[2])) <= r) return true;
  }
  return false;
}

int ZoneClearanceTest::first_segment_within(const double* w, int n) const {
  for (int s = 0; s + 1 < n; ++s)
    if (segment_within(w + 3 * s, w + 3 * s + 3)) return s;
  return -1;
}

int ZoneClearanceTest::segments_within(const double* w, int n) const {
  int count = 0;
  for (int s = 0; s + 1 < n; ++s) count += segment_within(w + 3 * s, w + 3 * s + 3);
  return count;
}

}  // namespace hhpso
