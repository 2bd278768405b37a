// No-fly zones: the analytic point-in-prism test against FCL on random points.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hhpso/collision.hpp"
#include "hhpso/error.hpp"
#include "hhpso/no_fly_zone.hpp"

using namespace hhpso;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBoundary = 1e-6;  // points this close to a face are skipped

// Distance from (x, y) to the footprint's boundary, computed independently of NoFlyZone.
double boundary_distance(const NoFlyZone& z, double x, double y) {
  switch (z.shape()) {
    case NoFlyZone::Shape::Box: {
      const double c = std::cos(z.yaw()), s = std::sin(z.yaw());
      const double dx = x - z.center().x(), dy = y - z.center().y();
      const double u = c * dx + s * dy, v = -s * dx + c * dy;
      return std::min(std::abs(std::abs(u) - z.length() / 2), std::abs(std::abs(v) - z.width() / 2));
    }
    case NoFlyZone::Shape::Cylinder: return std::abs(std::hypot(x - z.center().x(), y - z.center().y()) - z.radius());
    case NoFlyZone::Shape::Polygon: {
      const auto& v = z.vertices();
      double best = 1e300;
      for (int i = 0; i < v.rows(); ++i) {  // distance to each edge's line (conservative)
        const Eigen::Vector2d a = v.row(i), b = v.row((i + 1) % v.rows());
        const Eigen::Vector2d e = (b - a).normalized();
        best = std::min(best, std::abs(e.x() * (y - a.y()) - e.y() * (x - a.x())));
      }
      return best;
    }
  }
  return 0;
}

// Independent point-in-footprint answer.
bool inside_reference(const NoFlyZone& z, const Vector3& p) {
  if (p.z() < z.z_min() || p.z() > z.z_max()) return false;
  switch (z.shape()) {
    case NoFlyZone::Shape::Box: {
      const double c = std::cos(z.yaw()), s = std::sin(z.yaw());
      const double dx = p.x() - z.center().x(), dy = p.y() - z.center().y();
      return std::abs(c * dx + s * dy) <= z.length() / 2 && std::abs(-s * dx + c * dy) <= z.width() / 2;
    }
    case NoFlyZone::Shape::Cylinder: return std::hypot(p.x() - z.center().x(), p.y() - z.center().y()) <= z.radius();
    case NoFlyZone::Shape::Polygon: {
      const auto& v = z.vertices();  // counter-clockwise: inside is left of every edge
      for (int i = 0; i < v.rows(); ++i) {
        const Eigen::Vector2d a = v.row(i), b = v.row((i + 1) % v.rows());
        if ((b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x()) < 0) return false;
      }
      return true;
    }
  }
  return false;
}

Eigen::MatrixX2d regular_polygon(double cx, double cy, double r, int k, double phase, bool cw) {
  Eigen::MatrixX2d v(k, 2);
  for (int i = 0; i < k; ++i) {
    const double a = phase + (cw ? -1 : 1) * 2 * kPi * i / k;
    v.row(i) << cx + r * std::cos(a), cy + r * std::sin(a);
  }
  return v;
}

std::vector<NoFlyZone> test_zones() {
  std::vector<NoFlyZone> zones;
  zones.push_back(NoFlyZone::box(50, 50, 12, 5, 0.0));
  zones.push_back(NoFlyZone::box(20, 70, 8, 3, 30 * kPi / 180));
  zones.push_back(NoFlyZone::box(70, 25, 6, 6, -1.1, 2.0, 15.0));
  zones.push_back(NoFlyZone::box(30, 30, 10, 4, kPi / 2));
  zones.push_back(NoFlyZone::cylinder(80, 80, 6));
  zones.push_back(NoFlyZone::cylinder(10, 40, 3, 0.0, 8.0));
  zones.push_back(NoFlyZone::polygon(regular_polygon(60, 75, 7, 5, 0.3, false)));
  zones.push_back(NoFlyZone::polygon(regular_polygon(40, 10, 5, 7, 1.0, true), -5.0, 20.0));
  Eigen::MatrixX2d tri(3, 2);
  tri << 85, 40, 95, 45, 88, 55;
  zones.push_back(NoFlyZone::polygon(tri));
  return zones;
}

}  // namespace

TEST(NoFlyZone, BoxGeometry) {
  const NoFlyZone z = NoFlyZone::box(10, 20, 6, 2, kPi / 6);
  EXPECT_EQ(z.shape(), NoFlyZone::Shape::Box);
  EXPECT_NEAR(z.area(), 12.0, 1e-9);
  EXPECT_DOUBLE_EQ(z.length(), 6.0);
  EXPECT_DOUBLE_EQ(z.width(), 2.0);
  EXPECT_DOUBLE_EQ(z.yaw(), kPi / 6);
  EXPECT_EQ(z.z_min(), NoFlyZone::kDefaultZMin);
  EXPECT_EQ(z.z_max(), NoFlyZone::kDefaultZMax);
  EXPECT_NEAR(z.circumradius(), std::hypot(3.0, 1.0), 1e-12);
  ASSERT_EQ(z.vertices().rows(), 4);
  // Counter-clockwise: positive signed area.
  double twice_area = 0;
  const auto& v = z.vertices();
  for (int i = 0; i < 4; ++i) twice_area += v(i, 0) * v((i + 1) % 4, 1) - v((i + 1) % 4, 0) * v(i, 1);
  EXPECT_NEAR(twice_area / 2, 12.0, 1e-12);
  // The long side lies along the yaw direction.
  EXPECT_TRUE(z.contains(Vector3(10 + 2.9 * std::cos(kPi / 6), 20 + 2.9 * std::sin(kPi / 6), 0)));
  EXPECT_FALSE(z.contains(Vector3(10 - 2.9 * std::sin(kPi / 6), 20 + 2.9 * std::cos(kPi / 6), 0)));
  // Bounding box.
  EXPECT_NEAR(z.lower().x(), v.col(0).minCoeff(), 1e-12);
  EXPECT_NEAR(z.upper().y(), v.col(1).maxCoeff(), 1e-12);
  EXPECT_TRUE(z.contains(Vector3(10, 20, 0)));
  EXPECT_TRUE(z.contains(Vector3(10, 20, 9000)));
}

TEST(NoFlyZone, CylinderAndPolygonGeometry) {
  const NoFlyZone c = NoFlyZone::cylinder(5, 6, 2, 1, 3);
  EXPECT_EQ(c.shape(), NoFlyZone::Shape::Cylinder);
  EXPECT_NEAR(c.area(), kPi * 4, 1e-12);
  EXPECT_DOUBLE_EQ(c.radius(), 2.0);
  EXPECT_DOUBLE_EQ(c.circumradius(), 2.0);
  EXPECT_EQ(c.vertices().rows(), 0);
  EXPECT_EQ(c.outline().rows(), 64);
  EXPECT_TRUE(c.contains(Vector3(5, 6, 2)));
  EXPECT_FALSE(c.contains(Vector3(5, 6, 0.5)));
  EXPECT_FALSE(c.contains(Vector3(5, 6, 3.5)));
  EXPECT_TRUE(c.contains(Vector3(5, 6, 3)));  // boundary counts as inside
  EXPECT_FALSE(c.contains(Vector3(7.01, 6, 2)));
  EXPECT_NEAR(c.lower().x(), 3.0, 1e-12);
  EXPECT_NEAR(c.upper().y(), 8.0, 1e-12);

  // A clockwise square is stored counter-clockwise.
  Eigen::MatrixX2d sq(4, 2);
  sq << 0, 0, 0, 4, 4, 4, 4, 0;
  const NoFlyZone p = NoFlyZone::polygon(sq);
  EXPECT_EQ(p.shape(), NoFlyZone::Shape::Polygon);
  EXPECT_NEAR(p.area(), 16.0, 1e-12);
  const auto& v = p.vertices();
  ASSERT_EQ(v.rows(), 4);
  double twice_area = 0;
  for (int i = 0; i < 4; ++i) twice_area += v(i, 0) * v((i + 1) % 4, 1) - v((i + 1) % 4, 0) * v(i, 1);
  EXPECT_GT(twice_area, 0.0);
  EXPECT_TRUE(p.contains(Vector3(2, 2, 0)));
  EXPECT_TRUE(p.contains(Vector3(4, 4, 0)));
  EXPECT_FALSE(p.contains(Vector3(4.001, 2, 0)));
  EXPECT_NEAR(p.center().x(), 2.0, 1e-12);
  EXPECT_NEAR(p.center().y(), 2.0, 1e-12);
  EXPECT_NEAR(p.circumradius(), std::sqrt(8.0), 1e-12);
  EXPECT_GE(p.outline().rows(), 4);
}

TEST(NoFlyZone, RejectsBadShapes) {
  EXPECT_THROW(NoFlyZone::box(0, 0, -1, 2, 0), InvalidInput);
  EXPECT_THROW(NoFlyZone::box(0, 0, 1, 0, 0), InvalidInput);
  EXPECT_THROW(NoFlyZone::cylinder(0, 0, -3), InvalidInput);
  EXPECT_THROW(NoFlyZone::box(0, 0, 1, 1, 0, 5.0, 2.0), InvalidInput);  // z_min > z_max
  Eigen::MatrixX2d two(2, 2);
  two << 0, 0, 1, 1;
  EXPECT_THROW(NoFlyZone::polygon(two), InvalidInput);
  Eigen::MatrixX2d dart(4, 2);  // not convex
  dart << 0, 0, 4, 0, 1, 1, 0, 4;
  EXPECT_THROW(NoFlyZone::polygon(dart), InvalidInput);
  Eigen::MatrixX2d line(3, 2);  // collinear: no area
  line << 0, 0, 1, 1, 2, 2;
  EXPECT_THROW(NoFlyZone::polygon(line), InvalidInput);
  EXPECT_THROW(NoFlyZone::box(std::nan(""), 0, 1, 1, 0), InvalidInput);
}

TEST(NoFlyZone, ContainsMatchesReference) {
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> ux(0, 100), uz(-10, 30);
  const auto zones = test_zones();
  for (const NoFlyZone& z : zones) {
    for (int i = 0; i < 20000; ++i) {
      const Vector3 p(ux(rng), ux(rng), uz(rng));
      if (boundary_distance(z, p.x(), p.y()) < kBoundary) continue;
      ASSERT_EQ(z.contains(p), inside_reference(z, p)) << p.transpose();
      const double mid_z = 0.5 * (z.z_min() + z.z_max());
      ASSERT_EQ(z.contains_xy(p.x(), p.y()), inside_reference(z, Vector3(p.x(), p.y(), mid_z)));
    }
  }
}

// For each shape, thousands of random points near the zone: the analytic answer and FCL's
// agree. Points are drawn in the zone's bounding box grown by 30 % so most are close.
class ZoneAgainstFcl : public ::testing::TestWithParam<int> {};

TEST_P(ZoneAgainstFcl, AnalyticAgreesWithFcl) {
  const auto zones = test_zones();
  const NoFlyZone& z = zones[GetParam()];
  const CollisionWorld world({z});
  ASSERT_EQ(world.size(), 1u);
  std::mt19937_64 rng(1000 + GetParam());
  const Eigen::Vector2d lo = z.lower(), hi = z.upper(), pad = 0.3 * (hi - lo);
  std::uniform_real_distribution<double> ux(lo.x() - pad.x(), hi.x() + pad.x());
  std::uniform_real_distribution<double> uy(lo.y() - pad.y(), hi.y() + pad.y());
  const bool finite_z = z.z_max() < 1000;
  std::uniform_real_distribution<double> uz(finite_z ? z.z_min() - 5 : -20, finite_z ? z.z_max() + 5 : 120);
  int inside = 0, checked = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vector3 p(ux(rng), uy(rng), uz(rng));
    if (boundary_distance(z, p.x(), p.y()) < kBoundary) continue;
    if (std::abs(p.z() - z.z_min()) < kBoundary || std::abs(p.z() - z.z_max()) < kBoundary) continue;
    const bool analytic = z.contains(p);
    const bool fcl = world.zone_containing(p) == 0;
    ASSERT_EQ(analytic, fcl) << "zone " << GetParam() << " point " << p.transpose();
    ASSERT_EQ(analytic, inside_reference(z, p));
    inside += analytic;
    ++checked;
  }
  EXPECT_GT(checked, 4900);
  EXPECT_GT(inside, 200);  // both answers occur often
  EXPECT_LT(inside, checked - 200);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ZoneAgainstFcl, ::testing::Range(0, 9));

TEST(NoFlyZone, WorldOfManyZonesAgreesWithAnalyticOnMapPoints) {
  const auto zones = test_zones();
  const CollisionWorld world(zones);
  ASSERT_EQ(world.size(), zones.size());
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> ux(-5, 105), uz(-10, 30);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vector3 p(ux(rng), ux(rng), uz(rng));
    bool near_face = false;
    std::vector<int> holders;
    for (std::size_t k = 0; k < zones.size(); ++k) {
      near_face |= boundary_distance(zones[k], p.x(), p.y()) < kBoundary;
      if (zones[k].contains(p)) holders.push_back(int(k));
    }
    if (near_face) continue;
    const int found = world.zone_containing(p);
    if (holders.empty()) {
      ASSERT_EQ(found, -1) << p.transpose();
    } else {
      ASSERT_NE(std::find(holders.begin(), holders.end(), found), holders.end()) << p.transpose();
      ++hits;
    }
  }
  EXPECT_GT(hits, 500);
}

// A pentagram's turns all have one sign, like a convex polygon's, but it winds round twice.
TEST(NoFlyZone, SelfIntersectingPolygonsAreRejected) {
  Eigen::MatrixX2d star(5, 2), pentagon(5, 2);
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * M_PI * (2 * i) / 5, b = 2 * M_PI * i / 5;
    star.row(i) << 50 + 10 * std::cos(a), 50 + 10 * std::sin(a);
    pentagon.row(i) << 50 + 10 * std::cos(b), 50 + 10 * std::sin(b);
  }
  EXPECT_THROW(NoFlyZone::polygon(star), hhpso::InvalidInput);
  EXPECT_THROW(NoFlyZone::polygon(star.colwise().reverse()), hhpso::InvalidInput);
  EXPECT_NO_THROW(NoFlyZone::polygon(pentagon));
  EXPECT_NO_THROW(NoFlyZone::polygon(pentagon.colwise().reverse()));
  Eigen::MatrixX2d far(3, 2);
  far << 0, 0, 1e300, 0, 0, 1;
  EXPECT_THROW(NoFlyZone::polygon(far), hhpso::InvalidInput);
}
