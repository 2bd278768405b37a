#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hhpso/types.hpp"

namespace hhpso {

/// A no-fly zone (eq. 3): a vertical prism over a box, circle or convex-polygon footprint,
/// between z_min and z_max. By default it reaches from below any ground to above any flight.
/// A non-convex polygon is several zones, its convex pieces (polygon_pieces), each of which
/// knows the whole outline it is part of (docs/scenario-format.md).
class NoFlyZone {
 public:
  enum class Shape { Box, Cylinder, Polygon };
  static constexpr double kDefaultZMin = -1.0e4;
  static constexpr double kDefaultZMax = 1.0e4;

  /// Box footprint centred at (cx, cy), side lengths `length` (along the yaw direction) and
  /// `width`, rotated by `yaw` radians about z.
  static NoFlyZone box(double cx, double cy, double length, double width, double yaw, double z_min = kDefaultZMin,
                       double z_max = kDefaultZMax);
  static NoFlyZone cylinder(double cx, double cy, double radius, double z_min = kDefaultZMin,
                            double z_max = kDefaultZMax);
  /// Convex polygon footprint, vertices (k × 2) in either winding; stored counter-clockwise.
  static NoFlyZone polygon(const Eigen::MatrixX2d& vertices, double z_min = kDefaultZMin, double z_max = kDefaultZMax);
  /// Any simple polygon footprint (convex or not, either winding): one zone if it is convex,
  /// else its convex pieces (polygon_partition.hpp), whose union is exactly the polygon.
  /// InvalidInput for a self-intersecting outline, naming the crossing edges.
  static std::vector<NoFlyZone> polygon_pieces(const Eigen::MatrixX2d& vertices, double z_min = kDefaultZMin,
                                               double z_max = kDefaultZMax);

  /// Analytic point-in-prism test (boundary counts as inside).
  bool contains(const Vector3& p) const {
    if (p.z() < z_min_ || p.z() > z_max_) return false;
    if (p.x() < lo_.x() || p.x() > hi_.x() || p.y() < lo_.y() || p.y() > hi_.y()) return false;
    return contains_xy(p.x(), p.y());
  }
  bool contains_xy(double x, double y) const {  // inline: the hot path calls it
    if (shape_ == Shape::Cylinder) {
      const double dx = x - center_.x(), dy = y - center_.y();
      return dx * dx + dy * dy <= radius_ * radius_;
    }
    // Counter-clockwise convex polygon: inside when left of (or on) every edge, the edge from
    // vertex i to vertex j = i + 1 (the last one closing to 0; taken first, so that the loop
    // has no branch on the wrap).
    const Eigen::Index k = vertices_.rows();
    for (Eigen::Index i = k - 1, j = 0; j < k; i = j++) {
      const double ex = vertices_(j, 0) - vertices_(i, 0), ey = vertices_(j, 1) - vertices_(i, 1);
      if (ex * (y - vertices_(i, 1)) - ey * (x - vertices_(i, 0)) < 0) return false;
    }
    return true;
  }

  Shape shape() const { return shape_; }
  Eigen::Vector2d center() const { return center_; }
  double length() const { return length_; }
  double width() const { return width_; }
  double yaw() const { return yaw_; }
  double radius() const { return radius_; }  ///< cylinder radius
  double z_min() const { return z_min_; }
  double z_max() const { return z_max_; }
  /// Footprint vertices, counter-clockwise (box: 4; polygon: as given; cylinder: empty).
  const Eigen::MatrixX2d& vertices() const { return vertices_; }
  /// Footprint outline for drawing (cylinder: a 64-gon).
  Eigen::MatrixX2d outline() const;
  /// Whether this zone is a convex piece of a non-convex polygon.
  bool is_piece() const { return whole_ != nullptr; }
  /// The outline of the polygon this zone is a piece of (counter-clockwise), else vertices().
  const Eigen::MatrixX2d& whole_vertices() const { return whole_ ? *whole_ : vertices_; }
  /// Pieces of one polygon share their whole outline (the same object).
  bool same_whole(const NoFlyZone& other) const { return whole_ && whole_ == other.whole_; }
  /// Radius of the smallest circle about center() holding the footprint.
  double circumradius() const { return circumradius_; }
  double area() const;
  /// Footprint bounding box.
  Eigen::Vector2d lower() const { return lo_; }
  Eigen::Vector2d upper() const { return hi_; }

 private:
  void finish();

  Shape shape_ = Shape::Box;
  Eigen::Vector2d center_ = Eigen::Vector2d::Zero();
  double length_ = 0, width_ = 0, yaw_ = 0, radius_ = 0;
  double z_min_ = kDefaultZMin, z_max_ = kDefaultZMax;
  Eigen::MatrixX2d vertices_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  double circumradius_ = 0;
  std::shared_ptr<const Eigen::MatrixX2d> whole_;  // set on the pieces of a non-convex polygon
};

/// For each zone of a list, the index of the zone the user wrote (the scenario JSON's
/// no_fly_zones index): consecutive pieces of one polygon share one.
std::vector<int> zone_sources(const std::vector<NoFlyZone>& zones);

}  // namespace hhpso
