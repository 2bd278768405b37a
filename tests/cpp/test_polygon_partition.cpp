// Non-convex polygons: the simplicity check and the convex partition, checked against an
// independent even-odd point-in-polygon test on random points and against the exact segment
// test of the pieces on random segments.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/no_fly_zone.hpp"
#include "hhpso/polygon_partition.hpp"
#include "hhpso/segment_zone_intersector.hpp"

using namespace hhpso;

namespace {

Eigen::MatrixX2d make(std::initializer_list<std::pair<double, double>> pts) {
  Eigen::MatrixX2d v(static_cast<Eigen::Index>(pts.size()), 2);
  Eigen::Index i = 0;
  for (const auto& [x, y] : pts) v.row(i++) << x, y;
  return v;
}

/// Even-odd ray casting; points on the boundary are ambiguous and the random points miss it.
bool inside_reference(const Eigen::MatrixX2d& v, double x, double y) {
  bool in = false;
  for (Eigen::Index i = 0, j = v.rows() - 1; i < v.rows(); j = i++) {
    const double xi = v(i, 0), yi = v(i, 1), xj = v(j, 0), yj = v(j, 1);
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

/// A star-shaped non-convex polygon with k vertices about (50, 50): radii alternate.
Eigen::MatrixX2d spiky(int k, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> r(10, 40);
  Eigen::MatrixX2d v(k, 2);
  for (int i = 0; i < k; ++i) {
    const double a = 2 * M_PI * i / k, rad = (i % 2 ? 0.5 : 1.0) * r(rng);
    v.row(i) << 50 + rad * std::cos(a), 50 + rad * std::sin(a);
  }
  return v;
}

double area(const Eigen::MatrixX2d& v) {
  double a2 = 0;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const Eigen::Index j = (i + 1) % v.rows();
    a2 += v(i, 0) * v(j, 1) - v(i, 1) * v(j, 0);
  }
  return a2 / 2;
}

std::vector<Eigen::MatrixX2d> test_polygons() {
  return {
      make({{10, 10}, {60, 10}, {60, 30}, {30, 30}, {30, 80}, {10, 80}}),                      // L
      make({{10, 10}, {90, 10}, {90, 90}, {70, 90}, {70, 30}, {30, 30}, {30, 90}, {10, 90}}),  // U
      make({{20, 20}, {80, 20}, {50, 50}, {80, 80}, {20, 80}}).colwise().reverse(),            // clockwise notch
      make({{10, 10}, {50, 10}, {90, 10}, {90, 50}, {50, 50}, {50, 90}, {10, 90}, {10, 50}}),  // straight vertices
      spiky(40, 7),
      spiky(200, 11),
  };
}

}  // namespace

TEST(PolygonPartition, PiecesAreConvexAndCoverTheAreaExactly) {
  for (const Eigen::MatrixX2d& v : test_polygons()) {
    const Eigen::MatrixX2d ccw = simple_polygon_ccw(v);
    EXPECT_GT(area(ccw), 0);
    const auto pieces = convex_partition(ccw);
    ASSERT_GE(pieces.size(), 2u);
    double sum = 0;
    for (const auto& p : pieces) {
      EXPECT_TRUE(is_convex_ccw(p));
      EXPECT_GE(p.rows(), 3);
      sum += area(p);
    }
    EXPECT_NEAR(sum, area(ccw), 1e-9 * area(ccw));
    // Hertel–Mehlhorn keeps fewer pieces than the triangles (k - 2).
    EXPECT_LT(pieces.size(), static_cast<std::size_t>(v.rows() - 2));
  }
}

TEST(PolygonPartition, ConvexPolygonIsOnePiece) {
  const auto square = make({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_EQ(convex_partition(square).size(), 1u);
  EXPECT_EQ(NoFlyZone::polygon_pieces(square).size(), 1u);
  EXPECT_FALSE(NoFlyZone::polygon_pieces(square)[0].is_piece());
}

// 100,000 random points: inside some piece exactly when inside the polygon (even-odd rule).
TEST(PolygonPartition, PointsAgreeWithEvenOddReference) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0, 100);
  int inside = 0;
  for (const Eigen::MatrixX2d& v : test_polygons()) {
    const auto pieces = NoFlyZone::polygon_pieces(v, 0, 50);
    for (int n = 0; n < 100000 / 6 + 1; ++n) {
      const double x = u(rng), y = u(rng);
      bool any = false;
      for (const auto& z : pieces) any |= z.contains(Vector3(x, y, 10));
      ASSERT_EQ(any, inside_reference(v, x, y)) << "at (" << x << ", " << y << ")";
      inside += any;
    }
  }
  EXPECT_GT(inside, 10000);
}

// 100,000 random segments: the exact segment test over the pieces says a segment touches the
// polygon exactly when a fine sampling of it, or a crossing of the outline, says so.
TEST(PolygonPartition, SegmentsAgreeWithOutlineCrossings) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 100);
  int hits = 0, total = 0;
  for (const Eigen::MatrixX2d& v : test_polygons()) {
    const auto pieces = NoFlyZone::polygon_pieces(v);
    const SegmentZoneIntersector test(pieces);
    for (int n = 0; n < 100000 / 6 + 1; ++n, ++total) {
      const Vector3 a(u(rng), u(rng), 10), b(u(rng), u(rng), 10);
      // Reference: an end inside, or the segment crossing an edge of the outline.
      bool ref = inside_reference(v, a.x(), a.y()) || inside_reference(v, b.x(), b.y());
      for (Eigen::Index i = 0; i < v.rows() && !ref; ++i) {
        const Eigen::Index j = (i + 1) % v.rows();
        auto side = [](double px, double py, double qx, double qy, double rx, double ry) {
          return (qx - px) * (ry - py) - (qy - py) * (rx - px);
        };
        const double d1 = side(a.x(), a.y(), b.x(), b.y(), v(i, 0), v(i, 1));
        const double d2 = side(a.x(), a.y(), b.x(), b.y(), v(j, 0), v(j, 1));
        const double d3 = side(v(i, 0), v(i, 1), v(j, 0), v(j, 1), a.x(), a.y());
        const double d4 = side(v(i, 0), v(i, 1), v(j, 0), v(j, 1), b.x(), b.y());
        ref = d1 * d2 < 0 && d3 * d4 < 0;
      }
      const double ab[6] = {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
      const bool got = test.first_segment_hit(ab, 2) >= 0;
      ASSERT_EQ(got, ref) << "segment (" << a.x() << ", " << a.y() << ") -> (" << b.x() << ", " << b.y() << ")";
      hits += got;
    }
  }
  EXPECT_GT(hits, total / 10);
  EXPECT_LT(hits, total);
}

TEST(PolygonPartition, PiecesShareTheWholeOutline) {
  const auto l = make({{10, 10}, {60, 10}, {60, 30}, {30, 30}, {30, 80}, {10, 80}});
  auto pieces = NoFlyZone::polygon_pieces(l, 0, 20);
  ASSERT_EQ(pieces.size(), 2u);
  for (const auto& p : pieces) {
    EXPECT_TRUE(p.is_piece());
    EXPECT_TRUE(p.same_whole(pieces[0]));
    EXPECT_EQ(p.whole_vertices().rows(), 6);
    EXPECT_EQ(p.z_min(), 0);
    EXPECT_EQ(p.z_max(), 20);
  }
  std::vector<NoFlyZone> zones = {NoFlyZone::cylinder(5, 5, 1)};
  zones.insert(zones.end(), pieces.begin(), pieces.end());
  zones.push_back(NoFlyZone::cylinder(90, 90, 1));
  EXPECT_EQ(zone_sources(zones), (std::vector<int>{0, 1, 1, 2}));
}

TEST(PolygonPartition, SelfIntersectingIsRefusedNamingTheEdges) {
  const auto bowtie = make({{0, 0}, {10, 10}, {10, 0}, {0, 10}});
  try {
    NoFlyZone::polygon_pieces(bowtie);
    FAIL() << "a bow tie was accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("self-intersecting"), std::string::npos) << m;
    EXPECT_NE(m.find("edge 0"), std::string::npos) << m;
    EXPECT_NE(m.find("edge 2"), std::string::npos) << m;
  }
  // Touching itself at a vertex is not simple either.
  EXPECT_THROW(NoFlyZone::polygon_pieces(make({{0, 0}, {10, 0}, {5, 5}, {10, 10}, {0, 10}, {5, 5}})), InvalidInput);
  // A spike doubling back.
  EXPECT_THROW(NoFlyZone::polygon_pieces(make({{0, 0}, {10, 0}, {20, 0}, {15, 0}, {10, 10}})), InvalidInput);
  // A pentagram.
  Eigen::MatrixX2d star(5, 2);
  for (int i = 0; i < 5; ++i) star.row(i) << std::cos(4 * M_PI * i / 5), std::sin(4 * M_PI * i / 5);
  EXPECT_THROW(NoFlyZone::polygon_pieces(star), InvalidInput);
  // The other checks are polygon()'s.
  EXPECT_THROW(NoFlyZone::polygon_pieces(make({{0, 0}, {1, 0}})), InvalidInput);
  EXPECT_THROW(NoFlyZone::polygon_pieces(make({{0, 0}, {1, 0}, {1, 0}, {0, 1}})), InvalidInput);
  EXPECT_THROW(NoFlyZone::polygon_pieces(make({{0, 0}, {10, 0}, {10, 10}, {5, 1}}), 5, 2), InvalidInput);
}
