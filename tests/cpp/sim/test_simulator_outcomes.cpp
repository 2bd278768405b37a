// Where a flight ends: a zone's wall or inside a zone, the terrain mesh or below its surface,
// off the map, and the contact test near (and just beyond) the sphere's radius.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "flights.hpp"
#include "hhpso/error.hpp"
#include "hhpso/simulator.hpp"

namespace hhpso {
namespace {

TEST(Simulator, FlyingIntoAZoneWallEntersTheZone) {
  for (NoFlyZone zone : {NoFlyZone::box(50, 50, 10, 10, 0.3), NoFlyZone::cylinder(50, 50, 5),
                         NoFlyZone::polygon((Eigen::MatrixX2d(4, 2) << 45, 45, 55, 46, 54, 55, 44, 54).finished())}) {
    Scenario s = open_field();
    s.no_fly_zones = {zone};
    const VehicleProfile v = VehicleProfile::builtin("generic");
    const Trajectory tr(line(Vector3(10, 50, 20), Vector3(90, 50, 20)), v);
    Simulator sim(s, v);
    const FlightReport r = sim.fly(tr);
    ASSERT_EQ(r.outcome, FlightReport::Outcome::EnteredZone);
    EXPECT_EQ(r.event, "no-fly zone 0");
    EXPECT_GT(r.event_position.x(), 40.0);
    EXPECT_LT(r.event_position.x(), 46.0);
    EXPECT_NEAR(r.event_position.y(), 50.0, 0.5);
    EXPECT_LT(r.event_time, tr.duration());
    EXPECT_FALSE(r.reached_goal);
    EXPECT_NEAR(r.history.t[r.history.t.size() - 1], r.event_time, 1e-12);
  }
}

TEST(Simulator, FlyingIntoTheTerrainIsACrash) {
  Scenario s;
  Eigen::MatrixXd heights = Eigen::MatrixXd::Zero(11, 11);
  heights.col(6).setConstant(30.0);  // a ridge across x = 60
  s.terrain = Terrain::grid(0, 0, 10, heights);
  const VehicleProfile v = VehicleProfile::builtin("crazyflie");
  const Trajectory tr(line(Vector3(10, 50, 20), Vector3(90, 50, 20)), v);
  Simulator sim(s, v);
  const FlightReport r = sim.fly(tr);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Crashed);
  EXPECT_EQ(r.event, "terrain");
  EXPECT_GT(r.event_position.x(), v.scale * 50);  // on the ridge's slope, past x = 50
  EXPECT_LT(r.event_position.x(), v.scale * 60);
  // The sphere (0.7 scenario m) touches the 3:1 slope with its centre r·√10 above it.
  EXPECT_LT(r.min_clearance_scenario, 0.7 * std::sqrt(10.0) + 0.1);
}

Eigen::MatrixX2d quadrilateral() {  // convex about (50, 50), 20 m across
  return (Eigen::MatrixX2d(4, 2) << 40, 40, 60, 41, 59, 60, 41, 59).finished();
}

// A hook that moves the vehicle to `to` at t = 1 s, at rest: how a body ends up where ODE's
// hollow meshes do not see it (inside a prism, below the terrain mesh).
Simulator::StepHook teleport(const Vector3& to) {
  return [to](Simulator& s, double t) {
    if (std::abs(t - 1.0) < 1e-9) {
      BodyState b = s.state();
      b.position = to;
      b.velocity.setZero();
      s.set_state(b);
    }
  };
}

TEST(Simulator, BeingInsideAnyZoneEndsTheFlightEvenWhereNoWallIsTouched) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  for (NoFlyZone zone :
       {NoFlyZone::box(50, 50, 20, 20, 0.3), NoFlyZone::cylinder(50, 50, 10), NoFlyZone::polygon(quadrilateral())}) {
    Scenario s = open_field();
    s.no_fly_zones = {zone};
    Simulator sim(s, v);
    const Vector3 outside(20, 20, 20), inside(50, 50, 20);  // 10 m from every wall: no contact
    const FlightReport r = sim.fly([&](double) { return hold(outside); }, 3.0, outside, 0.0, outside, teleport(inside));
    ASSERT_EQ(r.outcome, FlightReport::Outcome::EnteredZone) << r.event;
    EXPECT_EQ(r.event, "no-fly zone 0");
    EXPECT_NEAR(r.event_time, 1.0, 1e-9);
    EXPECT_FALSE(r.reached_goal);
    // A flight that starts inside is refused before any step, naming the place.
    EXPECT_NE(refusal(sim, inside).find("entered_zone, no-fly zone 0"), std::string::npos) << refusal(sim, inside);
  }
}

TEST(Simulator, BelowTheTerrainSurfaceIsACrashWhereTheMeshIsNotTouched) {
  Scenario s;
  Eigen::MatrixXd heights = Eigen::MatrixXd::Constant(11, 11, 40.0);  // a plateau 40 m high
  s.terrain = Terrain::grid(0, 0, 10, heights);
  s.start = Vector3(5, 5, 50);
  s.goal = Vector3(95, 95, 50);
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(s, v);
  const Vector3 above(50, 50, 60), under(50, 50, 11);  // 29 m under the surface
  const FlightReport r = sim.fly([&](double) { return hold(above); }, 3.0, above, 0.0, above, teleport(under));
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Crashed) << r.event;
  EXPECT_EQ(r.event, "below the terrain surface");
  EXPECT_NEAR(r.event_time, 1.0, 1e-9);
  EXPECT_LT(r.min_clearance_scenario, 0.0);
  for (const Vector3& start : {under, Vector3(50, 50, 39.9)})  // under, or half in the ground
    EXPECT_NE(refusal(sim, start).find("crashed"), std::string::npos) << refusal(sim, start);
}

TEST(Simulator, LeavingTheMapEndsTheFlight) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(open_field(), v);
  // Along y = 50 out of the 100 m map: the flight ends 5 m (kMapMargin) past its edge.
  const Trajectory out(line(Vector3(80, 50, 20), Vector3(130, 50, 20)), v);
  const FlightReport r = sim.fly(out);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::LeftMap) << r.event;
  EXPECT_NEAR(r.event_position.x(), 100 + Simulator::kMapMargin * 100, 0.05);
  EXPECT_FALSE(r.reached_goal);
  // Above the ceiling too.
  const Trajectory up(line(Vector3(50, 50, 90), Vector3(50, 50, 120)), v);
  EXPECT_EQ(sim.fly(up).outcome, FlightReport::Outcome::LeftMap);
  // A flight 5 km off the map never starts, and leaves the vehicle where it was.
  const Trajectory far(line(Vector3(5000, 50, 20), Vector3(5050, 50, 20)), v);
  const Vector3 before = sim.state().position;
  EXPECT_THROW(sim.fly(far), InvalidInput);
  EXPECT_EQ(sim.state().position, before);
  // Along the map's edge, within the margin, is a flight like any other.
  const Trajectory edge(line(Vector3(10, 0, 20), Vector3(90, 0, 20)), v);
  EXPECT_EQ(sim.fly(edge).outcome, FlightReport::Outcome::Completed);
}

TEST(Simulator, TheContactTestFindsWhatTheSphereTouchesJustInsideItsRadius) {
  // The simulator asks ODE only where its sphere may touch something (near the ground under
  // its footprint, within a zone's box): a start just inside the radius from a ridge's crest
  // or a box's wall is a contact, just outside it is none.
  Scenario s = open_field();
  Eigen::MatrixXd heights = Eigen::MatrixXd::Zero(11, 11);
  heights(5, 5) = 30.0;  // a peak at (50, 50)
  s.terrain = Terrain::grid(0, 0, 10, heights);
  s.no_fly_zones = {NoFlyZone::box(20, 80, 10, 10, 0.0)};  // walls at x = 15, 25
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(s, v);
  const double r = v.body.collision_radius / v.scale;  // scenario metres
  const auto start_error = [&](const Vector3& at) {
    try {
      sim.check_start(v.scale * at);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("none");
  };
  EXPECT_NE(start_error(Vector3(50, 50, 30 + 0.98 * r)).find("crashed, terrain"), std::string::npos)
      << start_error(Vector3(50, 50, 30 + 0.98 * r));
  EXPECT_EQ(start_error(Vector3(50, 50, 30 + 1.02 * r)), "none");
  EXPECT_EQ(start_error(Vector3(50, 50, 30 + 3 * r)), "none");
  EXPECT_NE(start_error(Vector3(15 - 0.98 * r, 80, 20)).find("entered_zone, no-fly zone 0"), std::string::npos)
      << start_error(Vector3(15 - 0.98 * r, 80, 20));
  EXPECT_EQ(start_error(Vector3(15 - 1.02 * r, 80, 20)), "none");
  // A flight from just above the peak to beyond it: it touches nothing and completes.
  const Trajectory over(line(Vector3(50, 50, 30 + 3 * r), Vector3(50, 90, 30 + 3 * r)), v);
  EXPECT_EQ(sim.fly(over).outcome, FlightReport::Outcome::Completed);
}

}  // namespace
}  // namespace hhpso
