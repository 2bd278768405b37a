// CollisionWorld: FCL point, segment and polyline queries.
#include <cmath>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "hhpso/collision.hpp"
#include "hhpso/error.hpp"

using namespace hhpso;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<NoFlyZone> zones() {
  Eigen::MatrixX2d tri(3, 2);
  tri << 70, 70, 80, 70, 75, 80;
  return {NoFlyZone::box(50, 50, 10, 10, 0.0),  // [45, 55]²
          NoFlyZone::cylinder(20, 80, 5),       //
          NoFlyZone::polygon(tri),              //
          NoFlyZone::box(20, 20, 8, 2, kPi / 4, 0.0, 10.0)};
}

// Dense sampling of a segment against the analytic tests (for cross-checking FCL).
bool segment_hits_by_sampling(const std::vector<NoFlyZone>& zs, const Vector3& a, const Vector3& b) {
  for (int i = 0; i <= 4000; ++i) {
    const Vector3 p = a + (b - a) * (i / 4000.0);
    for (const auto& z : zs)
      if (z.contains(p)) return true;
  }
  return false;
}

}  // namespace

TEST(CollisionWorld, EmptyWorldHitsNothing) {
  const CollisionWorld w({});
  EXPECT_EQ(w.size(), 0u);
  EXPECT_EQ(w.zone_containing(Vector3(1, 2, 3)), -1);
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(0, 0, 0), Vector3(100, 100, 10)), -1);
  Points line(3, 3);
  line << 0, 0, 0, 50, 50, 0, 100, 0, 0;
  EXPECT_EQ(w.first_segment_hit(line), -1);
}

TEST(CollisionWorld, PointQueries) {
  const CollisionWorld w(zones());
  EXPECT_EQ(w.size(), 4u);
  EXPECT_EQ(w.zone_containing(Vector3(50, 50, 10)), 0);
  EXPECT_EQ(w.zone_containing(Vector3(54.9, 45.1, -3)), 0);
  EXPECT_EQ(w.zone_containing(Vector3(56, 50, 10)), -1);
  EXPECT_EQ(w.zone_containing(Vector3(23, 83, 40)), 1);   // r = 4.24 < 5
  EXPECT_EQ(w.zone_containing(Vector3(24, 84, 40)), -1);  // r = 5.66 > 5
  EXPECT_EQ(w.zone_containing(Vector3(75, 72, 5)), 2);
  EXPECT_EQ(w.zone_containing(Vector3(71, 79, 5)), -1);
  EXPECT_EQ(w.zone_containing(Vector3(20, 20, 5)), 3);
  EXPECT_EQ(w.zone_containing(Vector3(20, 20, 11)), -1);     // above z_max
  EXPECT_EQ(w.zone_containing(Vector3(20, 20, -1)), -1);     // below z_min
  EXPECT_EQ(w.zone_containing(Vector3(22.5, 22.5, 5)), 3);   // along the 45° axis, 3.54 < 4
  EXPECT_EQ(w.zone_containing(Vector3(22.5, 17.5, 5)), -1);  // across it, 3.54 > 1
}

TEST(CollisionWorld, SegmentQueries) {
  const CollisionWorld w(zones());
  // Straight through the box.
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(40, 50, 10), Vector3(60, 50, 10)), 0);
  // Cutting the box's corner with both ends outside.
  // (51, 43) → (58, 50) lies on y = x − 8: inside for x in [53, 55].
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(51, 43, 10), Vector3(58, 50, 10)), 0);
  // (52, 40) → (60, 48) on y = x − 12 passes the corner (55, 45) at 2.1 m: clear.
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(52, 40, 10), Vector3(60, 48, 10)), -1);
  // Passing just beside it.
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(40, 56, 10), Vector3(60, 56, 10)), -1);
  // ... but a capsule of radius 1.5 touches it.
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(40, 56, 10), Vector3(60, 56, 10), 1.5), 0);
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(40, 56, 10), Vector3(60, 56, 10), 0.5), -1);
  // Over the low box (z_max 10) and through it.
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(10, 20, 12), Vector3(30, 20, 12)), -1);
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(10, 20, 5), Vector3(30, 20, 5)), 3);
  // A short segment wholly inside.
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(50, 50, 1), Vector3(51, 50, 1)), 0);
  // A degenerate segment (a point).
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(75, 72, 3), Vector3(75, 72, 3)), 2);
  EXPECT_EQ(w.zone_hit_by_segment(Vector3(5, 5, 3), Vector3(5, 5, 3)), -1);
}

TEST(CollisionWorld, FirstSegmentHit) {
  const CollisionWorld w(zones());
  Points p(5, 3);
  p << 5, 50, 10,  //
      30, 50, 10,  // segment 0: clear
      40, 40, 10,  // segment 1: clear
      60, 48, 10,  // segment 2: crosses the box ([45,55]²) with both ends outside
      90, 48, 10;  // segment 3: starts outside, clear
  EXPECT_EQ(w.first_segment_hit(p), 2);
  // Removing the cut: clear.
  p.row(3) << 40, 60, 10;
  p.row(4) << 90, 60, 10;
  EXPECT_EQ(w.first_segment_hit(p), -1);
  // With a fat enough capsule segment 2 (40,40)→(40,60) touches the box (5 m away).
  EXPECT_EQ(w.first_segment_hit(p, 5.5), 2);
}

TEST(CollisionWorld, RandomSegmentsAgreeWithSampling) {
  const auto zs = zones();
  const CollisionWorld w(zs);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 100), uz(0, 20);
  int hits = 0;
  for (int i = 0; i < 600; ++i) {
    const Vector3 a(u(rng), u(rng), uz(rng));
    const Vector3 b = a + Vector3(u(rng) - 50, u(rng) - 50, uz(rng) - 10) * 0.5;
    const bool sampled = segment_hits_by_sampling(zs, a, b);
    const int fcl = w.zone_hit_by_segment(a, b);
    // Sampling can only miss a hit (a sliver shorter than the step), never invent one.
    if (sampled) {
      ASSERT_NE(fcl, -1) << a.transpose() << " -> " << b.transpose();
      ++hits;
    }
    if (fcl != -1 && !sampled) {
      // A genuine graze: the segment must pass within one sampling step of the zone.
      bool close = false;
      for (int k = 0; k <= 40000 && !close; ++k) {
        const Vector3 p = a + (b - a) * (k / 40000.0);
        close = zs[fcl].contains(p);
      }
      ASSERT_TRUE(close) << "FCL reports zone " << fcl << " for " << a.transpose() << " -> " << b.transpose();
    }
  }
  EXPECT_GT(hits, 20);
}

TEST(CollisionWorld, MovableAndThreadSafe) {
  CollisionWorld a(zones());
  CollisionWorld b(std::move(a));
  EXPECT_EQ(b.size(), 4u);
  EXPECT_EQ(b.zone_containing(Vector3(50, 50, 0)), 0);
  CollisionWorld c({});
  c = std::move(b);
  EXPECT_EQ(c.zone_containing(Vector3(50, 50, 0)), 0);

  // Two threads query concurrently with the same points; both must match a serial run.
  std::vector<int> counts(2, 0);
  auto work = [&c](int* out) {
    std::mt19937_64 rng(0);
    std::uniform_real_distribution<double> u(0, 100);
    int n = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vector3 a(u(rng), u(rng), 5);
      n += c.zone_containing(a) != -1;
      n += 3 * (c.zone_hit_by_segment(a, a + Vector3(3, 2, 0)) != -1);
    }
    *out = n;
  };
  std::thread t0(work, &counts[0]), t1(work, &counts[1]);
  t0.join();
  t1.join();
  int serial = 0;
  work(&serial);
  EXPECT_EQ(counts[0], serial);
  EXPECT_EQ(counts[1], serial);
  EXPECT_GT(serial, 0);
}

// A prism 1e300 tall (or up to the largest double) still blocks a path straight through it:
// FCL sees it clipped to +-1e10, beyond which no query point may lie.
TEST(CollisionWorld, HugeZRangesStillBlock) {
  Eigen::MatrixX2d square(4, 2);
  square << 48, 48, 52, 48, 52, 52, 48, 52;
  for (double z : {1e4, 1e9, 1e12, 1e300, 1.7e308}) {
    const CollisionWorld world({NoFlyZone::box(50, 50, 4, 4, 0.3, -z, z), NoFlyZone::cylinder(50, 20, 2, -z, z),
                                NoFlyZone::polygon(square, -z, z)});
    EXPECT_EQ(world.zone_hit_by_segment({5, 50, 10}, {95, 50, 10}), 0) << z;
    EXPECT_EQ(world.zone_hit_by_segment({5, 20, 10}, {95, 20, 10}), 1) << z;
    EXPECT_EQ(world.zone_containing({50, 50, 0}), 0) << z;
    EXPECT_EQ(world.zone_hit_by_segment({5, 80, 10}, {95, 80, 10}), -1) << z;
  }
  const CollisionWorld above({NoFlyZone::box(50, 50, 4, 4, 0, 1e300, 1e301)});  // beyond any query
  EXPECT_EQ(above.zone_hit_by_segment({5, 50, 10}, {95, 50, 1e10}), -1);
}

TEST(CollisionWorld, QueriesBeyondTheCoordinateLimitThrow) {
  const CollisionWorld world({NoFlyZone::box(50, 50, 4, 4, 0)});
  EXPECT_THROW(world.zone_hit_by_segment({5, 50, 10}, {1e300, 50, 10}), hhpso::InvalidInput);
  EXPECT_THROW(world.zone_containing({std::nan(""), 0, 0}), hhpso::InvalidInput);
  EXPECT_THROW(world.zone_hit_by_segment({5, 50, 10}, {6, 50, 10}, -1), hhpso::InvalidInput);
}
