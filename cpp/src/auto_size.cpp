#include "hhpso/auto_size.hpp"

#include <algorithm>
#include <cmath>

namespace hhpso {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Narrowest width of a zone's footprint (for a polygon: the smallest extent over its edge
/// normals, which is exact for a convex polygon).
double footprint_width(const NoFlyZone& zone) {
  switch (zone.shape()) {
    case NoFlyZone::Shape::Cylinder: return 2.0 * zone.radius();
    case NoFlyZone::Shape::Box: return std::min(zone.length(), zone.width());
    case NoFlyZone::Shape::Polygon: break;
  }
  const Eigen::MatrixX2d& v = zone.vertices();
  const Eigen::Index k = v.rows();
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::RowVector2d edge = v.row((i + 1) % k) - v.row(i);
    const double len = edge.norm();
    if (len <= 0) continue;
    const Eigen::Vector2d normal(-edge(1) / len, edge(0) / len);
    const Eigen::VectorXd along = v * normal;
    best = std::min(best, along.maxCoeff() - along.minCoeff());
  }
  return best;
}

double terrain_feature(const Terrain& terrain) {
  if (terrain.is_flat()) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd& h = terrain.grid();
  const Eigen::Index rows = h.rows(), cols = h.cols();
  if (rows < 2 || cols < 2) return std::numeric_limits<double>::infinity();
  const double mean = h.mean();
  const double var = (h.array() - mean).square().mean();
  // Forward differences on the inner grid: the mean squared gradient.
  const double s = terrain.spacing();
  const Eigen::ArrayXXd gx = (h.rightCols(cols - 1) - h.leftCols(cols - 1)).array() / s;
  const Eigen::ArrayXXd gy = (h.bottomRows(rows - 1) - h.topRows(rows - 1)).array() / s;
  const double grad2 = gx.square().mean() + gy.square().mean();
  if (!(grad2 > 0) || !(var > 0)) return std::numeric_limits<double>::infinity();
  return 2.0 * kPi * std::sqrt(var / grad2);
}

}  // namespace

AutoSize::Scale AutoSize::scale(const Scenario& scenario) {
  Scale out;
  const Vector3 d = scenario.goal - scenario.start;
  out.straight_horizontal = std::hypot(d.x(), d.y());
  const double dz = d.z();
  const double z_low = std::min(scenario.start.z(), scenario.goal.z());
  const double z_high = std::max(scenario.start.z(), scenario.goal.z());
  const VehicleLimits& lim = scenario.limits;
  // The slope limit over the climb's altitude range, read at its ends (α and β are
  // quadratics; the ends bound them on the monotone ranges the vehicle profiles use).
  double slope = 0.0;
  if (dz > 0) slope = std::min(lim.max_climb(z_low), lim.max_climb(z_high));
  if (dz < 0) slope = std::min(-lim.min_glide(z_low), -lim.min_glide(z_high));
  if (slope > 0) out.required_horizontal = std::abs(dz) / slope;
  const double horizontal = std::max(out.straight_horizontal, out.required_horizontal);
  out.path_length = std::hypot(horizontal, dz);
  for (const NoFlyZone& zone : scenario.no_fly_zones) out.zone_width = std::min(out.zone_width, footprint_width(zone));
  out.terrain_feature = terrain_feature(scenario.terrain);
  return out;
}

int AutoSize::waypoints(const Scale& scale, int floor) {
  const double longest = std::min(kZoneFraction * scale.zone_width, kTerrainFraction * scale.terrain_feature);
  if (!std::isfinite(longest) || !(longest > 0)) return floor;
  const double needed = std::ceil(scale.path_length / longest) + 1.0;
  const int cap = std::max(floor, kMaxWaypoints);
  return needed >= cap ? cap : std::max(floor, static_cast<int>(needed));
}

ProblemOptions AutoSize::sized(const Scenario& scenario, ProblemOptions base) {
  base.waypoints = waypoints(scale(scenario), base.waypoints);
  return base;
}

}  // namespace hhpso
