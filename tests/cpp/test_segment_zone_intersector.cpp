// SegmentZoneIntersector: the exact analytic segment-vs-zone test used inside the search, checked
// against FCL on random segments and on hand-made cuts.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/collision.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/segment_zone_intersector.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

// Within `eps` of touching: some translation of the segment by eps (along x, y or z) or a
// change of its length by eps changes the analytic answer.
bool near_touching(const SegmentZoneIntersector& test, int k, const Vector3& a, const Vector3& b, double eps) {
  const bool here = test.hits(k, a, b);
  for (int d = 0; d < 3; ++d)
    for (double sign : {-1.0, 1.0}) {
      const Vector3 shift = Vector3::Unit(d) * (sign * eps);
      if (test.hits(k, a + shift, b + shift) != here) return true;
    }
  const Vector3 along = (b - a).normalized() * eps;
  return test.hits(k, a - along, b + along) != here || test.hits(k, a + along, b - along) != here;
}

// One zone of each shape, rotated, sloped and capped: the shapes the strict check sees.
std::vector<NoFlyZone> every_shape() {
  return {
      NoFlyZone::box(30, 40, 6, 3, 0.7),
      NoFlyZone::box(60, 60, 4, 4, 0.0, 2.0, 12.0),
      NoFlyZone::cylinder(45, 70, 3.5, -100, 15),
      NoFlyZone::cylinder(25, 20, 2.0, 3.0, 9.0),
      NoFlyZone::polygon((Eigen::MatrixX2d(5, 2) << 70, 20, 78, 22, 80, 30, 74, 34, 68, 27).finished()),
      NoFlyZone::polygon((Eigen::MatrixX2d(3, 2) << 40, 45, 48, 47, 43, 53).finished(), 1.0, 6.0),
  };
}

}  // namespace

TEST(SegmentZoneIntersector, AgreesWithFclOnRandomAndGrazingSegments) {
  // 100,000 segments, each tested against every zone alone, by the analytic test and by
  // FCL: random ones about the zones, and ones built to graze them (along a face, through
  // a corner, tangent to the cylinder, level with a cap), with offsets from 0 to 1e-3 m
  // either side. The two may differ only for segments within rounding of touching.
  const std::vector<NoFlyZone> zones = every_shape();
  const SegmentZoneIntersector test(zones);
  std::vector<CollisionWorld> worlds;
  for (const NoFlyZone& z : zones) worlds.emplace_back(std::vector<NoFlyZone>{z});
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u01(0, 1), sym(-1, 1);
  int hits = 0, grazing = 0, disagreements = 0, random_disagreements = 0, clear_disagreements = 0;
  const int total = 100000;
  for (int t = 0; t < total; ++t) {
    const int k = t % static_cast<int>(zones.size());
    const NoFlyZone& zone = zones[k];
    const double z0 = std::max(zone.z_min(), -30.0), z1 = std::min(zone.z_max(), 30.0);
    Vector3 a, b;
    const int kind = (t / static_cast<int>(zones.size())) % 4;
    // Offsets of the grazing kinds: exact touching, rounding-size, and clearly off.
    const double offsets[] = {0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6, 1e-3, -1e-3};
    const double off = offsets[static_cast<int>(u01(rng) * 9) % 9];
    const double zc = z0 + (z1 - z0) * u01(rng);
    if (kind == 0) {  // random, about the zone
      a = Vector3(zone.center().x() + 10 * sym(rng), zone.center().y() + 10 * sym(rng),
                  z0 - 3 + (z1 - z0 + 6) * u01(rng));
      b = a + Vector3(8 * sym(rng), 8 * sym(rng), 4 * sym(rng));
    } else if (kind == 1 && zone.shape() != NoFlyZone::Shape::Cylinder) {
      // Along an edge's line (a face of the prism), shifted outward by off, or through a
      // corner in a direction that leaves the footprint on one side.
      const Eigen::MatrixX2d& v = zone.vertices();
      const int i = static_cast<int>(u01(rng) * v.rows()) % static_cast<int>(v.rows());
      const Eigen::Vector2d p = v.row(i).transpose(), q = v.row((i + 1) % v.rows()).transpose();
      const Eigen::Vector2d e = (q - p).normalized(), outward(e.y(), -e.x());
      Eigen::Vector2d from, dir;
      if (u01(rng) < 0.5) {
        from = p + outward * off - e * (2 * u01(rng));
        dir = e;
      } else {  // pivot about the corner p: between the outward normals of its two edges
        const Eigen::Vector2d r = v.row((i + v.rows() - 1) % v.rows()).transpose();
        const Eigen::Vector2d e0 = (p - r).normalized(), n0(e0.y(), -e0.x());
        const Eigen::Vector2d n = (n0 + outward).normalized();
        dir = Eigen::Vector2d(-n.y(), n.x());
        from = p + n * off - dir * (1 + 2 * u01(rng));
      }
      const double len = 2 + 6 * u01(rng);
      a = Vector3(from.x(), from.y(), zc);
      b = Vector3(from.x() + len * dir.x(), from.y() + len * dir.y(), zc + 0.5 * sym(rng));
    } else if (kind == 1) {  // tangent to the cylinder
      const double phi = 2 * kPi * u01(rng);
      const Eigen::Vector2d rad(std::cos(phi), std::sin(phi)), tan(-rad.y(), rad.x());
      const Eigen::Vector2d touch = zone.center() + rad * (zone.radius() + off);
      const double before = 3 * u01(rng), after = 3 * u01(rng);
      a = Vector3(touch.x() - before * tan.x(), touch.y() - before * tan.y(), zc);
      b = Vector3(touch.x() + after * tan.x(), touch.y() + after * tan.y(), zc);
    } else if (kind == 2) {  // level with a cap (top or bottom), over or beside the footprint
      const bool top = u01(rng) < 0.5;
      const double level = (top ? z1 + off : z0 - off);
      a = Vector3(zone.center().x() + 6 * sym(rng), zone.center().y() + 6 * sym(rng), level);
      b = Vector3(zone.center().x() + 6 * sym(rng), zone.center().y() + 6 * sym(rng), level);
    } else {  // ending on (or just short of) the surface: from outside towards the centre
      const Eigen::Vector2d dir2 = Eigen::Vector2d(sym(rng), sym(rng)).normalized();
      const Vector3 c(zone.center().x(), zone.center().y(), zc);
      const Vector3 far = c + Vector3(dir2.x(), dir2.y(), 0) * 12;
      // Bisect for the surface point along far -> c with the analytic test itself.
      double lo = 0, hi = 1;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (test.hits(k, far, far + (c - far) * mid) ? hi : lo) = mid;
      }
      a = far;
      b = far + (c - far) * (hi + off);
    }
    const bool analytic = test.hits(k, a, b);
    const bool fcl = worlds[k].zone_hit_by_segment(a, b) >= 0;
    grazing += kind != 0;
    hits += analytic;
    if (analytic != fcl) {
      ++disagreements;
      random_disagreements += kind == 0;
      clear_disagreements += kind != 0 && std::abs(off) >= 1e-3;
      EXPECT_TRUE(near_touching(test, k, a, b, 1e-6))
          << "zone " << k << " kind " << kind << " offset " << off << ": segment " << a.transpose() << " -> "
          << b.transpose() << " analytic " << analytic << " fcl " << fcl;
    }
  }
  EXPECT_GT(hits, total / 5);      // the sample does exercise hits ...
  EXPECT_LT(hits, total * 4 / 5);  // ... and misses
  EXPECT_GT(grazing, total / 2);
  // Only at rounding distance (above): never for random segments or offsets of 1e-3 m.
  EXPECT_EQ(random_disagreements, 0);
  EXPECT_EQ(clear_disagreements, 0);
  std::printf("%d of %d grazing segments within rounding of touching judged differently by FCL\n", disagreements,
              grazing);
}

TEST(SegmentZoneIntersector, TouchingCountsAsAHitExactly) {
  // Axis-aligned faces with exactly representable coordinates: a segment lying in a face,
  // one through a corner, one tangent to the cylinder and one on the top cap all touch;
  // the same moved 1e-8 m away do not. FCL (a capsule of radius 1e-9) agrees on each but
  // the exact tangent to the cylinder, which its GJK tolerance misses. (The face case is on
  // the grid's far edge: the broad phase once missed it.)
  const std::vector<NoFlyZone> zones = {NoFlyZone::box(50, 50, 4, 4, 0.0, 0.0, 10.0),
                                        NoFlyZone::cylinder(20, 20, 2, 0.0, 10.0)};
  const SegmentZoneIntersector test(zones);
  const CollisionWorld world(zones);
  struct Case {
    Vector3 a, b;
    bool hit;
    bool fcl_exact = true;
  };
  const double e = 1e-8;
  const std::vector<Case> cases = {
      {{52, 40, 5}, {52, 60, 5}, true},  // in the face x = 52
      {{52 + e, 40, 5}, {52 + e, 60, 5}, false},
      {{50, 54, 5}, {54, 50, 5}, true},  // through the corner (52, 52) diagonally
      {{50 + e, 54, 5}, {54 + e, 50, 5}, false},
      {{10, 22, 5}, {30, 22, 5}, true, false},  // tangent to the cylinder at (20, 22)
      {{10, 22 + e, 5}, {30, 22 + e, 5}, false},
      {{40, 50, 10}, {60, 50, 10}, true},  // on the top cap
      {{40, 50, 10 + e}, {60, 50, 10 + e}, false},
      {{50, 40, 5}, {50, 48, 5}, true},  // ending on the face y = 48
      {{50, 40, 5}, {50, 48 - e, 5}, false},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(test.first_segment_hit(points({{c.a.x(), c.a.y(), c.a.z()}, {c.b.x(), c.b.y(), c.b.z()}}).data(), 2) == 0,
              c.hit)
        << c.a.transpose() << " -> " << c.b.transpose();
    if (c.fcl_exact)
      EXPECT_EQ(world.zone_hit_by_segment(c.a, c.b) >= 0, c.hit)
          << "FCL: " << c.a.transpose() << " -> " << c.b.transpose();
  }
}

TEST(SegmentZoneIntersector, FirstSegmentHitAgreesWithFcl) {
  const std::vector<NoFlyZone> zones = every_shape();
  const SegmentZoneIntersector test(zones);
  const CollisionWorld world(zones);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(15, 85), step(-6, 6);
  int hit = 0;
  for (int t = 0; t < 500; ++t) {
    Points w(20, 3);
    w.row(0) << u(rng), u(rng), 5;
    for (int i = 1; i < 20; ++i) w.row(i) << w(i - 1, 0) + step(rng), w(i - 1, 1) + step(rng), 5 + step(rng) / 2;
    const int first = test.first_segment_hit(w.data(), 20);
    EXPECT_EQ(first, world.first_segment_hit(w)) << "path " << t;
    EXPECT_EQ(first < 0, test.segments_hit(w.data(), 20) == 0);
    hit += first >= 0;
  }
  EXPECT_GT(hit, 50);
}

TEST(SegmentZoneIntersector, CountsTheCornerCutBetweenWaypoints) {
  // Both waypoints outside the box, the segment between them through its corner.
  const std::vector<NoFlyZone> zones = {NoFlyZone::box(50, 50, 4, 4, 0.0)};
  const SegmentZoneIntersector test(zones);
  const Points path = points({{46, 51, 10}, {51, 46, 10}, {60, 40, 10}});
  EXPECT_FALSE(zones[0].contains(path.row(0).transpose()));
  EXPECT_FALSE(zones[0].contains(path.row(1).transpose()));
  EXPECT_EQ(test.segments_hit(path.data(), 3), 1);
  const Points clear = points({{40, 40, 10}, {60, 40, 10}});
  EXPECT_EQ(test.segments_hit(clear.data(), 2), 0);
  // Above the zone's top: no hit.
  const std::vector<NoFlyZone> low = {NoFlyZone::box(50, 50, 4, 4, 0.0, 0.0, 5.0)};
  EXPECT_EQ(SegmentZoneIntersector(low).segments_hit(path.data(), 3), 0);
}

TEST(SegmentZoneIntersector, HugeZRangesStillBlock) {
  Eigen::MatrixX2d square(4, 2);
  square << 48, 48, 52, 48, 52, 52, 48, 52;
  for (double z : {1e4, 1e12, 1e300, 1.7e308}) {
    const std::vector<NoFlyZone> zones = {NoFlyZone::box(50, 50, 4, 4, 0.3, -z, z),
                                          NoFlyZone::cylinder(50, 20, 2, -z, z), NoFlyZone::polygon(square, -z, z)};
    const SegmentZoneIntersector test(zones);
    EXPECT_TRUE(test.hits(0, {5, 50, 10}, {95, 50, 10})) << z;
    EXPECT_TRUE(test.hits(1, {5, 20, 10}, {95, 20, 10})) << z;
    EXPECT_TRUE(test.hits(2, {5, 50, 10}, {95, 50, 10})) << z;
    EXPECT_TRUE(test.hits(0, {50, 50, -1e9}, {50, 50, 1e9})) << z;  // vertical
    const hhpso::Points line = hhpso_test::points({{5, 50, 10}, {95, 50, 10}, {95, 80, 10}});
    EXPECT_EQ(test.segments_hit(line.data(), 3), 1) << z;
  }
}

// The batch form (a structure of arrays, the broad phase across the polylines) gives each
// polyline's count, the same as the polyline alone and as testing every segment against every
// zone: with few zones (a bit mask per cell), exactly 64, and more (the lists), for short and
// long segments, on and off the grid, on every instruction set.
TEST(SegmentZoneIntersector, BatchCountsEqualTheSingleOnesOnEveryInstructionSet) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  auto field = [&](int count) {
    std::vector<NoFlyZone> zones;
    for (int k = 0; k < count; ++k) {
      const double x = 10 + 80 * u01(rng), y = 10 + 80 * u01(rng), size = 1 + 4 * u01(rng);
      if (k % 3 == 0) zones.push_back(NoFlyZone::cylinder(x, y, size, -100, 5 + 20 * u01(rng)));
      else zones.push_back(NoFlyZone::box(x, y, size, 0.6 * size, 3 * u01(rng)));
    }
    return zones;
  };
  std::vector<Isa> levels{Isa::Baseline};
  if (best_isa() == Isa::Avx2) levels.push_back(Isa::Avx2);
  const Isa before = active_isa();
  int hits = 0;
  for (const std::vector<NoFlyZone>& zones : {every_shape(), field(64), field(90)}) {
    const SegmentZoneIntersector test(zones);
    constexpr int n = 25, count = 45, stride = 48;
    std::vector<double> soa(static_cast<std::size_t>(3 * n) * stride, 0.0);
    std::vector<Points> paths;
    for (int p = 0; p < count; ++p) {
      Points w(n, 3);
      w.row(0) << -10 + 120 * u01(rng), -10 + 120 * u01(rng), 10 * u01(rng);
      for (int i = 1; i < n; ++i) {
        const double reach = p % 5 == 0 ? 60 : 4;  // every fifth path with long segments
        w.row(i) << w(i - 1, 0) + reach * (u01(rng) - 0.5), w(i - 1, 1) + reach * (u01(rng) - 0.5),
            std::max(0.0, w(i - 1, 2) + 4 * (u01(rng) - 0.5));
        if (i % 7 == 0) w(i, 0) = std::round(w(i, 0));  // on cell lines (cells are powers of two)
      }
      for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) soa[static_cast<std::size_t>(3 * i + c) * stride + p] = w(i, c);
      paths.push_back(w);
    }
    for (const Isa isa : levels) {
      set_active_isa(isa);
      std::vector<int> out(count, -1);
      test.segments_hit(soa.data(), n, stride, count, out.data());
      for (int p = 0; p < count; ++p) {
        const Points& w = paths[static_cast<std::size_t>(p)];
        int brute = 0;
        for (int i = 0; i + 1 < n; ++i) {
          bool any = false;
          for (int k = 0; k < static_cast<int>(zones.size()); ++k)
            any = any || test.hits(k, w.row(i).transpose(), w.row(i + 1).transpose());
          brute += any;
        }
        ASSERT_EQ(out[p], test.segments_hit(w.data(), n)) << zones.size() << " zones, path " << p;
        ASSERT_EQ(out[p], brute) << zones.size() << " zones, path " << p;
        hits += out[p];
      }
    }
  }
  set_active_isa(before);
  EXPECT_GT(hits, 100);
}
