// AutoSize: the waypoint count follows the world (path length, narrowest zone, terrain
// features), the paper's scenarios keep the paper's 35, and plan() uses it unless told not.
#include <cmath>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/auto_size.hpp"
#include "hhpso/error.hpp"
#include "hhpso/planner.hpp"
#include "hhpso/planner_options.hpp"

using namespace hhpso;
using hhpso_test::flat_world;
using hhpso_test::paper;

namespace {

/// A flat square world of side `side` with start and goal near opposite corners and a row
/// of 4 m boxes across the middle, away from the straight line.
Scenario world_of_side(double side) {
  Scenario s = flat_world();
  s.bounds = MapBounds{0, side, 0, side, 100};
  s.terrain = Terrain::flat(0, 0, side, side);
  s.start = Vector3(0.05 * side, 0.05 * side, 10);
  s.goal = Vector3(0.95 * side, 0.95 * side, 10);
  s.no_fly_zones = {NoFlyZone::box(0.3 * side, 0.7 * side, 4.0, 4.0, 0.0),
                    NoFlyZone::cylinder(0.7 * side, 0.3 * side, 2.5)};
  return s;
}

}  // namespace

TEST(AutoSize, PaperScenariosKeepThePapers35) {
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(AutoSize::sized(paper(k), ProblemOptions{}).waypoints, 35) << "scenario " << k;
    EXPECT_EQ(PlannerOptions{}.sized_problem(paper(k)).waypoints, 35) << "scenario " << k;
  }
}

TEST(AutoSize, LargerMapsGetMoreWaypoints) {
  const int small = AutoSize::sized(world_of_side(100), ProblemOptions{}).waypoints;
  const int medium = AutoSize::sized(world_of_side(600), ProblemOptions{}).waypoints;
  const int large = AutoSize::sized(world_of_side(2000), ProblemOptions{}).waypoints;
  EXPECT_EQ(small, 35);
  EXPECT_GT(medium, small);
  EXPECT_GT(large, medium);
  EXPECT_LE(large, AutoSize::kMaxWaypoints);
  // No segment of the straight path longer than the zone rule allows (below the cap).
  const AutoSize::Scale s = AutoSize::scale(world_of_side(600));
  EXPECT_DOUBLE_EQ(s.zone_width, 4.0);
  EXPECT_LE(s.path_length / (medium - 1), AutoSize::kZoneFraction * s.zone_width + 1e-9);
}

TEST(AutoSize, ScaleReadsZonesTerrainAndClimb) {
  Scenario s = world_of_side(100);
  EXPECT_TRUE(std::isinf(AutoSize::scale(s).terrain_feature));  // flat ground
  const Eigen::MatrixX2d triangle = (Eigen::MatrixX2d(3, 2) << 20, 20, 23, 20, 20, 30).finished();
  s.no_fly_zones.push_back(NoFlyZone::polygon(triangle));
  EXPECT_NEAR(AutoSize::scale(s).zone_width, 3.0 * 10.0 / std::hypot(3.0, 10.0), 1e-9);
  // A goal 60 m above a start 127 m away: the climb limit needs a longer horizontal path.
  const double d = 127.0 / std::sqrt(2.0);
  s.start = Vector3(10, 10, 10);
  s.goal = Vector3(10 + d, 10 + d, 70);
  const AutoSize::Scale climb = AutoSize::scale(s);
  EXPECT_NEAR(climb.straight_horizontal, 127.0, 1e-9);
  const double alpha = std::min(s.limits.max_climb(10), s.limits.max_climb(70));
  EXPECT_NEAR(climb.required_horizontal, 60.0 / alpha, 1e-9);
  EXPECT_GT(climb.path_length, climb.required_horizontal);
  // Perlin hills: a finite feature size, smaller for a finer layer.
  Scenario hills = flat_world();
  hills.terrain = Terrain::perlin(0, 0, 100, 100, 1.0, {{0.02, 10.0}}, 3);
  Scenario fine = flat_world();
  fine.terrain = Terrain::perlin(0, 0, 100, 100, 1.0, {{0.1, 10.0}}, 3);
  EXPECT_LT(AutoSize::scale(fine).terrain_feature, AutoSize::scale(hills).terrain_feature);
}

TEST(AutoSize, NeverBelowTheFloorAndNoZonesNeedNothing) {
  AutoSize::Scale none;
  none.path_length = 5000;
  EXPECT_EQ(AutoSize::waypoints(none, 35), 35);  // no zones, flat: nothing to follow
  AutoSize::Scale narrow = none;
  narrow.zone_width = 1.0;
  EXPECT_EQ(AutoSize::waypoints(narrow, 35), AutoSize::kMaxWaypoints);
  EXPECT_EQ(AutoSize::waypoints(narrow, 500), 500);  // a larger floor is kept
}

TEST(AutoSize, PlanUsesItUnlessSwitchedOff) {
  const Scenario s = world_of_side(600);
  PlannerOptions o;
  o.iterations = 2;
  o.particles = 6;
  const int auto_n = o.sized_problem(s).waypoints;
  ASSERT_GT(auto_n, 35);
  EXPECT_EQ(plan(s, o).waypoints.rows(), auto_n);
  o.auto_size = false;
  o.problem.waypoints = 20;
  EXPECT_EQ(o.sized_problem(s).waypoints, 20);
  EXPECT_EQ(plan(s, o).waypoints.rows(), 20);
  EXPECT_FALSE(PlannerOptions::paper().auto_size);
}

TEST(AutoSize, UntilStrictNeedsABudget) {
  PlannerOptions o;
  o.until_strict = true;
  EXPECT_THROW(o.validate(), InvalidInput);
  try {
    o.validate();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("time_budget_ms"), std::string::npos);
  }
  o.time_budget_ms = 50;
  EXPECT_NO_THROW(o.validate());
}

TEST(AutoSize, UntilStrictFindsAStrictPlanAndSumsItsRuns) {
  PlannerOptions o;
  o.until_strict = true;
  o.time_budget_ms = 100;
  o.seed = 3;
  const Result r = plan(paper(2), o);
  EXPECT_TRUE(r.strict_success());
  EXPECT_GT(r.evaluations, 0);
}
