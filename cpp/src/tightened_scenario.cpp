#include "hhpso/tightened_scenario.hpp"

#include <algorithm>

#include <Eigen/Core>

namespace hhpso {

namespace {

// Offset a convex counter-clockwise polygon outward by d (edges moved along their normals,
// new vertices where neighbouring offset edges meet).
Eigen::MatrixX2d offset_polygon(const Eigen::MatrixX2d& v, double d) {
  const Eigen::Index k = v.rows();
  Eigen::MatrixX2d out(k, 2);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector2d prev = v.row((i + k - 1) % k), cur = v.row(i), next = v.row((i + 1) % k);
    Eigen::Vector2d e1 = (cur - prev).normalized(), e2 = (next - cur).normalized();
    Eigen::Vector2d n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());  // outward for CCW
    Eigen::Vector2d bis = n1 + n2;
    const double c = bis.norm();
    if (c < 1e-12) {
      out.row(i) = cur + d * n1;
      continue;
    }
    bis /= c;
    const double cos_half = std::max(bis.dot(n1), 1e-6);
    out.row(i) = cur + bis * (d / cos_half);
  }
  return out;
}

}  // namespace

NoFlyZone inflated_zone(const NoFlyZone& z, double d) {
  const double z0 = z.z_min() - d, z1 = z.z_max() + d;
  switch (z.shape()) {
    case NoFlyZone::Shape::Box:
      return NoFlyZone::box(z.center().x(), z.center().y(), z.length() + 2 * d, z.width() + 2 * d, z.yaw(), z0, z1);
    case NoFlyZone::Shape::Cylinder: return NoFlyZone::cylinder(z.center().x(), z.center().y(), z.radius() + d, z0, z1);
    case NoFlyZone::Shape::Polygon: return NoFlyZone::polygon(offset_polygon(z.vertices(), d), z0, z1);
  }
  return z;
}

Scenario tightened_scenario(const Scenario& scenario, const ConstraintMargins& m) {
  Scenario s = scenario;
  s.limits.h_safe += m.altitude;
  s.limits.theta_max = std::max(s.limits.theta_max - m.turn, 1e-3);
  s.limits.climb[2] -= m.slope;
  s.limits.glide[2] += m.slope;
  if (m.nfz != 0.0) {
    for (NoFlyZone& z : s.no_fly_zones) {
      const NoFlyZone inflated = inflated_zone(z, m.nfz);
      // A zone whose margin would hold the start or the goal keeps its size: every path
      // would otherwise be infeasible to the search from its first waypoint.
      if (!inflated.contains(s.start) && !inflated.contains(s.goal)) z = inflated;
    }
  }
  return s;
}

}  // namespace hhpso
