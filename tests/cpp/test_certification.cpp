// FCL's certification (hhpso/certification.hpp) against the analytic strict checks: the exact
// zone distance (hhpso/zone_clearance.hpp) and the terrain's vertical clearance.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/certification.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/error.hpp"
#include "hhpso/planner.hpp"
#include "hhpso/zone_clearance.hpp"

using namespace hhpso;
using hhpso_test::flat_world;
using hhpso_test::paper;

namespace {

/// A world of every zone kind: a rotated box, a cylinder, a convex polygon with a z range
/// and an L (non-convex: its convex pieces), over Perlin terrain.
Scenario mixed_world() {
  Scenario s = flat_world();
  s.terrain = Terrain::perlin(0, 0, 100, 100, 1.0, {{0.03, 12.0}, {0.1, 3.0}}, 7);
  s.bounds.z_max = 80;
  s.start = Vector3(5, 5, s.terrain.height(5, 5) + 10);
  s.goal = Vector3(95, 95, s.terrain.height(95, 95) + 10);
  s.no_fly_zones.push_back(NoFlyZone::box(30, 60, 14, 8, 0.6));
  s.no_fly_zones.push_back(NoFlyZone::cylinder(70, 30, 9));
  Eigen::MatrixX2d hexagon(6, 2);
  hexagon << 60, 60, 70, 58, 76, 66, 72, 76, 62, 76, 56, 68;
  s.no_fly_zones.push_back(NoFlyZone::polygon(hexagon, 5.0, 25.0));
  Eigen::MatrixX2d ell(6, 2);
  ell << 20, 15, 45, 15, 45, 22, 28, 22, 28, 40, 20, 40;
  for (NoFlyZone& z : NoFlyZone::polygon_pieces(ell)) s.no_fly_zones.push_back(z);
  s.validate();
  return s;
}

/// A random segment in the box [-5, 105]² × [-5, 45], its length up to `reach` a side.
std::pair<Vector3, Vector3> random_segment(std::mt19937_64& rng, double reach) {
  std::uniform_real_distribution<double> x(-5, 105), z(-5, 45), d(-reach, reach);
  const Vector3 a(x(rng), x(rng), z(rng));
  return {a, a + Vector3(d(rng), d(rng), d(rng) / 2)};
}

}  // namespace

TEST(ZoneClearance, PointDistanceIsTheProductDistance) {
  const NoFlyZone box = NoFlyZone::box(0, 0, 10, 4, 0.0, 0.0, 10.0);  // [-5, 5] × [-2, 2] × [0, 10]
  EXPECT_DOUBLE_EQ(zone_distance(box, Vector3(0, 0, 5)), 0.0);
  EXPECT_DOUBLE_EQ(zone_distance(box, Vector3(8, 0, 5)), 3.0);
  EXPECT_DOUBLE_EQ(zone_distance(box, Vector3(8, 6, 5)), 5.0);   // a corner: (3, 4)
  EXPECT_DOUBLE_EQ(zone_distance(box, Vector3(8, 0, 14)), 5.0);  // an edge: (3, 4) in xz
  const NoFlyZone cyl = NoFlyZone::cylinder(0, 0, 2, 0.0, 10.0);
  EXPECT_DOUBLE_EQ(zone_distance(cyl, Vector3(5, 0, -4)), 5.0);  // the rim: (3, 4)
}

TEST(ZoneClearance, SegmentDistanceMatchesDenseSampling) {
  const Scenario s = mixed_world();
  std::mt19937_64 rng(11);
  constexpr int kSamples = 5000;
  for (int k = 0; k < 100; ++k) {
    const auto [a, b] = random_segment(rng, 40);
    for (const NoFlyZone& z : s.no_fly_zones) {
      double sampled = INFINITY;
      for (int i = 0; i <= kSamples; ++i)
        sampled = std::min(sampled, zone_distance(z, a + (b - a) * (i / double(kSamples))));
      const double exact = zone_distance(z, a, b);
      EXPECT_LE(exact, sampled + kZoneDistanceTolerance);
      // The sampling is 1/kSamples of the segment off at most.
      EXPECT_GE(exact, sampled - (b - a).norm() / kSamples - kZoneDistanceTolerance);
    }
  }
}

// 100,000 random segments against convex and non-convex zones: FCL's distance agrees with the
// exact one to the stated tolerance, and so does the clearance verdict for a random radius.
TEST(Certification, FclAgreesWithTheExactZoneTestOnRandomSegments) {
  const Scenario s = mixed_world();
  const Certifier fcl(s);
  const std::vector<int> sources = zone_sources(s.no_fly_zones);
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> radius(0.0, 3.0);
  int touching = 0, near = 0, verdicts = 0;
  double worst = 0;
  for (int k = 0; k < 100000; ++k) {
    const auto [a, b] = random_segment(rng, k % 2 ? 8.0 : 30.0);
    double exact = INFINITY;
    for (const NoFlyZone& z : s.no_fly_zones) exact = std::min(exact, zone_distance(z, a, b));
    int zone = -1;
    const double measured = fcl.zone_distance(a, b, &zone);
    worst = std::max(worst, std::abs(measured - exact));
    ASSERT_NEAR(measured, exact, kCertificationTolerance) << "segment " << k;
    touching += exact == 0.0;
    const double r = radius(rng);
    const bool analytic = ZoneClearanceTest(s.no_fly_zones, r).segment_within(a.data(), b.data());
    if (std::abs(exact - r) <= kCertificationTolerance) continue;  // the stated tolerance
    near += exact < r + 3.0;
    ++verdicts;
    ASSERT_EQ(fcl.capsule_hits_zone(a, b, r), analytic) << "segment " << k << " r " << r << " d " << exact;
  }
  // The sample reaches every case: segments through zones, near them and far.
  EXPECT_GT(touching, 5000);
  EXPECT_GT(near, 5000);
  EXPECT_GT(verdicts, 99000);
  std::printf("largest |FCL - exact| zone distance: %.3g m\n", worst);
}

// 100,000 random segments against the terrain: a segment the vertical check finds above the
// ground does not touch FCL's mesh and one that dips below does; FCL's Euclidean distance
// lies between the vertical clearance shrunk by the steepest slope and the vertical clearance.
TEST(Certification, FclAgreesWithTheTerrainClearanceOnRandomSegments) {
  const Scenario s = mixed_world();
  const Certifier fcl(s);
  const Terrain& t = s.terrain;
  const double slope = std::hypot(t.max_rise_x(), t.max_rise_y()) / t.spacing();
  std::mt19937_64 rng(99);
  int above = 0, below = 0;
  for (int k = 0; k < 100000; ++k) {
    auto [a, b] = random_segment(rng, k % 2 ? 6.0 : 25.0);
    // Near the ground: the segment's ends a few metres above or below it.
    std::uniform_real_distribution<double> dz(-2.0, 8.0);
    a.z() = t.height(a.x(), a.y()) + dz(rng);
    b.z() = t.height(b.x(), b.y()) + dz(rng);
    const double vertical = t.min_clearance_along(a, b);
    const double euclid = fcl.terrain_distance(a, b);
    if (vertical > kCertificationTolerance) {
      ++above;
      ASSERT_GT(euclid, 0.0) << "segment " << k;  // clear of the mesh
      ASSERT_LE(euclid, vertical + kCertificationTolerance) << "segment " << k;
      ASSERT_GE(euclid, vertical / std::sqrt(1 + slope * slope) - kCertificationTolerance) << "segment " << k;
    } else if (vertical < -kCertificationTolerance) {
      ++below;
      ASSERT_EQ(euclid, 0.0) << "segment " << k;  // in contact
    }
  }
  EXPECT_GT(above, 20000);
  EXPECT_GT(below, 20000);
}

TEST(Certification, BeyondTheGridTheSkirtsAreTheClampedBorder) {
  Scenario s = mixed_world();
  const Certifier fcl(s);
  // West of the grid, over the world box's margin: the height is the border column's.
  const Vector3 a(-50, 40, s.terrain.height(0, 40) + 3), b(-60, 41, s.terrain.height(0, 41) + 3);
  EXPECT_NEAR(fcl.terrain_distance(a, b), s.terrain.min_clearance_along(a, b), 1.0);
  EXPECT_FALSE(fcl.capsule_hits_terrain(a, b, 0.5));
  EXPECT_TRUE(fcl.capsule_hits_terrain(a, b, 3.5));
  EXPECT_GT(fcl.terrain_triangles(), std::size_t{2 * 100 * 100});
}

TEST(Certification, ASegmentWhollyUnderTheGroundIsNotClear) {
  const Scenario s = mixed_world();
  const Certifier fcl(s);
  const Vector3 a(50, 50, s.terrain.min_height() - 3), b(52, 51, s.terrain.min_height() - 3);
  EXPECT_TRUE(fcl.capsule_hits_terrain(a, b, 0.0));
  EXPECT_EQ(fcl.terrain_distance(a, b), 0.0);
}

// The certification measures the terrain triangle by triangle and skips what a bound proves
// farther: its distances are FCL's own over the whole mesh (a BVH of every grid triangle),
// on 20,000 random segments near the ground.
TEST(Certification, TerrainDistancesAreFclsOverTheWholeMesh) {
  const Scenario s = mixed_world();
  const Terrain& t = s.terrain;
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  const auto node = [&](Eigen::Index k, Eigen::Index l) { return static_cast<std::size_t>(k * t.cols() + l); };
  for (Eigen::Index k = 0; k < t.rows(); ++k)
    for (Eigen::Index l = 0; l < t.cols(); ++l)
      vertices.emplace_back(t.x0() + static_cast<double>(l) * t.spacing(),
                            t.y0() + static_cast<double>(k) * t.spacing(), t.grid()(k, l));
  for (Eigen::Index k = 0; k + 1 < t.rows(); ++k)
    for (Eigen::Index l = 0; l + 1 < t.cols(); ++l) {
      triangles.emplace_back(node(k, l), node(k, l + 1), node(k + 1, l + 1));
      triangles.emplace_back(node(k, l), node(k + 1, l + 1), node(k + 1, l));
    }
  auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  mesh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  mesh->addSubModel(vertices, triangles);
  mesh->endModel();
  const fcl::CollisionObjectd surface(mesh);
  const Certifier fcl(s);
  std::mt19937_64 rng(5);
  // Inside the grid by more than any distance measured: the skirts are never the nearest.
  std::uniform_real_distribution<double> x(25, 75), dz(-1.0, 9.0), d(-12, 12);
  int compared = 0;
  for (int k = 0; k < 20000; ++k) {
    Vector3 a(x(rng), x(rng), 0), b = a + Vector3(d(rng), d(rng), 0);
    a.z() = t.height(a.x(), a.y()) + dz(rng);
    b.z() = t.height(b.x(), b.y()) + dz(rng);
    if (!(a.z() > t.height(a.x(), a.y()))) continue;  // a sheet is measured from above
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = (a + b) / 2;
    pose.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a).normalized()).toRotationMatrix();
    const fcl::CollisionObjectd probe(std::make_shared<fcl::Capsuled>(1e-9, (b - a).norm()), pose);
    fcl::DistanceRequestd request;
    request.distance_tolerance = 1e-9;
    fcl::DistanceResultd result;
    fcl::distance(&probe, &surface, request, result);
    const double whole = std::max(result.min_distance, 0.0) + (result.min_distance > 0 ? 1e-9 : 0.0);
    ASSERT_NEAR(fcl.terrain_distance(a, b), whole, 1e-6) << "segment " << k;
    ++compared;
  }
  EXPECT_GT(compared, 15000);
}

// A polyline's clearances are the least of its segments' (the certification skips segments
// that cannot be nearer), and it is certified exactly when every segment keeps the radius.
TEST(Certification, APolylinesClearancesAreTheLeastOfItsSegments) {
  Scenario s = mixed_world();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> x(0, 100), step(-8, 8), up(0.5, 20);
  for (const double r : {0.0, 1.0}) {
    s.limits.collision_radius = r;
    const Certifier fcl(s);
    int certified = 0;
    for (int k = 0; k < 300; ++k) {
      Points line(8, 3);
      for (Eigen::Index i = 0; i < line.rows(); ++i) {  // a random walk
        line(i, 0) = i ? std::clamp(line(i - 1, 0) + step(rng), 0.0, 100.0) : x(rng);
        line(i, 1) = i ? std::clamp(line(i - 1, 1) + step(rng), 0.0, 100.0) : x(rng);
        line(i, 2) = s.terrain.height(line(i, 0), line(i, 1)) + up(rng);
      }
      double zones = INFINITY, terrain = INFINITY;
      for (Eigen::Index i = 0; i + 1 < line.rows(); ++i) {
        const Vector3 a = line.row(i).transpose(), b = line.row(i + 1).transpose();
        zones = std::min(zones, fcl.zone_distance(a, b));
        terrain = std::min(terrain, fcl.terrain_distance(a, b));
      }
      const Certification c = fcl.certify(line);
      // With a radius, FCL measures the vehicle's capsule (and adds the radius): its GJK
      // strays from the segment's by up to ~1e-6 m.
      ASSERT_NEAR(c.zone_clearance, zones, r > 0 ? kCertificationTolerance : 1e-9) << k;
      ASSERT_NEAR(c.terrain_clearance, terrain, r > 0 ? kCertificationTolerance : 1e-9) << k;
      const double keep = std::max(r - kCertificationTolerance, 0.0);
      if (std::abs(std::min(zones, terrain) - keep) > kCertificationTolerance)
        ASSERT_EQ(c.certified, std::min(zones, terrain) > keep) << k;
      certified += c.certified;
    }
    EXPECT_GT(certified, 0) << r;
    EXPECT_LT(certified, 300) << r;
  }
}

TEST(Certification, NamesTheZoneByItsScenarioIndex) {
  const Scenario s = mixed_world();
  // Beside the L's upright arm (pieces 3.. of the list, zone 3 of the file).
  Points line(2, 3);
  line << 31, 30, 30, 31, 35, 30;
  const Certification c = certify(s, line);
  EXPECT_EQ(c.nearest_zone, 3);
  EXPECT_NEAR(c.zone_clearance, 3.0, kCertificationTolerance);
}

TEST(Certification, ARadiusMakesPlansKeepTheClearance) {
  for (const double r : {0.0, 1.5}) {
    Scenario s = paper(4);
    s.limits.collision_radius = r;
    PlannerOptions o;
    o.seed = 3;
    const Result plan = hhpso::plan(s, o);
    ASSERT_TRUE(plan.strict_success()) << "r " << r;
    EXPECT_TRUE(plan.certified()) << "r " << r;
    EXPECT_GE(plan.certification.zone_clearance, r - kCertificationTolerance);
    EXPECT_GE(plan.certification.terrain_clearance, r - kCertificationTolerance);
    EXPECT_GE(plan.evaluation.min_polyline_clearance, s.limits.h_safe + r);
    // What the exact check measures agrees.
    double exact = INFINITY;
    for (Eigen::Index i = 0; i + 1 < plan.waypoints.rows(); ++i)
      for (const NoFlyZone& z : s.no_fly_zones)
        exact =
            std::min(exact, zone_distance(z, plan.waypoints.row(i).transpose(), plan.waypoints.row(i + 1).transpose()));
    EXPECT_NEAR(plan.certification.zone_clearance, exact, kCertificationTolerance);
    EXPECT_GT(exact, r);
  }
}

TEST(Certification, APathThroughAZoneIsNotCertified) {
  const Scenario s = mixed_world();
  const Points line = hhpso_test::straight(Vector3(10, 60, 30), Vector3(50, 60, 30), 5);  // through the box
  const Certification c = certify(s, line);
  EXPECT_FALSE(c.certified);
  EXPECT_EQ(c.zone_clearance, 0.0);
  EXPECT_EQ(c.nearest_zone, 0);
  EXPECT_THROW(certify(s, hhpso_test::points({{1, 2, 3}})), InvalidInput);
}

TEST(Certification, ResultJsonCarriesIt) {
  Result r;
  r.waypoints = hhpso_test::points({{0, 0, 1}, {1, 1, 1}});
  r.control_points = r.waypoints;
  r.certification.certified = true;
  r.certification.zone_clearance = INFINITY;
  r.certification.terrain_clearance = 2.5;
  const Result back = Result::from_json(r.to_json());
  EXPECT_TRUE(back.certified());
  EXPECT_TRUE(std::isinf(back.certification.zone_clearance));
  EXPECT_EQ(back.certification.terrain_clearance, 2.5);
  EXPECT_EQ(back.certification.nearest_zone, -1);
}

TEST(CollisionRadius, IsReadCheckedAndWrittenBack) {
  Scenario s = flat_world();
  EXPECT_EQ(s.to_json().find("collision_radius"), std::string::npos);  // a point vehicle's file is unchanged
  s.limits.collision_radius = 0.25;
  const Scenario back = Scenario::from_json(s.to_json());
  EXPECT_EQ(back.limits.collision_radius, 0.25);
  EXPECT_EQ(back.limits.terrain_clearance(), s.limits.h_safe + 0.25);
  const std::string base = R"({"start": [5, 5, 10], "goal": [95, 95, 10], "vehicle": {"collision_radius": )";
  for (const char* bad : {"-1", "\"wide\"", "1e9"}) {
    try {
      Scenario::from_json(base + bad + "}}");
      FAIL() << bad;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("vehicle.collision_radius"), std::string::npos) << e.what();
    }
  }
  s.limits.collision_radius = NAN;
  EXPECT_THROW(s.validate(), InvalidInput);
}
