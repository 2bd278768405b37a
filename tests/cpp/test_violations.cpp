// The violation list against the cost model: on random plans of every paper scenario (with
// and without a lead-in) it agrees with the evaluation's g1..g4, h1 and strict verdict; each
// kind comes from a path built to break it.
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
#include "hhpso/violations.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

std::vector<Violation> of_kind(const std::vector<Violation>& v, ViolationKind kind) {
  std::vector<Violation> out;
  for (const Violation& x : v)
    if (x.kind == kind) out.push_back(x);
  return out;
}

double largest(const std::vector<Violation>& v, ViolationKind kind) {
  double g = -std::numeric_limits<double>::infinity();
  for (const Violation& x : of_kind(v, kind)) g = std::max(g, x.value);
  return g;
}

// The list says what the evaluation says: each g's largest term is g to the bit (and no
// violation of a kind whose g holds), h1 counts the zone waypoints, the first zone segment is
// the strict check's, the lowest segment clearance its polyline clearance, and the list is
// empty exactly for a strict plan.
void expect_agrees(const CostModel& model, const Points& w, const Points& lead_in) {
  const Evaluation e = model.evaluate(w, lead_in);
  const ConstraintTerms t = constraint_terms(model, w, lead_in);
  const std::vector<Violation> v = violations(t);
  const std::pair<ViolationKind, double> gs[4] = {{ViolationKind::Climb, e.g1_climb},
                                                  {ViolationKind::Glide, e.g2_glide},
                                                  {ViolationKind::Turn, e.g3_turn},
                                                  {ViolationKind::Altitude, e.g4_altitude}};
  for (const auto& [kind, g] : gs) {
    if (g > 0) EXPECT_EQ(largest(v, kind), g) << violation_kind_name(kind);
    else EXPECT_TRUE(of_kind(v, kind).empty()) << violation_kind_name(kind);
  }
  EXPECT_EQ(t.climb.maxCoeff(), e.g1_climb);
  EXPECT_EQ(t.glide.maxCoeff(), e.g2_glide);
  EXPECT_EQ(static_cast<int>(of_kind(v, ViolationKind::ZoneWaypoint).size()), e.h1_nfz);
  const auto cuts = of_kind(v, ViolationKind::ZoneSegment);
  EXPECT_EQ(cuts.empty() ? -1 : cuts.front().index, e.first_segment_in_nfz);
  EXPECT_EQ(t.segment_clearance.minCoeff(), e.min_polyline_clearance);
  EXPECT_EQ(v.empty(), e.strict_success);
  for (const Violation& x : v) EXPECT_GT(x.value, 0.0) << violation_kind_name(x.kind);
}

Points random_path(const Scenario& s, int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(s.bounds.x_min, s.bounds.x_max), uy(s.bounds.y_min, s.bounds.y_max);
  std::uniform_real_distribution<double> uz(0.0, 40.0);
  Points w(n, 3);
  w.row(0) = s.start.transpose();
  w.row(n - 1) = s.goal.transpose();
  for (int i = 1; i + 1 < n; ++i) w.row(i) << ux(rng), uy(rng), uz(rng);
  return w;
}

}  // namespace

TEST(Violations, AgreeWithTheEvaluationOnRandomPlans) {
  std::mt19937_64 rng(7);
  for (int k = 1; k <= 4; ++k) {
    const Scenario& s = paper(k);
    const CostModel model(s);
    // Random decision vectors through the problem's spline (the plans an optimizer sees),
    // and jagged random polylines.
    const Problem problem(s);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 60; ++trial) {
      Eigen::VectorXd xi(problem.dimension());
      for (int j = 0; j < xi.size(); ++j)
        xi[j] = problem.lower()[j] + u(rng) * (problem.upper()[j] - problem.lower()[j]);
      const Points w = problem.waypoints(xi);
      expect_agrees(model, w, Points(0, 3));
      EXPECT_EQ(violations(model, w).empty(), problem.evaluate(xi).strict_success);
      expect_agrees(model, random_path(s, 2 + trial % 12, rng), Points(0, 3));
      const Points lead_in = points({{s.start.x() - 3.0 + trial % 5, s.start.y() - 1.0, s.start.z()}});
      expect_agrees(model, w, lead_in);
    }
    // A straight path (strict on scenario 1's flat world, not through zones elsewhere).
    expect_agrees(model, straight(s.start, s.goal, 35), Points(0, 3));
  }
}

TEST(Violations, EachKindFromAPathBuiltToBreakIt) {
  Scenario s = flat_world();
  s.no_fly_zones.push_back(NoFlyZone::box(50, 50, 20, 20, 0.0));  // [40, 60]²
  const CostModel model(s);
  auto kinds = [&](const Points& w, const Points& lead_in = Points(0, 3)) {
    expect_agrees(model, w, lead_in);
    std::vector<ViolationKind> out;
    for (const Violation& v : violations(model, w, lead_in)) out.push_back(v.kind);
    return out;
  };
  using K = ViolationKind;
  // Climb: segment 1 rises 10 m over 10 m (slope 1 > α ≈ 0.42); then it glides down.
  auto v = violations(model, points({{5, 5, 10}, {10, 5, 10}, {20, 5, 20}, {90, 60, 10}, {95, 95, 10}}));
  ASSERT_FALSE(of_kind(v, K::Climb).empty());
  const Violation climb = of_kind(v, K::Climb).front();
  EXPECT_EQ(climb.index, 1);
  EXPECT_NEAR(climb.measured, 1.0, 1e-12);
  EXPECT_NEAR(climb.limit, s.limits.max_climb(10.0), 1e-15);
  EXPECT_NEAR(climb.value, 1.0 - s.limits.max_climb(10.0), 1e-12);
  // Glide: segment 1 drops 10 m over 10 m.
  v = violations(model, points({{5, 5, 20}, {10, 5, 20}, {20, 5, 10}, {90, 60, 10}, {95, 95, 10}}));
  ASSERT_EQ(of_kind(v, K::Glide).size(), 1u);
  EXPECT_EQ(of_kind(v, K::Glide).front().index, 1);
  EXPECT_NEAR(of_kind(v, K::Glide).front().measured, -1.0, 1e-12);
  // Turn: a right angle at waypoint 2.
  v = violations(model, points({{5, 5, 10}, {20, 5, 10}, {30, 5, 10}, {30, 30, 10}, {95, 95, 10}}));
  ASSERT_FALSE(of_kind(v, K::Turn).empty());
  EXPECT_EQ(of_kind(v, K::Turn).front().index, 2);
  EXPECT_NEAR(of_kind(v, K::Turn).front().measured, kPi / 2, 1e-12);
  // Turn at the start after a lead-in flown the other way.
  EXPECT_EQ(kinds(straight(Vector3(5, 5, 10), Vector3(35, 5, 10), 5), points({{15, 5, 10}})), std::vector<K>{K::Turn});
  EXPECT_EQ(violations(model, straight(Vector3(5, 5, 10), Vector3(35, 5, 10), 5), points({{15, 5, 10}})).front().index,
            0);
  // Altitude: waypoint 2 at 3 m over flat ground (H_safe 5 m), gently reached; the segments
  // to it come below H_safe too (the strict check).
  v = violations(model, points({{5, 5, 10}, {25, 5, 6}, {45, 5, 3}, {65, 5, 6}, {85, 5, 10}}));
  ASSERT_EQ(of_kind(v, K::Altitude).size(), 1u);
  EXPECT_EQ(of_kind(v, K::Altitude).front().index, 2);
  EXPECT_NEAR(of_kind(v, K::Altitude).front().value, 2.0, 1e-12);
  EXPECT_EQ(of_kind(v, K::TerrainSegment).size(), 2u);
  // A zone waypoint, and the segments into and out of it touching the zone.
  v = violations(model, points({{5, 5, 10}, {30, 30, 10}, {50, 50, 10}, {70, 70, 10}, {95, 95, 10}}));
  ASSERT_EQ(of_kind(v, K::ZoneWaypoint).size(), 1u);
  EXPECT_EQ(of_kind(v, K::ZoneWaypoint).front().index, 2);
  EXPECT_EQ(of_kind(v, K::ZoneWaypoint).front().zone, 0);
  ASSERT_EQ(of_kind(v, K::ZoneSegment).size(), 2u);
  EXPECT_EQ(of_kind(v, K::ZoneSegment)[0].index, 1);
  EXPECT_EQ(of_kind(v, K::ZoneSegment)[1].index, 2);
  // A zone cut between waypoints (the corner of the box), nothing else.
  EXPECT_EQ(kinds(points({{5, 5, 10}, {30, 20, 10}, {55, 36, 10}, {64, 45, 10}, {95, 95, 10}})),
            std::vector<K>{K::ZoneSegment});
  // Terrain between waypoints: an 8 m spike under a level 10 m path.
  Scenario spike = flat_world();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(101, 101);
  h(50, 50) = 8.0;
  spike.terrain = Terrain::grid(0, 0, 1, h);
  const CostModel spiky(spike);
  v = violations(spiky, straight(spike.start, spike.goal, 34));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v.front().kind, K::TerrainSegment);
  EXPECT_NEAR(v.front().measured, 2.0, 1e-9);
  expect_agrees(spiky, straight(spike.start, spike.goal, 34), Points(0, 3));
  // A path of two waypoints: g4 falls back to its ends.
  Scenario low = flat_world();
  low.start.z() = 3.0;
  const CostModel low_model(low);
  v = violations(low_model, straight(low.start, low.goal, 2));
  ASSERT_EQ(of_kind(v, K::Altitude).size(), 1u);
  EXPECT_EQ(of_kind(v, K::Altitude).front().index, 0);
  expect_agrees(low_model, straight(low.start, low.goal, 2), Points(0, 3));
}

TEST(Violations, WorstIsTheLargestTermOfTheConstraintValue) {
  Scenario s = flat_world();
  s.no_fly_zones.push_back(NoFlyZone::box(50, 50, 20, 20, 0.0));
  const CostModel model(s);
  // A right angle (g3 ≈ 0.785, term 0.62) and a waypoint in the zone (h1 = 1, term 1).
  auto v = violations(model, points({{5, 5, 10}, {30, 5, 10}, {50, 50, 10}, {70, 70, 10}, {95, 95, 10}}));
  int w = worst_violation(v);
  ASSERT_GE(w, 0);
  EXPECT_EQ(v[w].kind, ViolationKind::ZoneWaypoint);
  // Only the strict checks fail: the zone segment is the worst.
  v = violations(model, points({{5, 5, 10}, {30, 20, 10}, {55, 36, 10}, {64, 45, 10}, {95, 95, 10}}));
  w = worst_violation(v);
  ASSERT_GE(w, 0);
  EXPECT_EQ(v[w].kind, ViolationKind::ZoneSegment);
  EXPECT_EQ(worst_violation({}), -1);
}

TEST(Violations, TheWorldItself) {
  Scenario s = flat_world();
  EXPECT_TRUE(world_violations(CostModel(s)).empty());
  s.start.z() = 3.2;
  auto v = world_violations(CostModel(s));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::StartClearance);
  EXPECT_NEAR(v[0].measured, 3.2, 1e-12);
  EXPECT_NEAR(v[0].value, 1.8, 1e-12);
  // The goal 60 m above a start 127 m away: the climb needs 60 / α m.
  Scenario climb = flat_world();
  const double d = 127.0 / std::sqrt(2.0);
  climb.start = Vector3(10, 10, 10);
  climb.goal = Vector3(10 + d, 10 + d, 70);
  v = world_violations(CostModel(climb));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::ClimbDistance);
  const double alpha = std::min(climb.limits.max_climb(10.0), climb.limits.max_climb(70.0));
  EXPECT_NEAR(v[0].limit, 60.0 / alpha, 1e-9);
  EXPECT_NEAR(v[0].measured, 127.0, 1e-9);
  std::swap(climb.start, climb.goal);
  v = world_violations(CostModel(climb));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].kind, ViolationKind::GlideDistance);
}

// A vehicle of radius r cannot start or end within r of a zone: the world says so, naming the
// zone by its index in the file (a non-convex one once, at its nearest piece) and the distance.
TEST(Violations, AnEndWithinTheCollisionRadiusOfAZone) {
  Scenario s = flat_world();
  s.no_fly_zones.push_back(NoFlyZone::cylinder(10, 5, 3));  // 2 m from the start
  Eigen::MatrixX2d ell(6, 2);  // an L whose corner (94, 94) is sqrt(2) m from the goal: two pieces
  ell << 80, 80, 94, 80, 94, 94, 89, 94, 89, 85, 80, 85;
  for (NoFlyZone& z : NoFlyZone::polygon_pieces(ell)) s.no_fly_zones.push_back(z);
  ASSERT_GT(s.no_fly_zones.size(), 2u);
  s.limits.collision_radius = 0.5;
  EXPECT_TRUE(world_violations(CostModel(s)).empty());
  s.limits.collision_radius = 2.5;
  auto v = world_violations(CostModel(s));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].kind, ViolationKind::StartZoneClearance);
  EXPECT_EQ(v[0].zone, 0);
  EXPECT_NEAR(v[0].measured, 2.0, 1e-9);
  EXPECT_NEAR(v[0].value, 0.5, 1e-9);
  EXPECT_EQ(v[0].limit, 2.5);
  EXPECT_EQ(v[1].kind, ViolationKind::GoalZoneClearance);
  EXPECT_EQ(v[1].zone, 1);
  EXPECT_NEAR(v[1].measured, std::sqrt(2.0), 1e-9);
  EXPECT_EQ(violation_kind_name(v[1].kind), "goal_zone_clearance");
  // Every path's first segment fails the strict zone check there.
  const CostModel model(s);
  const Evaluation e = model.evaluate(straight(s.start, s.goal, 20));
  EXPECT_FALSE(e.strict_success);
}

TEST(Violations, BadWaypointsAreRefused) {
  const CostModel model(flat_world());
  EXPECT_THROW(constraint_terms(model, Points(1, 3)), InvalidInput);
  Points w = straight(Vector3(5, 5, 10), Vector3(95, 95, 10), 5);
  w(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(violations(model, w), InvalidInput);
}
