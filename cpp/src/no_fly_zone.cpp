#include "hhpso/no_fly_zone.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/polygon_partition.hpp"

namespace hhpso {
namespace {

using detail::num;

void check_z(double z_min, double z_max) {
  if (!std::isfinite(z_min) || !std::isfinite(z_max) || !(z_max > z_min))
    throw InvalidInput("no-fly zone z range must be finite with z_max > z_min, got [" + num(z_min) + ", " + num(z_max) +
                       "]");
}

/// Footprint coordinates and sizes stay within Limits::kMaxCoordinate, so the collision
/// geometry is always finite (a zone's z range may be larger: it is clipped).
void check_coordinate(double v, const char* what) {
  if (!std::isfinite(v) || std::abs(v) > Limits::kMaxCoordinate)
    throw InvalidInput(std::string("no-fly zone ") + what + " must be finite and within +-" +
                       num(Limits::kMaxCoordinate) + ", got " + num(v));
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

NoFlyZone NoFlyZone::box(double cx, double cy, double length, double width, double yaw, double z_min, double z_max) {
  check_coordinate(cx, "center[0]");
  check_coordinate(cy, "center[1]");
  if (!(length > 0) || !(length <= Limits::kMaxCoordinate))
    throw InvalidInput("no-fly zone size[0] must be in (0, " + num(Limits::kMaxCoordinate) + "], got " + num(length));
  if (!(width > 0) || !(width <= Limits::kMaxCoordinate))
    throw InvalidInput("no-fly zone size[1] must be in (0, " + num(Limits::kMaxCoordinate) + "], got " + num(width));
  if (!std::isfinite(yaw)) throw InvalidInput("no-fly zone yaw must be finite");
  check_z(z_min, z_max);
  NoFlyZone z;
  z.shape_ = Shape::Box;
  z.center_ = {cx, cy};
  z.length_ = length;
  z.width_ = width;
  z.yaw_ = yaw;
  z.z_min_ = z_min;
  z.z_max_ = z_max;
  const Eigen::Vector2d ax(std::cos(yaw), std::sin(yaw)), ay(-std::sin(yaw), std::cos(yaw));
  const double hl = length / 2, hw = width / 2;
  z.vertices_.resize(4, 2);
  z.vertices_.row(0) = z.center_ - hl * ax - hw * ay;
  z.vertices_.row(1) = z.center_ + hl * ax - hw * ay;
  z.vertices_.row(2) = z.center_ + hl * ax + hw * ay;
  z.vertices_.row(3) = z.center_ - hl * ax + hw * ay;
  z.finish();
  return z;
}

NoFlyZone NoFlyZone::cylinder(double cx, double cy, double radius, double z_min, double z_max) {
  check_coordinate(cx, "center[0]");
  check_coordinate(cy, "center[1]");
  if (!(radius > 0) || !(radius <= Limits::kMaxCoordinate))
    throw InvalidInput("no-fly zone radius must be in (0, " + num(Limits::kMaxCoordinate) + "], got " + num(radius));
  check_z(z_min, z_max);
  NoFlyZone z;
  z.shape_ = Shape::Cylinder;
  z.center_ = {cx, cy};
  z.radius_ = radius;
  z.z_min_ = z_min;
  z.z_max_ = z_max;
  z.vertices_.resize(0, 2);
  z.finish();
  return z;
}

NoFlyZone NoFlyZone::polygon(const Eigen::MatrixX2d& vertices, double z_min, double z_max) {
  const Eigen::Index k = vertices.rows();
  if (k < 3) throw InvalidInput("no-fly zone vertices must hold >= 3 points, got " + std::to_string(k));
  if (k > Limits::kMaxPolygonVertices)
    throw InvalidInput("no-fly zone vertices must hold at most " + std::to_string(Limits::kMaxPolygonVertices) +
                       " points, got " + std::to_string(k));
  for (Eigen::Index i = 0; i < k; ++i)
    for (int d = 0; d < 2; ++d)
      if (!std::isfinite(vertices(i, d)) || std::abs(vertices(i, d)) > Limits::kMaxCoordinate)
        throw InvalidInput("no-fly zone vertices[" + std::to_string(i) + "][" + std::to_string(d) +
                           "] must be finite and within +-" + num(Limits::kMaxCoordinate) + ", got " +
                           num(vertices(i, d)));
  check_z(z_min, z_max);
  for (Eigen::Index i = 0; i < k; ++i)
    if (vertices.row(i) == vertices.row((i + 1) % k))
      throw InvalidInput("no-fly zone vertices[" + std::to_string((i + 1) % k) + "] repeats vertices[" +
                         std::to_string(i) + "] (" + num(vertices(i, 0)) + ", " + num(vertices(i, 1)) +
                         "): a polygon's consecutive vertices must differ");
  // Signed area fixes the winding; every turn must then have the same sign (convexity).
  double area2 = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector2d a = vertices.row(i), b = vertices.row((i + 1) % k);
    area2 += cross(a, b);
  }
  if (std::abs(area2) < 1e-12) throw InvalidInput("no-fly zone polygon has zero area");
  NoFlyZone z;
  z.shape_ = Shape::Polygon;
  z.z_min_ = z_min;
  z.z_max_ = z_max;
  z.vertices_ = vertices;
  if (area2 < 0) z.vertices_ = vertices.colwise().reverse();
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector2d a = z.vertices_.row(i), b = z.vertices_.row((i + 1) % k), c = z.vertices_.row((i + 2) % k);
    if (cross(b - a, c - b) < -1e-12)
      throw InvalidInput("no-fly zone polygon must be convex (polygon_pieces splits a non-convex one)");
  }
  // Turns all of one sign do not make a convex polygon: a pentagram's do too, going round
  // twice. A simple convex polygon turns by exactly 2π in all.
  double turning = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector2d a = z.vertices_.row(i), b = z.vertices_.row((i + 1) % k), c = z.vertices_.row((i + 2) % k);
    const Eigen::Vector2d e1 = b - a, e2 = c - b;
    if (e1.squaredNorm() > 0 && e2.squaredNorm() > 0) turning += std::atan2(cross(e1, e2), e1.dot(e2));
  }
  if (std::abs(turning - 2 * M_PI) > 1e-6)
    throw InvalidInput("no-fly zone polygon must be convex and simple, but its edges wind round " +
                       num(turning / (2 * M_PI)) + " times (a star or self-intersecting outline?)");
  z.center_ = z.vertices_.colwise().mean().transpose();
  z.finish();
  return z;
}

std::vector<NoFlyZone> NoFlyZone::polygon_pieces(const Eigen::MatrixX2d& vertices, double z_min, double z_max) {
  // polygon() checks the vertex count, values, repeats, area and the z range; a convex
  // polygon is that and no more. Otherwise the outline must be simple to be split.
  const Eigen::Index k = vertices.rows();
  if (k < 3 || k > Limits::kMaxPolygonVertices || !vertices.allFinite() ||
      vertices.cwiseAbs().maxCoeff() > Limits::kMaxCoordinate)
    return {polygon(vertices, z_min, z_max)};  // its message
  check_z(z_min, z_max);
  for (Eigen::Index i = 0; i < k; ++i)
    if (vertices.row(i) == vertices.row((i + 1) % k)) return {polygon(vertices, z_min, z_max)};
  const Eigen::MatrixX2d ccw = simple_polygon_ccw(vertices);
  if (is_convex_ccw(ccw)) return {polygon(vertices, z_min, z_max)};
  auto whole = std::make_shared<const Eigen::MatrixX2d>(ccw);
  std::vector<NoFlyZone> pieces;
  for (const Eigen::MatrixX2d& piece : convex_partition(ccw)) {
    pieces.push_back(polygon(piece, z_min, z_max));
    pieces.back().whole_ = whole;
  }
  return pieces;
}

std::vector<int> zone_sources(const std::vector<NoFlyZone>& zones) {
  std::vector<int> out(zones.size());
  int source = -1;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    if (i == 0 || !zones[i].same_whole(zones[i - 1])) ++source;
    out[i] = source;
  }
  return out;
}

void NoFlyZone::finish() {
  if (shape_ == Shape::Cylinder) {
    lo_ = center_.array() - radius_;
    hi_ = center_.array() + radius_;
    circumradius_ = radius_;
    return;
  }
  lo_ = vertices_.colwise().minCoeff().transpose();
  hi_ = vertices_.colwise().maxCoeff().transpose();
  circumradius_ = 0;
  for (Eigen::Index i = 0; i < vertices_.rows(); ++i)
    circumradius_ = std::max(circumradius_, (Eigen::Vector2d(vertices_.row(i)) - center_).norm());
}

Eigen::MatrixX2d NoFlyZone::outline() const {
  if (shape_ != Shape::Cylinder) return vertices_;
  constexpr int kSides = 64;
  Eigen::MatrixX2d out(kSides, 2);
  for (int i = 0; i < kSides; ++i) {
    const double a = 2 * M_PI * i / kSides;
    out(i, 0) = center_.x() + radius_ * std::cos(a);
    out(i, 1) = center_.y() + radius_ * std::sin(a);
  }
  return out;
}

double NoFlyZone::area() const {
  if (shape_ == Shape::Cylinder) return M_PI * radius_ * radius_;
  double area2 = 0;
  const Eigen::Index k = vertices_.rows();
  for (Eigen::Index i = 0; i < k; ++i)
    area2 += cross(vertices_.row(i).transpose(), vertices_.row((i + 1) % k).transpose());
  return area2 / 2;
}

}  // namespace hhpso
