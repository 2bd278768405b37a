// Objectives and constraints (docs/model.md, eq. 7–20 and the success test) on paths
// computed by hand, and the broad phase against a brute-force evaluation.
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

Evaluation eval(const Scenario& s, const Points& w) { return CostModel(s).evaluate(w); }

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

TEST(Cost, StraightLine) {
  const Scenario s = flat_world();
  const Points w = straight(s.start, s.goal, 35);
  const Evaluation e = eval(s, w);
  EXPECT_NEAR(e.f1_length, 1.0, 1e-12);
  EXPECT_NEAR(e.f2_altitude, 33 * 10.0 / 35, 1e-12);  // Σ interior (z − 0) / n
  EXPECT_EQ(e.f3_radar, 0.0);
  EXPECT_EQ(e.f4_missile, 0.0);
  EXPECT_NEAR(e.f5_smoothness, 0.0, 1e-7);
  EXPECT_NEAR(e.g1_climb, -alpha_paper(10.0), 1e-12);
  EXPECT_NEAR(e.g2_glide, beta_paper(10.0), 1e-12);
  EXPECT_NEAR(e.g3_turn, -deg(45), 1e-7);
  EXPECT_NEAR(e.g4_altitude, 5.0 - 10.0, 1e-12);
  EXPECT_EQ(e.h1_nfz, 0);
  EXPECT_EQ(e.constraint_value, 0.0);
  EXPECT_NEAR(e.objective, 0.2 * 1.0 + 0.1 * 330.0 / 35, 1e-7);
  EXPECT_EQ(e.conditions_met(), 5);
  EXPECT_TRUE(e.success);
  EXPECT_TRUE(e.strict_success);
  EXPECT_EQ(e.first_segment_in_nfz, -1);
  EXPECT_NEAR(e.min_polyline_clearance, 10.0, 1e-12);
  EXPECT_NEAR(e.fitness(10.0), e.objective, 1e-15);
}

TEST(Cost, LengthIsReadAsLengthOverTheDirectDistance) {
  // Eq. 8 printed literally, Σ √‖w_i − w_{i−1}‖ / √‖w_n − w_0‖, gives √(n − 1) ≈ 5.83 for a
  // straight path of 35 equal legs: 0.2 × 5.83 = 1.17 alone would exceed the paper's own
  // AF = 0.65 on scenario 1. hhpso reads ‖·‖ as the squared norm: f1 = length / |ST| ≥ 1.
  const Scenario s = flat_world();
  for (int n : {2, 3, 35, 100}) EXPECT_NEAR(eval(s, straight(s.start, s.goal, n)).f1_length, 1.0, 1e-12) << n;
  const Points w = straight(s.start, s.goal, 35);
  double literal = 0;
  for (int i = 1; i < 35; ++i) literal += std::sqrt((w.row(i) - w.row(i - 1)).norm());
  literal /= std::sqrt((w.row(34) - w.row(0)).norm());
  EXPECT_NEAR(literal, std::sqrt(34.0), 1e-9);
  EXPECT_GT(0.2 * literal, 0.65);
  // A detour through (95, 5): length 180 over the direct 90√2.
  EXPECT_NEAR(eval(s, points({{5, 5, 10}, {95, 5, 10}, {95, 95, 10}})).f1_length, 180 / (90 * std::sqrt(2.0)), 1e-12);
}

TEST(Cost, EndPointsAreNotInteriorWaypoints) {
  // f2..f5, g3, g4 and h1 run over the interior waypoints w_1..w_{n−2}: S and T are fixed
  // (eq. 9–12 and 20 sum i = 1..n−1 of the paper's w_0..w_n). A radar and a missile at S
  // and at T, and ends below H_safe, change none of them (a scenario's zones may not hold S
  // or T, so h1 is checked in NoFlyZoneCountsInteriorWaypoints).
  Scenario s = flat_world();
  s.start = Vector3(5, 5, 1);
  s.goal = Vector3(95, 95, 1);
  for (const Vector3& p : {s.start, s.goal}) {
    Radar r;
    r.position = Vector3(p.x(), p.y(), 0);
    r.range = 4;
    s.radars.push_back(r);
    Missile m;
    m.position = r.position;
    m.range = 4;
    s.missiles.push_back(m);
  }
  const Points w = points({{5, 5, 1}, {30, 30, 10}, {60, 60, 10}, {95, 95, 1}});
  const Evaluation e = eval(s, w);
  EXPECT_EQ(e.f3_radar, 0.0);
  EXPECT_EQ(e.f4_missile, 0.0);
  EXPECT_NEAR(e.f2_altitude, 20.0 / 4, 1e-12);    // (10 + 10) / n, n = 4
  EXPECT_NEAR(e.g4_altitude, 5.0 - 10.0, 1e-12);  // S and T at 1 m do not count
  // f5 is the mean over the n − 2 interior turning points (eq. 12's 1/(n−1) over the
  // paper's n − 1 interior points): one straight interior point and one 90° turn.
  const Evaluation t = eval(s, points({{10, 10, 10}, {30, 10, 10}, {50, 10, 10}, {50, 30, 10}}));
  EXPECT_NEAR(t.f5_smoothness, (0.0 + kPi / 2) / 2, 1e-12);
  // A path of two waypoints has no interior: the altitude condition falls back to S and T.
  const Evaluation two = eval(s, points({{5, 5, 1}, {95, 95, 1}}));
  EXPECT_EQ(two.f2_altitude, 0.0);
  EXPECT_NEAR(two.g4_altitude, 5.0 - 1.0, 1e-12);
  EXPECT_NEAR(two.g3_turn, -deg(45), 1e-12);
}

TEST(Cost, SlopesCoverEveryFlownSegmentTheFirstAndTheLastIncluded) {
  // g1/g2 take the max over all n − 1 segments, S → w_1 and w_{n−2} → T included (the
  // paper's i = 1..n−1 would drop S → w_1): every flown segment is checked.
  const Scenario s = flat_world();
  // Only the first segment climbs steeply (0.8 over 10 m); the rest is level.
  const Evaluation first = eval(s, points({{10, 10, 10}, {20, 10, 18}, {40, 10, 18}, {60, 10, 18}}));
  EXPECT_NEAR(first.g1_climb, 0.8 - alpha_paper(10), 1e-12);
  EXPECT_GT(first.g1_climb, 0.0);
  // Only the last segment dives steeply (−0.8 over 10 m).
  const Evaluation last = eval(s, points({{10, 10, 18}, {30, 10, 18}, {50, 10, 18}, {60, 10, 10}}));
  EXPECT_NEAR(last.g2_glide, beta_paper(18) + 0.8, 1e-12);
  EXPECT_GT(last.g2_glide, 0.0);
}

TEST(Cost, RightAngleTurns) {
  const Scenario s = flat_world();
  const Points w = points({{10, 10, 10}, {50, 10, 10}, {50, 50, 10}, {90, 50, 10}});
  const Evaluation e = eval(s, w);
  EXPECT_NEAR(e.f1_length, 120.0 / std::hypot(80.0, 40.0), 1e-12);
  EXPECT_NEAR(e.f5_smoothness, kPi / 2, 1e-12);
  EXPECT_NEAR(e.g3_turn, kPi / 2 - kPi / 4, 1e-12);
  EXPECT_NEAR(e.f2_altitude, 20.0 / 4, 1e-12);
  EXPECT_EQ(e.conditions_met(), 4);
  EXPECT_NEAR(e.constraint_value, std::pow(kPi / 4, 2), 1e-12);
  EXPECT_FALSE(e.success);  // CV = (π/4)² = 0.617 > 0.1
}

TEST(Cost, KnownTurningAngles) {
  const Scenario s = flat_world();
  // Headings 0°, 30°, 90°, 90°, 180°(back) → turns 30°, 60°, 0°, 90°.
  Points w(6, 3);
  Vector3 p(20, 20, 10);
  const double headings[] = {0, 30, 90, 90, 180};
  w.row(0) = p.transpose();
  for (int i = 0; i < 5; ++i) {
    p += 10 * Vector3(std::cos(deg(headings[i])), std::sin(deg(headings[i])), 0.1 * i);
    w.row(i + 1) = p.transpose();
  }
  const Evaluation e = eval(s, w);
  EXPECT_NEAR(e.f5_smoothness, deg(30 + 60 + 0 + 90) / 4, 1e-7);  // acos near 1: ~1e-8
  EXPECT_NEAR(e.g3_turn, deg(90) - deg(45), 1e-9);
  // A full reversal is π; a repeated point (zero-length horizontal segment) gives 0.
  const Evaluation r = eval(s, points({{10, 10, 10}, {30, 10, 10}, {20, 10, 10}}));
  EXPECT_NEAR(r.f5_smoothness, kPi, 1e-9);
  const Evaluation z = eval(s, points({{10, 10, 10}, {30, 10, 10}, {30, 10, 10}, {30, 40, 10}}));
  EXPECT_NEAR(z.f5_smoothness, 0.0, 1e-12);
  EXPECT_TRUE(std::isfinite(z.objective));
  // Climbing does not change the horizontal turning angle.
  const Evaluation c = eval(s, points({{10, 10, 10}, {30, 10, 12}, {30, 30, 14}}));
  EXPECT_NEAR(c.f5_smoothness, kPi / 2, 1e-12);
}

TEST(Cost, AltitudeOnFlatTerrain) {
  const Scenario s = flat_world();
  const Points w = points({{10, 10, 10}, {20, 10, 12}, {30, 10, 15}, {40, 10, 20}, {50, 10, 10}});
  const Evaluation e = eval(s, w);
  EXPECT_NEAR(e.f2_altitude, (12.0 + 15.0 + 20.0) / 5, 1e-12);
  EXPECT_NEAR(e.g4_altitude, 5.0 - 12.0, 1e-12);
  // Below the ground counts 0 in f2 and drives g4.
  const Points u = points({{10, 10, 10}, {20, 10, -3}, {30, 10, 6}, {40, 10, 10}});
  const Evaluation f = eval(s, u);
  EXPECT_NEAR(f.f2_altitude, 6.0 / 4, 1e-12);
  EXPECT_NEAR(f.g4_altitude, 5.0 + 3.0, 1e-12);
}

TEST(Cost, AltitudeOnHills) {
  Scenario s = flat_world();
  Eigen::MatrixXd h(101, 101);
  for (int k = 0; k <= 100; ++k)
    for (int l = 0; l <= 100; ++l) h(k, l) = 0.1 * l + 0.05 * k;  // plane z = 0.1x + 0.05y
  s.terrain = Terrain::grid(0, 0, 1, h);
  s.start.z() = 0.1 * 5 + 0.05 * 5 + 10;
  s.goal.z() = 0.1 * 95 + 0.05 * 95 + 10;
  const Points w = points({{10, 10, 10}, {20.5, 30.25, 9}, {40, 40, 3}, {60, 80, 30}});
  const Evaluation e = eval(s, w);
  const double c1 = 9 - (2.05 + 1.5125), c2 = 3 - (4 + 2);
  EXPECT_NEAR(e.f2_altitude, std::max(0.0, c1) / 4 + 0.0, 1e-9);
  EXPECT_NEAR(e.g4_altitude, 5 - std::min(c1, c2), 1e-9);
}

TEST(Cost, ClimbAndGlideSlopes) {
  const Scenario s = flat_world();
  // Horizontal steps of 10 m: slopes 0.2, −0.1, 0, 0.4, −0.5.
  const Points w = points({{10, 10, 10}, {20, 10, 12}, {30, 10, 11}, {40, 10, 11}, {50, 10, 15}, {60, 10, 10}});
  const Evaluation e = eval(s, w);
  const double z[] = {10, 12, 11, 11, 15};
  const double slope[] = {0.2, -0.1, 0.0, 0.4, -0.5};
  double g1 = -1e9, g2 = -1e9;
  for (int i = 0; i < 5; ++i) {
    g1 = std::max(g1, slope[i] - alpha_paper(z[i]));
    g2 = std::max(g2, beta_paper(z[i]) - slope[i]);
  }
  EXPECT_NEAR(e.g1_climb, g1, 1e-12);  // 0.4 − α(11) < 0
  EXPECT_NEAR(e.g2_glide, g2, 1e-12);  // β(15) + 0.5 > 0
  EXPECT_LT(e.g1_climb, 0.0);
  EXPECT_GT(e.g2_glide, 0.0);
  EXPECT_NEAR(e.g2_glide, beta_paper(15) + 0.5, 1e-12);
  // Along a diagonal the horizontal length is √2 · 10.
  const Evaluation d = eval(s, points({{10, 10, 10}, {20, 20, 16}, {30, 30, 16}}));
  EXPECT_NEAR(d.g1_climb, 6 / std::sqrt(200.0) - alpha_paper(10), 1e-12);
  EXPECT_NEAR(d.constraint_value, std::pow(6 / std::sqrt(200.0) - alpha_paper(10), 2), 1e-12);
}

TEST(Cost, VerticalSegmentIsALargeFiniteSlope) {
  const Scenario s = flat_world();
  const Evaluation up = eval(s, points({{10, 10, 10}, {10, 10, 20}, {30, 10, 20}}));
  EXPECT_TRUE(std::isfinite(up.g1_climb));
  EXPECT_GT(up.g1_climb, 1e3);
  EXPECT_TRUE(std::isfinite(up.fitness(10)));
  EXPECT_TRUE(std::isfinite(up.constraint_value));
  EXPECT_LT(up.g2_glide, 0.0);
  const Evaluation down = eval(s, points({{10, 10, 20}, {10, 10, 10}, {30, 10, 10}}));
  EXPECT_TRUE(std::isfinite(down.g2_glide));
  EXPECT_GT(down.g2_glide, 1e3);
  EXPECT_LT(down.g1_climb, 0.0);
  EXPECT_TRUE(std::isfinite(down.fitness(10)));
  // A repeated point (no movement at all) is a zero slope, not a steep one.
  const Evaluation still = eval(s, points({{10, 10, 10}, {10, 10, 10}, {30, 10, 10}}));
  EXPECT_NEAR(still.g1_climb, -alpha_paper(10), 1e-12);
  EXPECT_TRUE(std::isfinite(still.fitness(10)));
}

TEST(Cost, ThreatsOnAPath) {
  Scenario s = flat_world();
  s.radars.push_back({Vector3(30, 10, 0), 10.0});
  s.missiles.push_back({Vector3(60, 10, 0), 10.0});
  s.missiles.push_back({Vector3(63, 10, 0), 10.0});
  // Interior waypoints at 5 m height over each site and one far away.
  const Points w = points({{10, 10, 5}, {30, 10, 5}, {60, 10, 5}, {80, 10, 5}, {90, 10, 5}});
  const Evaluation e = eval(s, w);
  const RadarModel m;
  EXPECT_NEAR(e.f3_radar, 1.0 / (1 + m.zeta2 * 625 / m.sigma), 1e-12);
  const double d2 = 9 + 25;  // to the second missile
  EXPECT_NEAR(e.f4_missile, 1e4 / (1e4 + 625) + 1e4 / (1e4 + d2 * d2), 1e-12);
  EXPECT_NEAR(e.objective,
              0.2 * e.f1_length + 0.1 * e.f2_altitude + 0.3 * e.f3_radar + 0.3 * e.f4_missile + 0.1 * e.f5_smoothness,
              1e-12);
  // The end points are not counted (interior waypoints only).
  const Evaluation ends = eval(s, points({{30, 10, 5}, {45, 10, 5}, {60, 10, 5}}));
  EXPECT_EQ(ends.f3_radar, 0.0);
  EXPECT_EQ(ends.f4_missile, 0.0);
}

TEST(Cost, WeightsAndRadarModelFromTheScenario) {
  Scenario s = flat_world();
  s.radars.push_back({Vector3(30, 10, 0), 10.0});
  s.weights = {1, 2, 3, 4, 5};
  s.radar_model.sigma = 1.0;
  s.radar_model.zeta2 = 1e-3;
  const Points w = points({{10, 10, 5}, {30, 10, 4}, {40, 30, 5}, {90, 10, 5}});
  const Evaluation e = eval(s, w);
  EXPECT_NEAR(e.f3_radar, 1.0 / (1 + 1e-3 * 256.0), 1e-12);
  EXPECT_NEAR(e.objective, e.f1_length + 2 * e.f2_altitude + 3 * e.f3_radar + 4 * e.f4_missile + 5 * e.f5_smoothness,
              1e-12);
}

TEST(Cost, NoFlyZoneCountsInteriorWaypoints) {
  Scenario s = flat_world();
  s.no_fly_zones.push_back(NoFlyZone::box(50, 50, 20, 20, 0.0));  // [40, 60]²
  const Points w = straight(s.start, s.goal, 35);
  // x_i = 5 + 90 i / 34 lies in [40, 60] for i = 14..20.
  const Evaluation e = eval(s, w);
  EXPECT_EQ(e.h1_nfz, 7);
  EXPECT_NEAR(e.constraint_value, 7.0, 1e-12);
  EXPECT_EQ(e.conditions_met(), 4);
  EXPECT_FALSE(e.success);
  EXPECT_FALSE(e.strict_success);
  EXPECT_GE(e.first_segment_in_nfz, 0);
  EXPECT_NEAR(e.fitness(10), e.objective + 70.0, 1e-9);
  // Two overlapping zones still count a waypoint once.
  s.no_fly_zones.push_back(NoFlyZone::cylinder(50, 50, 3));
  EXPECT_EQ(eval(s, w).h1_nfz, 7);
  // End points inside a zone are not counted.
  Scenario t = flat_world();
  t.no_fly_zones.push_back(NoFlyZone::box(30, 30, 4, 4, 0.0));
  const Evaluation ends = eval(t, points({{30, 30, 10}, {50, 50, 10}, {70, 70, 10}}));
  EXPECT_EQ(ends.h1_nfz, 0);
  // A low zone is flown over.
  Scenario low = flat_world();
  low.no_fly_zones.push_back(NoFlyZone::box(50, 50, 20, 20, 0.0, 0.0, 8.0));
  const Evaluation over = eval(low, w);
  EXPECT_EQ(over.h1_nfz, 0);
  EXPECT_TRUE(over.strict_success);
}

TEST(Cost, SegmentCuttingAZoneCornerPassesH1ButFailsStrict) {
  Scenario s = flat_world();
  s.no_fly_zones.push_back(NoFlyZone::box(50, 50, 20, 20, 0.0));  // [40, 60]²
  // Segment 2, (55, 36) → (64, 45) on y = x − 19, is inside for x in [59, 60]; both ends are
  // outside. All turns are below 45°, the path is level at 10 m.
  const Points w = points({{5, 5, 10}, {30, 20, 10}, {55, 36, 10}, {64, 45, 10}, {95, 95, 10}});
  const Evaluation e = eval(s, w);
  EXPECT_EQ(e.h1_nfz, 0);
  EXPECT_LE(e.g3_turn, 0.0);
  EXPECT_EQ(e.conditions_met(), 5);
  EXPECT_EQ(e.constraint_value, 0.0);
  EXPECT_TRUE(e.success);
  EXPECT_FALSE(e.strict_success);
  EXPECT_EQ(e.first_segment_in_nfz, 2);
  // polyline_clear alone agrees.
  Evaluation p;
  EXPECT_FALSE(CostModel(s).polyline_clear(w, p));
  EXPECT_EQ(p.first_segment_in_nfz, 2);
  // Moving the segment 2 m off the corner clears it.
  Points v = w;
  v.row(2) << 57, 34, 10;
  v.row(3) << 66, 43, 10;
  const Evaluation f = eval(s, v);
  EXPECT_TRUE(f.strict_success);
  EXPECT_EQ(f.first_segment_in_nfz, -1);
}

TEST(Cost, TerrainBetweenWaypointsFailsStrict) {
  // An 8 m spike at (50, 50): the level 10 m path of 34 waypoints passes over it between two
  // waypoints, so g4 holds (every waypoint is 10 m up) but the polyline comes within 2 m.
  Scenario s = flat_world();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(101, 101);
  h(50, 50) = 8.0;
  s.terrain = Terrain::grid(0, 0, 1, h);
  const Points w = straight(s.start, s.goal, 34);
  const Evaluation e = eval(s, w);
  EXPECT_NEAR(e.g4_altitude, -5.0, 1e-12);
  EXPECT_TRUE(e.success);
  EXPECT_EQ(e.first_segment_in_nfz, -1);
  EXPECT_NEAR(e.min_polyline_clearance, 2.0, 1e-9);
  EXPECT_FALSE(e.strict_success);
  Evaluation p;
  EXPECT_FALSE(CostModel(s).polyline_clear(w, p));
  EXPECT_NEAR(p.min_polyline_clearance, 2.0, 1e-9);
}

TEST(Cost, SuccessNeedsThreeConditionsAndSmallCV) {
  const Scenario s = flat_world();
  // Turn of 50° (g3 = 5° = 0.0873) and one waypoint at 4.8 m (g4 = 0.2): CV = 0.0476, three
  // conditions hold → the paper's success, but not strict success.
  Points w(4, 3);
  w.row(0) << 10, 10, 10;
  w.row(1) << 30, 10, 10;
  w.row(2) << 30 + 20 * std::cos(deg(50)), 10 + 20 * std::sin(deg(50)), 4.8;
  w.row(3) << w(2, 0) + 20 * std::cos(deg(50)), w(2, 1) + 20 * std::sin(deg(50)), 4.8;
  Evaluation e = eval(s, w);
  EXPECT_NEAR(e.g3_turn, deg(5), 1e-9);
  EXPECT_NEAR(e.g4_altitude, 0.2, 1e-9);
  EXPECT_LT(e.g1_climb, 0.0);
  EXPECT_LT(e.g2_glide, 0.0);  // slope −5.2/20 = −0.26 > β
  EXPECT_EQ(e.conditions_met(), 3);
  EXPECT_NEAR(e.constraint_value, deg(5) * deg(5) + 0.04, 1e-9);
  EXPECT_TRUE(e.success);
  EXPECT_FALSE(e.strict_success);
  // A steeper glide breaks a third condition: only 2 hold, no success though CV is small.
  w(1, 2) = 11.8;  // slope (4.8 − 11.8)/20 = −0.35 < β ≈ −0.3257
  e = eval(s, w);
  EXPECT_GT(e.g2_glide, 0.0);
  EXPECT_NEAR(e.g2_glide, beta_paper(11.8) + 0.35, 1e-9);
  EXPECT_LT(e.constraint_value, 0.1);
  EXPECT_EQ(e.conditions_met(), 2);
  EXPECT_FALSE(e.success);
  // CV above 0.1 with 4 conditions: no success.
  const Evaluation r = eval(s, points({{10, 10, 10}, {50, 10, 10}, {50, 50, 10}, {90, 50, 10}}));
  EXPECT_EQ(r.conditions_met(), 4);
  EXPECT_GT(r.constraint_value, 0.1);
  EXPECT_FALSE(r.success);
}

TEST(Cost, ConstraintValueIsSumOfSquaredViolationsPlusH1) {
  Scenario s = flat_world();
  s.no_fly_zones.push_back(NoFlyZone::cylinder(30, 10, 2));
  const Points w = points({{10, 10, 10}, {30, 10, 3}, {40, 10, 12}, {40, 40, 12}, {60, 40, 12}});
  const Evaluation e = eval(s, w);
  const double expect = std::pow(std::max(0.0, e.g1_climb), 2) + std::pow(std::max(0.0, e.g2_glide), 2) +
                        std::pow(std::max(0.0, e.g3_turn), 2) + std::pow(std::max(0.0, e.g4_altitude), 2) + e.h1_nfz;
  EXPECT_EQ(e.h1_nfz, 1);
  EXPECT_GT(e.g1_climb, 0.0);
  EXPECT_GT(e.g3_turn, 0.0);
  EXPECT_GT(e.g4_altitude, 0.0);
  EXPECT_NEAR(e.constraint_value, expect, 1e-12);
  EXPECT_NEAR(e.fitness(2.5), e.objective + 2.5 * expect, 1e-12);
}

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

TEST(Cost, RejectsBadWaypointArrays) {
  const CostModel cost(flat_world());
  EXPECT_THROW(cost.evaluate(Points(1, 3)), InvalidInput);
  EXPECT_THROW(cost.evaluate(Points(0, 3)), InvalidInput);
  Points nan = straight(Vector3(5, 5, 10), Vector3(95, 95, 10), 5);
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cost.evaluate(nan), InvalidInput);
  nan(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(cost.evaluate(nan), InvalidInput);
  // Two points (no interior waypoint) are valid.
  const Evaluation two = cost.evaluate(points({{5, 5, 10}, {95, 95, 10}}));
  EXPECT_NEAR(two.f1_length, 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(two.objective));
}

TEST(Cost, PenaltyHelpers) {
  EXPECT_DOUBLE_EQ(penalty_factor(25, 25), 10.0);
  EXPECT_DOUBLE_EQ(penalty_factor(5, 25), 0.4);
  EXPECT_DOUBLE_EQ(kFinalPenalty, 10.0);
  Evaluation e;
  e.objective = 1.5;
  e.constraint_value = 0.25;
  EXPECT_DOUBLE_EQ(e.fitness(4), 2.5);
}

namespace {

// Every field of two evaluations, bit for bit (NaN equal to NaN).
void expect_identical(const Evaluation& a, const Evaluation& b) {
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_TRUE(same(a.f1_length, b.f1_length));
  EXPECT_TRUE(same(a.f2_altitude, b.f2_altitude));
  EXPECT_TRUE(same(a.f3_radar, b.f3_radar));
  EXPECT_TRUE(same(a.f4_missile, b.f4_missile));
  EXPECT_TRUE(same(a.f5_smoothness, b.f5_smoothness));
  EXPECT_TRUE(same(a.g1_climb, b.g1_climb));
  EXPECT_TRUE(same(a.g2_glide, b.g2_glide));
  EXPECT_TRUE(same(a.g3_turn, b.g3_turn));
  EXPECT_TRUE(same(a.g4_altitude, b.g4_altitude));
  EXPECT_EQ(a.h1_nfz, b.h1_nfz);
  EXPECT_TRUE(same(a.constraint_value, b.constraint_value));
  EXPECT_TRUE(same(a.objective, b.objective));
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.strict_success, b.strict_success);
  EXPECT_EQ(a.first_segment_in_nfz, b.first_segment_in_nfz);
  EXPECT_TRUE(same(a.min_polyline_clearance, b.min_polyline_clearance));
}

}  // namespace

TEST(Cost, LeadInAddsTheTurnAtTheJunction) {
  // A straight path east; the lead-in comes from the south, so the vehicle turns 90° at the
  // start: g3 sees it (90° − 45°), f5 is its mean over the three turns, the rest is unchanged.
  const Scenario s = flat_world();
  const CostModel model(s);
  const Points w = points({{10, 10, 10}, {20, 10, 10}, {30, 10, 10}, {40, 10, 10}});
  const Evaluation plain = model.evaluate(w);
  EXPECT_NEAR(plain.g3_turn, -deg(45), 1e-12);
  EXPECT_EQ(plain.f5_smoothness, 0.0);
  EXPECT_TRUE(plain.strict_success);
  const Evaluation sharp = model.evaluate(w, points({{10, -10, 10}, {10, 0, 10}, {10, 5, 10}}));
  EXPECT_NEAR(sharp.g3_turn, deg(45), 1e-12);
  EXPECT_NEAR(sharp.f5_smoothness, (kPi / 2) / 3, 1e-12);
  EXPECT_NEAR(sharp.constraint_value, deg(45) * deg(45), 1e-12);
  EXPECT_FALSE(sharp.success);  // CV 0.62 > 0.1
  EXPECT_FALSE(sharp.strict_success);
  EXPECT_EQ(sharp.f1_length, plain.f1_length);
  EXPECT_EQ(sharp.f2_altitude, plain.f2_altitude);
  EXPECT_EQ(sharp.g1_climb, plain.g1_climb);
  EXPECT_EQ(sharp.g4_altitude, plain.g4_altitude);
  EXPECT_NEAR(sharp.objective - plain.objective, s.weights[4] * (kPi / 2) / 3, 1e-12);
  // Only the junction counts: a lead-in with its own sharp turns but arriving along the path
  // changes nothing but f5's count of turns.
  const Evaluation aligned = model.evaluate(w, points({{0, 30, 10}, {0, 10, 10}, {5, 10, 10}}));
  EXPECT_NEAR(aligned.g3_turn, -deg(45), 1e-12);
  EXPECT_EQ(aligned.f5_smoothness, 0.0);
  EXPECT_TRUE(aligned.strict_success);
  // A gentle 30° turn passes; a lead-in ending on the start takes the heading before it.
  const Evaluation gentle =
      model.evaluate(w, points({{10 - 10 * std::cos(deg(30)), 10 - 10 * std::sin(deg(30)), 10}, {10, 10, 10}}));
  EXPECT_NEAR(gentle.g3_turn, deg(30) - deg(45), 1e-12);
  EXPECT_TRUE(gentle.strict_success);
  // A vertical lead-in has no heading: the junction turns by 0.
  const Evaluation vertical = model.evaluate(w, points({{10, 10, 0}, {10, 10, 5}}));
  EXPECT_EQ(vertical.g3_turn, plain.g3_turn);
  // The hot path adds the same turn.
  Evaluation hot;
  model.evaluate(w.data(), 4, hot);
  model.add_lead_in_turn(w.data(), 4, CostModel::lead_in_heading(points({{10, 0, 10}, {10, 5, 10}}), w.row(0)), hot);
  EXPECT_EQ(hot.g3_turn, sharp.g3_turn);
  EXPECT_EQ(hot.objective, sharp.objective);
  EXPECT_FALSE(hot.strict_success);
}

TEST(Cost, EmptyLeadInIsBitIdentical) {
  const CostModel model(paper(4));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(0, 100), z(0, 60);
  for (int trial = 0; trial < 50; ++trial) {
    Points w(35, 3);
    for (int i = 0; i < 35; ++i) w.row(i) << xy(rng), xy(rng), z(rng);
    expect_identical(model.evaluate(w, Points(0, 3)), model.evaluate(w));
  }
}

TEST(Cost, RejectsBadLeadIns) {
  const CostModel model(flat_world());
  const Points w = points({{10, 10, 10}, {20, 10, 10}});
  EXPECT_THROW(model.evaluate(w, points({{1, 2, std::nan("")}})), InvalidInput);
  EXPECT_THROW(model.evaluate(w, points({{1, 2, 3}, {5e3, 2, 3}})), InvalidInput);
  EXPECT_THROW(model.evaluate(w, Points::Constant(Limits::kMaxLeadIn + 1, 3, 5.0)), InvalidInput);
  try {
    model.evaluate(w, points({{1, 2, 3}, {5e3, 2, 3}}));
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("lead_in[1]"), std::string::npos) << e.what();
  }
}
