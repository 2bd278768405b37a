// RouteSeed: routes through gaps in ground-to-sky walls and lengthened routes for steep
// descents, fitted to control points; silent on the paper's scenarios; deterministic.
#include <cmath>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/auto_size.hpp"
#include "hhpso/optimizers/pso.hpp"
#include "hhpso/planner.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/route_seed.hpp"
#include "hhpso/search.hpp"

using namespace hhpso;
using hhpso_test::flat_world;
using hhpso_test::paper;

namespace {

/// Gap k of gap_world(): the wall's x and the gap's y range.
struct Gap {
  double x, y0, y1;
};
constexpr Gap kGaps[] = {{70, 150, 157}, {130, 43, 50}};

/// A flat 200 m world, start and goal across it, two ground-to-sky walls across the whole
/// map (x = 70 and x = 130), each with a 7 m gap far off the straight line y = 100, on
/// opposite sides of it.
Scenario gap_world() {
  Scenario s = flat_world();
  s.bounds = MapBounds{0, 200, 0, 200, 100};
  s.terrain = Terrain::flat(0, 0, 200, 200);
  s.start = Vector3(15, 100, 10);
  s.goal = Vector3(185, 100, 10);
  s.no_fly_zones.clear();
  for (const Gap& g : kGaps) {
    s.no_fly_zones.push_back(NoFlyZone::box(g.x, g.y0 / 2, 3, g.y0, 0));
    s.no_fly_zones.push_back(NoFlyZone::box(g.x, (g.y1 + 200) / 2, 3, 200 - g.y1, 0));
  }
  return s;
}

/// A flat 300 m world: the goal 80 m below the start only 100 m away (twice the glide limit).
Scenario descent_world() {
  Scenario s = flat_world();
  s.bounds = MapBounds{0, 300, 0, 300, 150};
  s.terrain = Terrain::flat(0, 0, 300, 300);
  s.start = Vector3(100, 150, 100);
  s.goal = Vector3(200, 150, 20);
  return s;
}

/// True if the horizontal segment a→b, sampled every 5 cm, stays out of every zone's footprint.
bool misses_zones(const Scenario& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const int n = std::max(2, static_cast<int>((b - a).head<2>().norm() / 0.05));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector3d p = a + (b - a) * (double(i) / n);
    for (const NoFlyZone& z : s.no_fly_zones)
      if (z.contains_xy(p.x(), p.y())) return false;
  }
  return true;
}

}  // namespace

TEST(RouteSeed, SilentOnThePaperScenarios) {
  for (int k = 1; k <= 4; ++k) {
    const RouteSeed r(paper(k));
    EXPECT_EQ(r.need(), RouteSeed::Need::None) << "scenario " << k;
    EXPECT_TRUE(r.routes().empty());
    EXPECT_EQ(r.control_points(4), 4);
  }
}

TEST(RouteSeed, BlockedRouteGoesThroughTheGapAndAvoidsTheZones) {
  const Scenario s = gap_world();
  const RouteSeed r(s);
  ASSERT_EQ(r.need(), RouteSeed::Need::Blocked);
  ASSERT_EQ(r.routes().size(), 1u);
  const Points& route = r.routes()[0];
  EXPECT_TRUE(route.row(0).isApprox(s.start.transpose()));
  EXPECT_TRUE(route.row(route.rows() - 1).isApprox(s.goal.transpose()));
  for (Eigen::Index i = 0; i + 1 < route.rows(); ++i)
    EXPECT_TRUE(misses_zones(s, route.row(i).transpose(), route.row(i + 1).transpose())) << "segment " << i;
  for (const Gap& g : kGaps) {
    bool through = false;
    for (Eigen::Index i = 0; i < route.rows(); ++i)
      through |= std::abs(route(i, 0) - g.x) < 2 && route(i, 1) > g.y0 && route(i, 1) < g.y1;
    EXPECT_TRUE(through) << "gap at x = " << g.x;
  }
  EXPECT_GT(r.detour(), 40.0);  // the gaps are 50 m off the line
  EXPECT_GE(r.bends(), 2);
}

TEST(RouteSeed, IsDeterministic) {
  const RouteSeed a(gap_world()), b(gap_world());
  ASSERT_EQ(a.routes().size(), b.routes().size());
  for (std::size_t k = 0; k < a.routes().size(); ++k)
    EXPECT_TRUE((a.routes()[k].array() == b.routes()[k].array()).all());
  const Problem p(gap_world());
  EXPECT_TRUE((a.fit(p).array() == b.fit(p).array()).all());
}

TEST(RouteSeed, FitFollowsTheRouteInsideTheBounds) {
  const Scenario s = gap_world();
  const RouteSeed r(s);
  const Problem p(s, ProblemOptions{35, 6});
  const auto fit = r.fit(p);
  ASSERT_EQ(fit.rows(), 1);
  ASSERT_EQ(fit.cols(), p.dimension());
  for (int d = 0; d < p.dimension(); ++d) {
    EXPECT_GE(fit(0, d), p.lower()[d]);
    EXPECT_LE(fit(0, d), p.upper()[d]);
  }
  // The fitted path bends towards each gap: its waypoints near a wall are near the gap.
  const Points w = p.waypoints(fit.row(0).transpose());
  for (const Gap& g : kGaps) {
    double best = 1e9;
    for (Eigen::Index i = 0; i < w.rows(); ++i)
      if (std::abs(w(i, 0) - g.x) < 10) best = std::min(best, std::abs(w(i, 1) - 0.5 * (g.y0 + g.y1)));
    EXPECT_LT(best, 15.0) << "gap at x = " << g.x;
  }
}

TEST(RouteSeed, SlopeRoutesAreLongEnoughOnceFitted) {
  const Scenario s = descent_world();
  const RouteSeed r(s);
  ASSERT_EQ(r.need(), RouteSeed::Need::Slope);
  ASSERT_EQ(r.routes().size(), 8u);
  const Problem p(s);
  const auto fit = r.fit(p);
  const double needed = AutoSize::scale(s).required_horizontal;
  ASSERT_GT(needed, 100.0);
  for (Eigen::Index k = 0; k < fit.rows(); ++k) {
    const Points w = p.waypoints(fit.row(k).transpose());
    double horizontal = 0;
    for (Eigen::Index i = 1; i < w.rows(); ++i) horizontal += (w.row(i) - w.row(i - 1)).head<2>().norm();
    EXPECT_GE(horizontal, needed / RouteSeed::kSlopeUses[0] - 1.0) << "route " << k;
    // One route bulges left of S→T (+y here), the other right.
    double side = 0;
    for (Eigen::Index i = 0; i < w.rows(); ++i) side += w(i, 1) - 150;
    EXPECT_GT(std::abs(side), 100.0);
  }
  EXPECT_LT((p.waypoints(fit.row(0).transpose()).col(1).array() - 150).sum() *
                (p.waypoints(fit.row(1).transpose()).col(1).array() - 150).sum(),
            0.0);
}

TEST(RouteSeed, WhereNoBulgeFitsTheRoutesLoop) {
  // Scenario 4's frame with the goal 67 m below the start: the glide limit needs about 206 m
  // of horizontal path over 127 m, more than any bulge inside the 100 m map gives.
  Scenario s = flat_world();
  s.bounds = MapBounds{0, 100, 0, 100, 100};
  s.terrain = Terrain::flat(0, 0, 100, 100);
  s.start = Vector3(5, 5, 80);
  s.goal = Vector3(95, 95, 13);
  const RouteSeed r(s);
  ASSERT_EQ(r.need(), RouteSeed::Need::Slope);
  ASSERT_GE(r.turns(), 1);
  EXPECT_EQ(r.control_points(4), RouteSeed::kControlBase + RouteSeed::kControlPerTurn * r.turns());
  EXPECT_GT(r.waypoints(35), 35);
  ProblemOptions po;
  po.control_points = r.control_points(4);
  po.waypoints = r.waypoints(35);
  const Problem p(s, po);
  const auto fit = r.fit(p);
  ASSERT_GT(fit.rows(), 0);
  const double needed = AutoSize::scale(s).required_horizontal;
  for (Eigen::Index k = 0; k < fit.rows(); ++k) {
    const Points w = p.waypoints(fit.row(k).transpose());
    double horizontal = 0;
    for (Eigen::Index i = 1; i < w.rows(); ++i) horizontal += (w.row(i) - w.row(i - 1)).head<2>().norm();
    EXPECT_GE(horizontal, needed / RouteSeed::kSlopeUses[0] - 1.0) << "route " << k;
    EXPECT_GE(w.col(0).minCoeff(), 0.0);
    EXPECT_LE(w.col(0).maxCoeff(), 100.0);
    EXPECT_GE(w.col(1).minCoeff(), 0.0);
    EXPECT_LE(w.col(1).maxCoeff(), 100.0);
  }
  // The planner makes it strict at the defaults.
  PlannerOptions o;
  const Result plan_result = plan(s, o);
  EXPECT_TRUE(plan_result.strict_success());
}

TEST(RouteSeed, SeedsEnterTheInitialSwarm) {
  const Scenario s = gap_world();
  const RouteSeed r(s);
  PlannerOptions o;
  const Problem p(s);
  const auto fit = r.fit(p);
  Search search(p, p, o);
  search.reset(7);
  Pso pso(p, o.pso, o.context(&fit));
  pso.initialize(search, 0.1);
  EXPECT_TRUE((pso.swarm().x.row(0).array() == fit.row(0).array()).all());
  // The other routed particles are jittered copies near it; the rest are heuristic draws.
  EXPECT_LT((pso.swarm().x.row(5) - fit.row(0)).cwiseAbs().maxCoeff(), 5.0);
  EXPECT_GT((pso.swarm().x.row(5) - fit.row(0)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(RouteSeed, MakesTheGapWorldStrictAndIgnoresTheThreadCount) {
  PlannerOptions o;
  const Result plain = [&] {
    PlannerOptions off = o;
    off.pso.route_seed = false;
    return plan(gap_world(), off);
  }();
  const Result seeded = plan(gap_world(), o);
  EXPECT_TRUE(seeded.strict_success());
  EXPECT_FALSE(plain.strict_success());  // the heuristic alone does not find the gap
  o.restarts = 2;
  o.threads = 1;
  const Result one = plan(gap_world(), o);
  o.threads = 2;
  const Result two = plan(gap_world(), o);
  EXPECT_EQ(one.fitness(), two.fitness());
  EXPECT_TRUE((one.waypoints.array() == two.waypoints.array()).all());
}

TEST(RouteSeed, ClimbsAreLeftToTheHeuristic) {
  Scenario s = descent_world();
  std::swap(s.start, s.goal);
  EXPECT_EQ(RouteSeed(s).need(), RouteSeed::Need::None);
}

TEST(RouteSeed, PaperConfigurationHasItOff) {
  EXPECT_FALSE(PlannerOptions::paper().pso.route_seed);
  EXPECT_TRUE(PlannerOptions{}.pso.route_seed);
}
