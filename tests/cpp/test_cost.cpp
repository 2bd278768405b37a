// Objectives and constraints (docs/model.md, eq. 7–20 and the success test) on paths
// computed by hand; the broad phase is test_cost_broad_phase.cpp's, the lead-in test_cost_lead_in.cpp's.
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
