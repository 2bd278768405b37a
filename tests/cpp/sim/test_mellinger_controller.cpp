// The Crazyflie firmware's Mellinger controller flying real ODE steps: hover within
// millimetres for 10 s, a straight line within the tracking targets, integral action
// against a steady wind, and the state it keeps (reset between flights).
#include "hhpso/mellinger_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/simulator.hpp"

namespace hhpso {
namespace {

Scenario open_field() {
  Scenario s;
  s.terrain = Terrain::flat(0, 0, 100, 100, 10);
  return s;
}

TrajectorySample hold(const Vector3& p) {
  TrajectorySample s;
  s.position = p;
  return s;
}

SimOptions mellinger() {
  SimOptions o;
  o.controller = "mellinger";
  return o;
}

class EachVehicle : public ::testing::TestWithParam<const char*> {};

TEST_P(EachVehicle, HoverHoldsPositionWithinAMillimetreFor10s) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  Simulator sim(open_field(), v, mellinger());
  EXPECT_EQ(sim.controller_type(), "mellinger");
  const Vector3 p(2.0, 3.0, 1.5);
  const FlightReport r = sim.fly([&](double) { return hold(p); }, 10.0, p, 0.0, p);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  EXPECT_EQ(r.controller, "mellinger");
  EXPECT_EQ(r.steps, 11000);
  EXPECT_LT(r.max_tracking_error, 1e-3);
  EXPECT_LT(r.final_distance, 1e-3);
  EXPECT_EQ(r.saturation_time, 0.0);
}

TEST_P(EachVehicle, StraightLineTrackedWithinTheTargets) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  Points line(6, 3);
  for (int i = 0; i < 6; ++i) line.row(i) << 10 + 16.0 * i, 50, 20;
  const Trajectory tr(line, v);
  Simulator sim(open_field(), v, mellinger());
  const FlightReport r = sim.fly(tr);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  // The targets: generic RMS 0.3 m, max 1 m; crazyflie at 1:10 RMS 3 cm, max 10 cm.
  EXPECT_LE(r.rms_tracking_error, v.scale * 0.3);
  EXPECT_LE(r.max_tracking_error, v.scale * 1.0);
  EXPECT_GT(r.max_tracking_error, 0.0);
  EXPECT_TRUE(r.reached_goal) << r.final_distance;
}

TEST_P(EachVehicle, IntegralActionRemovesTheSteadyWindOffset) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  SimOptions o = mellinger();
  o.wind = Vector3(2.0, -1.0, 0.0);
  o.settle_time = 0.0;
  Simulator with_integral(open_field(), v, o);
  const Vector3 p(2.0, 3.0, 1.5);
  const FlightReport r = with_integral.fly([&](double) { return hold(p); }, 20.0, p, 0.0, p);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  // Without the integral the drag c|w| would hold it off by c|w| / (m k_p).
  const double proportional_offset =
      v.body.drag_coefficient * o.wind.norm() / (v.body.mass * v.controller.mellinger.kp_xy);
  EXPECT_GT(r.max_tracking_error, 0.5 * proportional_offset);  // the wind did push it
  EXPECT_LT(r.final_distance, 0.2 * proportional_offset);
}

TEST_P(EachVehicle, StepInTheSetPointSettles) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  Simulator sim(open_field(), v, mellinger());
  const Vector3 p0(2.0, 3.0, 1.5), step(0.5, 0.0, 0.3), p1 = p0 + step;
  const FlightReport r = sim.fly([&](double) { return hold(p1); }, 6.0, p0, 0.0, p1);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  const FlightHistory& h = r.history;
  double overshoot = 0.0;
  for (Eigen::Index i = 0; i < h.t.size(); ++i)
    overshoot = std::max(overshoot, (h.position.row(i).transpose() - p0).dot(step.normalized()) - step.norm());
  // Measured: 4.7 % overshoot, 3 % left after 7 s: the firmware's integral (ki/kp ≈ 0.13/s)
  // winds up during the step and unwinds slowly.
  EXPECT_LT(overshoot, 0.1 * step.norm());
  EXPECT_LT(r.final_distance, 0.05 * step.norm());
  EXPECT_GT(r.final_distance, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Builtin, EachVehicle, ::testing::Values("generic", "crazyflie"));

TEST(MellingerController, ResetClearsTheIntegrals) {
  const VehicleProfile v = VehicleProfile::builtin("crazyflie");
  MellingerController c(v);
  BodyState s;
  s.position = Vector3(0.1, 0.0, 1.0);
  const TrajectorySample ref = hold(Vector3(0.0, 0.0, 1.0));
  const ControlOutput first = c.update(s, ref, 0.001);
  for (int i = 0; i < 1000; ++i) c.update(s, ref, 0.001);
  const ControlOutput later = c.update(s, ref, 0.001);
  // The integral of the 10 cm error grows the correction; reset() brings back the first.
  EXPECT_GT(std::abs(later.moment.y() - first.moment.y()), 0.0);
  c.reset();
  const ControlOutput again = c.update(s, ref, 0.001);
  EXPECT_DOUBLE_EQ(again.thrust, first.thrust);
  EXPECT_DOUBLE_EQ(again.moment.y(), first.moment.y());
  EXPECT_NEAR(first.position_error.x(), 0.1, 1e-15);  // state − reference, as the SE(3) one
}

TEST(MellingerController, NeedsItsGains) {
  VehicleProfile v = VehicleProfile::builtin("generic");
  v.controller.has_mellinger = false;
  EXPECT_THROW(MellingerController{v}, InvalidInput);
  v.has_body = false;
  EXPECT_THROW(MellingerController{v}, InvalidInput);
}

}  // namespace
}  // namespace hhpso
