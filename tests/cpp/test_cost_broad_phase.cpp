// The broad phase and the batch kernels against a brute-force evaluation straight from
// docs/model.md, and the strict check against FCL.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/error.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

// Everything but strict_success by brute force, straight from docs/model.md, looping over every
// threat and zone (no broad phase) and with eq. 1–2 written out.
struct Brute {
  double f1 = 0, f2 = 0, f3 = 0, f4 = 0, f5 = 0, g1 = -1e300, g2 = -1e300, g3 = -1e300, g4 = 0;
  int h1 = 0;
};

double turn_angle(const Points& w, int i) {
  const Eigen::Vector2d a(w(i, 0) - w(i - 1, 0), w(i, 1) - w(i - 1, 1));
  const Eigen::Vector2d b(w(i + 1, 0) - w(i, 0), w(i + 1, 1) - w(i, 1));
  if (a.norm() == 0 || b.norm() == 0) return 0.0;
  return std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0));
}

Brute brute_force(const Scenario& s, const Points& w) {
  Brute b;
  const int n = int(w.rows());
  double len = 0;
  for (int i = 1; i < n; ++i) len += (w.row(i) - w.row(i - 1)).norm();
  b.f1 = len / (w.row(n - 1) - w.row(0)).norm();
  double min_clear = 1e300;
  for (int i = 1; i + 1 < n; ++i) {
    const Vector3 p = w.row(i).transpose();
    const double h = s.terrain.height(p.x(), p.y());
    b.f2 += std::max(0.0, p.z() - h) / n;
    min_clear = std::min(min_clear, p.z() - h);
    for (const Radar& r : s.radars) {
      const double d = (p - r.position).norm();
      if (d <= r.range)
        b.f3 += 1.0 / (1.0 + s.radar_model.zeta2 * std::pow(std::pow(d, 4) / s.radar_model.sigma, s.radar_model.zeta1));
    }
    for (const Missile& m : s.missiles) {
      const double d = (p - m.position).norm();
      if (d <= m.range) b.f4 += std::pow(m.range, 4) / (std::pow(m.range, 4) + std::pow(d, 4));
    }
    bool in = false;
    for (const NoFlyZone& z : s.no_fly_zones) in = in || z.contains(p);
    b.h1 += in;
    const double th = turn_angle(w, i);
    b.f5 += th / (n - 2);
    b.g3 = std::max(b.g3, th - s.limits.theta_max);
  }
  b.g4 = s.limits.h_safe - min_clear;
  for (int i = 0; i + 1 < n; ++i) {
    const double horiz = std::hypot(w(i + 1, 0) - w(i, 0), w(i + 1, 1) - w(i, 1));
    const double slope = (w(i + 1, 2) - w(i, 2)) / horiz;
    b.g1 = std::max(b.g1, slope - s.limits.max_climb(w(i, 2)));
    b.g2 = std::max(b.g2, s.limits.min_glide(w(i, 2)) - slope);
  }
  return b;
}

}  // namespace

TEST(Cost, HotPathEqualsFullEvaluation) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const CostModel cost(s);
  const Problem problem(s);
  std::mt19937_64 rng(4);
  for (int t = 0; t < 50; ++t) {
    Eigen::VectorXd xi(problem.dimension());
    for (int k = 0; k < xi.size(); ++k)
      xi(k) = std::uniform_real_distribution<double>(problem.lower()(k), problem.upper()(k))(rng);
    const Points w = problem.waypoints(xi);
    Evaluation hot;
    cost.evaluate(w.data(), int(w.rows()), hot);
    const Evaluation full = cost.evaluate(w);
    EXPECT_EQ(hot.f1_length, full.f1_length);
    EXPECT_EQ(hot.f2_altitude, full.f2_altitude);
    EXPECT_EQ(hot.f3_radar, full.f3_radar);
    EXPECT_EQ(hot.f4_missile, full.f4_missile);
    EXPECT_EQ(hot.f5_smoothness, full.f5_smoothness);
    EXPECT_EQ(hot.g1_climb, full.g1_climb);
    EXPECT_EQ(hot.g2_glide, full.g2_glide);
    EXPECT_EQ(hot.g3_turn, full.g3_turn);
    EXPECT_EQ(hot.g4_altitude, full.g4_altitude);
    EXPECT_EQ(hot.h1_nfz, full.h1_nfz);
    EXPECT_EQ(hot.constraint_value, full.constraint_value);
    EXPECT_EQ(hot.objective, full.objective);
    EXPECT_EQ(hot.success, full.success);
    EXPECT_FALSE(hot.strict_success);  // only full evaluations set it
    if (full.strict_success) EXPECT_TRUE(full.success);
  }
}

// Property test: on scenario-like worlds, the broad-phase f3/f4/h1 (and the rest) equal a
// brute-force loop over every threat and zone, on random paths, paths that visit the threats,
// and paths that leave the map.
TEST(Cost, BroadPhaseMatchesBruteForce) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0, 1);
  int nonzero_f3 = 0, nonzero_f4 = 0, nonzero_h1 = 0;
  for (int k = 1; k <= 4; ++k) {
    std::vector<Scenario> worlds;
    worlds.push_back(generate_scenario(paper_scenario_options(k)));
    GeneratorOptions dense = paper_scenario_options(k);
    dense.radars = dense.missiles = dense.no_fly_zones = 15;
    dense.seed = 99 + k;
    dense.threat_range = 4.0 + 4.0 * k;  // other cell sizes of the broad phase
    worlds.push_back(generate_scenario(dense));
    worlds.push_back(worlds.back());
    worlds.back().radar_model.zeta1 = 0.7;  // the kernel's other radar branch (pow)
    for (Scenario& s : worlds) {
      // Sites near and beyond the map edge, with ranges larger than a broad-phase cell.
      s.radars.push_back({Vector3(1, 60, s.terrain.height(1, 60)), 25.0});
      s.missiles.push_back({Vector3(99, 30, s.terrain.height(99, 30)), 18.0});
      s.no_fly_zones.push_back(NoFlyZone::cylinder(99, 50, 4));
      const CostModel cost(s);
      for (int t = 0; t < 150; ++t) {
        const int n = 3 + int(u01(rng) * 40);
        Points w(n, 3);
        for (int i = 0; i < n; ++i) {
          const int mode = (t + i) % 3;
          if (mode == 0 && !s.radars.empty()) {  // near a radar
            const Radar& r = s.radars[int(u01(rng) * s.radars.size()) % s.radars.size()];
            w.row(i) << r.position.x() + 24 * (u01(rng) - 0.5), r.position.y() + 24 * (u01(rng) - 0.5),
                r.position.z() + 14 * u01(rng);
          } else if (mode == 1 && !s.missiles.empty()) {  // near a missile or a zone
            if (u01(rng) < 0.5) {
              const Missile& m = s.missiles[int(u01(rng) * s.missiles.size()) % s.missiles.size()];
              w.row(i) << m.position.x() + 24 * (u01(rng) - 0.5), m.position.y() + 24 * (u01(rng) - 0.5),
                  m.position.z() + 14 * u01(rng);
            } else {
              const NoFlyZone& z = s.no_fly_zones[int(u01(rng) * s.no_fly_zones.size()) % s.no_fly_zones.size()];
              w.row(i) << z.center().x() + 12 * (u01(rng) - 0.5), z.center().y() + 12 * (u01(rng) - 0.5), 40 * u01(rng);
            }
          } else {  // anywhere, including outside the map
            w.row(i) << -20 + 140 * u01(rng), -20 + 140 * u01(rng), -5 + 60 * u01(rng);
          }
        }
        const Brute b = brute_force(s, w);
        Evaluation e;
        cost.evaluate(w.data(), n, e);
        const double tol = 1e-9;
        ASSERT_NEAR(e.f3_radar, b.f3, tol * (1 + b.f3)) << "k=" << k << " t=" << t;
        ASSERT_NEAR(e.f4_missile, b.f4, tol * (1 + b.f4)) << "k=" << k << " t=" << t;
        ASSERT_EQ(e.h1_nfz, b.h1) << "k=" << k << " t=" << t;
        ASSERT_NEAR(e.f1_length, b.f1, tol * b.f1);
        ASSERT_NEAR(e.f2_altitude, b.f2, tol * (1 + b.f2));
        ASSERT_NEAR(e.f5_smoothness, b.f5, 1e-7);  // acos near ±1 is ill-conditioned
        ASSERT_NEAR(e.g3_turn, b.g3, 1e-7);
        ASSERT_NEAR(e.g4_altitude, b.g4, 1e-9);
        if (std::isfinite(b.g1) && std::abs(b.g1) < 1e6) ASSERT_NEAR(e.g1_climb, b.g1, 1e-9);
        if (std::isfinite(b.g2) && std::abs(b.g2) < 1e6) ASSERT_NEAR(e.g2_glide, b.g2, 1e-9);
        ASSERT_TRUE(std::isfinite(e.fitness(10)));
        nonzero_f3 += b.f3 > 0;
        nonzero_f4 += b.f4 > 0;
        nonzero_h1 += b.h1 > 0;
      }
    }
  }
  // The paths really exercise the threats and zones.
  EXPECT_GT(nonzero_f3, 200);
  EXPECT_GT(nonzero_f4, 200);
  EXPECT_GT(nonzero_h1, 200);
}

// A broad-phase cell skips its sites above the highest point of their domes over the cell,
// which near a dome's rim is far below the site's height plus its range. No point in reach
// is lost to it: for points on and about the dome surfaces (most near the rim, where the
// dome is lowest), the threat sums are the in-range sites' terms added in index order, to
// the bit.
TEST(Cost, DomeTopsOfACellKeepEveryPointInReach) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u01(0, 1);
  int in_reach = 0, out_of_reach = 0;
  for (int k = 1; k <= 4; ++k) {
    GeneratorOptions o = paper_scenario_options(k);
    o.radars = o.missiles = 12;
    o.seed = 500 + k;
    Scenario s = generate_scenario(o);
    s.radars.push_back({Vector3(37.3, 61.9, 3.0), 31.7});   // a dome over many cells
    s.missiles.push_back({Vector3(70.1, 20.6, 0.0), 2.3});  // within about a cell
    ASSERT_EQ(s.radar_model.zeta1, 1.0);
    const CostModel cost(s);
    const RadarModel& model = s.radar_model;
    for (int t = 0; t < 20000; ++t) {
      const bool radar = t % 2 == 0;
      const std::size_t count = radar ? s.radars.size() : s.missiles.size();
      const std::size_t i = static_cast<std::size_t>(u01(rng) * count) % count;
      const Vector3 site = radar ? s.radars[i].position : s.missiles[i].position;
      const double range = radar ? s.radars[i].range : s.missiles[i].range;
      const double azimuth = 2 * kPi * u01(rng), elevation = 0.5 * kPi * std::pow(u01(rng), 3);
      const double stretch[] = {-1e-9, -1e-13, 0.0, 0.0, 1e-13};
      const double reach = range * (1 + stretch[t % 5]);
      const Vector3 p = site + reach * Vector3(std::cos(elevation) * std::cos(azimuth),
                                               std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      Points w(3, 3);
      w << -500, -500, 10, p.x(), p.y(), p.z(), -500, 400, 10;  // the ends are not summed
      Evaluation e;
      cost.evaluate(w.data(), 3, e);
      double f3 = 0.0, f4 = 0.0;  // the kernel's operations, in its order
      for (const Radar& r : s.radars) {
        const double sx = p.x() - r.position.x(), sy = p.y() - r.position.y(), sz = p.z() - r.position.z();
        const double d2 = sx * sx + sy * sy + sz * sz;
        if (!(d2 > r.range * r.range)) f3 += 1.0 / (1.0 + model.zeta2 * (d2 * d2 / model.sigma));
      }
      for (const Missile& m : s.missiles) {
        const double sx = p.x() - m.position.x(), sy = p.y() - m.position.y(), sz = p.z() - m.position.z();
        const double d2 = sx * sx + sy * sy + sz * sz;
        const double r2 = m.range * m.range, r4 = r2 * r2;
        if (!(d2 > r2)) f4 += r4 / (r4 + d2 * d2);
      }
      ASSERT_EQ(e.f3_radar, f3) << "k=" << k << " t=" << t;
      ASSERT_EQ(e.f4_missile, f4) << "k=" << k << " t=" << t;
      const double sx = p.x() - site.x(), sy = p.y() - site.y(), sz = p.z() - site.z();
      (sx * sx + sy * sy + sz * sz > range * range ? out_of_reach : in_reach) += 1;
    }
  }
  EXPECT_GT(in_reach, 20000);  // both sides of the surface are met
  EXPECT_GT(out_of_reach, 10000);

  // Where a cell's dome top is decided: points on the grid lines (and an ulp either side)
  // level with the site, on the dome surface. The grid of a lone site starts at its disc's
  // corner, with cells of the largest power of two <= 2 range / 32.
  for (const double range : {31.7, 9.3, 200.1}) {
    Scenario s = flat_world();
    const Vector3 site(41.03, 57.91, 2.2);
    s.radars.push_back({site, range});
    s.missiles.push_back({site, range});
    const CostModel cost(s);
    const double inf = std::numeric_limits<double>::infinity();
    int exponent = 0;
    std::frexp(2 * range / 32.0, &exponent);
    const double cell = std::ldexp(1.0, exponent - 1), x0 = site.x() - range;
    for (int line = 1; x0 + line * cell < site.x() + range; ++line) {
      for (const double x :
           {std::nextafter(x0 + line * cell, -inf), x0 + line * cell, std::nextafter(x0 + line * cell, inf)}) {
        const double dh = std::abs(x - site.x());
        const double up = std::sqrt(std::max(0.0, range * range - dh * dh));
        for (const double z :
             {site.z() + up, std::nextafter(site.z() + up, -inf), std::nextafter(site.z() + up, inf)}) {
          Points w(3, 3);
          w << -500, -500, 10, x, site.y(), z, -500, 400, 10;
          Evaluation e;
          cost.evaluate(w.data(), 3, e);
          const double sx = x - site.x(), sy = 0.0, sz = z - site.z();
          const double d2 = sx * sx + sy * sy + sz * sz, r2 = range * range;
          const double f3 = d2 > r2 ? 0.0 : 1.0 / (1.0 + s.radar_model.zeta2 * (d2 * d2 / s.radar_model.sigma));
          const double f4 = d2 > r2 ? 0.0 : r2 * r2 / (r2 * r2 + d2 * d2);
          ASSERT_EQ(e.f3_radar, f3) << range << " " << x << " " << z;
          ASSERT_EQ(e.f4_missile, f4) << range << " " << x << " " << z;
        }
      }
    }
  }
}

TEST(Cost, ZoneCountMatchesContainsOnEveryShapeAndEdge) {
  // The broad phase classifies each cell against each zone's footprint (inside, outside or
  // across its edge, with a margin) and skips the footprint test where it can: the count must
  // still be exactly NoFlyZone::contains' for every point, on edges and corners too.
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u01(0, 1);
  Scenario s = generate_scenario(paper_scenario_options(2));
  s.radars.clear(), s.missiles.clear(), s.no_fly_zones.clear();
  for (int i = 0; i < 12; ++i) {
    const double cx = 10 + 80 * u01(rng), cy = 10 + 80 * u01(rng), size = 3 + 15 * u01(rng);
    const double z_min = i % 3 == 0 ? 5 + 10 * u01(rng) : NoFlyZone::kDefaultZMin;
    const double z_max = i % 4 == 0 ? 20 + 20 * u01(rng) : NoFlyZone::kDefaultZMax;
    if (i % 3 == 0) {
      s.no_fly_zones.push_back(NoFlyZone::cylinder(cx, cy, size, z_min, z_max));
    } else if (i % 3 == 1) {
      s.no_fly_zones.push_back(NoFlyZone::box(cx, cy, size, 0.5 * size, 3.0 * u01(rng), z_min, z_max));
    } else {
      Eigen::MatrixX2d hexagon(6, 2);
      for (int k = 0; k < 6; ++k)
        hexagon.row(k) << cx + size * std::cos(k * M_PI / 3 + 0.1 * i), cy + size * std::sin(k * M_PI / 3 + 0.1 * i);
      s.no_fly_zones.push_back(NoFlyZone::polygon(hexagon, z_min, z_max));
    }
  }
  s.no_fly_zones.push_back(NoFlyZone::box(50, 50, 40, 40, 0.0));  // covers whole cells, edges on cell lines
  // Smaller than a cell: more edges cross a cell than a cell's zone test holds.
  s.no_fly_zones.push_back(NoFlyZone::box(31.1, 77.3, 0.7, 0.5, 0.4));
  Eigen::MatrixX2d triangle(3, 2);
  triangle << 60.2, 20.1, 61.0, 20.3, 60.5, 21.2;
  s.no_fly_zones.push_back(NoFlyZone::polygon(triangle, 2.0, 30.0));
  const CostModel cost(s);
  int inside = 0, on_boundary = 0;
  for (int t = 0; t < 100000; ++t) {
    Vector3 p(-5 + 110 * u01(rng), -5 + 110 * u01(rng), 45 * u01(rng));
    const NoFlyZone& z = s.no_fly_zones[t % s.no_fly_zones.size()];
    if (t % 4 == 1 && z.shape() != NoFlyZone::Shape::Cylinder) {  // on an edge or a vertex
      const Eigen::MatrixX2d& v = z.vertices();
      const int k = int(u01(rng) * v.rows()) % int(v.rows());
      const double a = t % 8 == 1 ? 0.0 : u01(rng);
      p.x() = v(k, 0) + a * (v((k + 1) % v.rows(), 0) - v(k, 0));
      p.y() = v(k, 1) + a * (v((k + 1) % v.rows(), 1) - v(k, 1));
      ++on_boundary;
    } else if (t % 4 == 1) {  // on the circle
      const double a = 2 * M_PI * u01(rng);
      p.x() = z.center().x() + z.radius() * std::cos(a), p.y() = z.center().y() + z.radius() * std::sin(a);
      ++on_boundary;
    } else if (t % 4 == 2) {  // on a broad-phase cell line (the cells are 2 m here)
      p.x() = std::round(p.x() / 2) * 2;
    }
    if (t % 16 == 3) p.z() = z.z_min();  // on the band's edges
    if (t % 16 == 7) p.z() = z.z_max();
    Points w(3, 3);
    w << 0, 0, 30, p.x(), p.y(), p.z(), 100, 100, 30;
    bool in = false;
    for (const NoFlyZone& zone : s.no_fly_zones) in = in || zone.contains(p);
    Evaluation e;
    cost.evaluate(w.data(), 3, e);
    ASSERT_EQ(e.h1_nfz, in ? 1 : 0) << "point " << p.transpose() << " (t = " << t << ")";
    inside += in;
  }
  EXPECT_GT(inside, 20000);
  EXPECT_GT(on_boundary, 20000);
}

TEST(Cost, TurningAnglesWithinAFewUlpOfLibmAtan2) {
  // The hot path computes the turning angle without libm (a branch-free arctangent, so that
  // the batch loops vectorize): f5 and g3 of three-point paths against std::atan2, over
  // every turn from straight on to straight back, tiny and huge legs, and exact right angles.
  const CostModel cost(flat_world());
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> angle(-kPi, kPi), u01(0, 1);
  double worst = 0;
  for (int t = 0; t < 200000; ++t) {
    const double a1 = angle(rng);
    double turn = angle(rng);
    if (t % 7 == 0) turn = (t % 14 == 0 ? 1 : -1) * std::ldexp(u01(rng), -int(u01(rng) * 40));  // near 0
    if (t % 11 == 0) turn = kPi - std::ldexp(u01(rng), -int(u01(rng) * 40));                    // near reversal
    if (t % 13 == 0) turn = (t % 26 == 0 ? 0.5 : -0.5) * kPi;
    const double l1 = std::ldexp(0.5 + u01(rng), -int(u01(rng) * 20));
    const double l2 = std::ldexp(0.5 + u01(rng), int(u01(rng) * 6));
    const Points w = points(
        {{50, 50, 10},
         {50 + l1 * std::cos(a1), 50 + l1 * std::sin(a1), 10},
         {50 + l1 * std::cos(a1) + l2 * std::cos(a1 + turn), 50 + l1 * std::sin(a1) + l2 * std::sin(a1 + turn), 10}});
    const double ax = w(1, 0) - w(0, 0), ay = w(1, 1) - w(0, 1), bx = w(2, 0) - w(1, 0), by = w(2, 1) - w(1, 1);
    const double expected = std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by);
    Evaluation e;
    cost.evaluate(w.data(), 3, e);
    worst = std::max(worst, std::abs(e.f5_smoothness - expected));
    ASSERT_NEAR(e.f5_smoothness, expected, 4.5e-16) << "turn " << turn << " legs " << l1 << ", " << l2;
    ASSERT_EQ(e.g3_turn, e.f5_smoothness - cost.scenario().limits.theta_max);
  }
  EXPECT_LT(worst, 4.5e-16);
  // Exact cases: straight on is exactly 0, straight back exactly π, a right angle π/2.
  Evaluation e;
  cost.evaluate(points({{10, 10, 10}, {20, 20, 10}, {30, 30, 10}}).data(), 3, e);
  EXPECT_EQ(e.f5_smoothness, 0.0);
  cost.evaluate(points({{10, 10, 10}, {20, 20, 10}, {15, 15, 10}}).data(), 3, e);
  EXPECT_EQ(e.f5_smoothness, std::atan2(0.0, -1.0));
  cost.evaluate(points({{10, 10, 10}, {20, 10, 10}, {20, 30, 10}}).data(), 3, e);
  EXPECT_EQ(e.f5_smoothness, std::atan2(1.0, 0.0));
}

TEST(Cost, StrictCheckAgreesWithFcl) {
  // The strict segment check is the analytic SegmentZoneIntersector; FCL's CollisionWorld must give
  // the same first segment on random paths through scenario 4's zones.
  const Scenario& s = paper(4);
  const CostModel cost(s);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 100), step(-9, 9), z(0, 60);
  int hit = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = 35;
    Points w(n, 3);
    w.row(0) << u(rng), u(rng), z(rng);
    for (int i = 1; i < n; ++i)
      w.row(i) << std::clamp(w(i - 1, 0) + step(rng), 0.0, 100.0), std::clamp(w(i - 1, 1) + step(rng), 0.0, 100.0),
          std::clamp(w(i - 1, 2) + step(rng) / 3, 0.0, 60.0);
    Evaluation e;
    cost.polyline_clear(w, e);
    EXPECT_EQ(e.first_segment_in_nfz, cost.collision_world().first_segment_hit(w)) << "path " << t;
    hit += e.first_segment_in_nfz >= 0;
  }
  EXPECT_GT(hit, 50);
  EXPECT_LT(hit, 290);
}
