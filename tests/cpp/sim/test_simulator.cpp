// The simulator with real ODE steps: hover, a set-point step, a straight line within the
// tracking targets, flying on, threads, options, gusts, an injected NaN (what ends a
// flight where: test_simulator_outcomes.cpp).
#include "hhpso/simulator.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "flights.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {
namespace {

class EachVehicle : public ::testing::TestWithParam<const char*> {};

TEST_P(EachVehicle, HoverHoldsPositionWithinAMillimetreFor10s) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  Simulator sim(open_field(), v);
  const Vector3 p(2.0, 3.0, 1.5);
  const FlightReport r = sim.fly([&](double) { return hold(p); }, 10.0, p, 0.0, p);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  EXPECT_EQ(r.steps, 11000);  // 10 s + 1 s settle at 1 ms
  EXPECT_LT(r.max_tracking_error, 1e-3);
  EXPECT_LT(r.final_distance, 1e-3);
  EXPECT_TRUE(r.reached_goal);
  EXPECT_EQ(r.saturation_time, 0.0);
}

TEST_P(EachVehicle, HoverAgainstWindHoldsWithinCentimetres) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  SimOptions o;
  o.wind = Vector3(2.0, -1.0, 0.0);
  o.controller = "se3";  // proportional only: the offset below (the Mellinger one integrates it away)
  Simulator sim(open_field(), v, o);
  const Vector3 p(2.0, 3.0, 1.5);
  const FlightReport r = sim.fly([&](double) { return hold(p); }, 6.0, p, 0.0, p);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  // Drag c·|w| pushes with no integral action: the steady offset is c|w| / (m k_x).
  const double offset = v.body.drag_coefficient * o.wind.norm() / (v.body.mass * v.controller.k_x);
  EXPECT_GT(r.final_distance, 0.5 * offset);
  EXPECT_LT(r.final_distance, 1.5 * offset + 1e-3);
}

TEST_P(EachVehicle, StepInTheSetPointSettlesWithoutOvershoot) {
  const VehicleProfile v = VehicleProfile::builtin(GetParam());
  SimOptions o;
  o.controller = "se3";  // the critically damped loop (test_mellinger_controller.cpp: the other)
  Simulator sim(open_field(), v, o);
  const Vector3 p0(2.0, 3.0, 1.5), step(0.5, 0.0, 0.3), p1 = p0 + step;
  const FlightReport r = sim.fly([&](double) { return hold(p1); }, 4.0, p0, 0.0, p1);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  const FlightHistory& h = r.history;
  double overshoot = 0.0;
  for (Eigen::Index i = 0; i < h.t.size(); ++i)
    overshoot = std::max(overshoot, (h.position.row(i).transpose() - p0).dot(step.normalized()) - step.norm());
  EXPECT_LT(overshoot, 0.05 * step.norm());  // the profile's loop is critically damped
  EXPECT_LT(r.final_distance, 0.01 * step.norm());
  // It moved at all (not stuck at p0).
  EXPECT_NEAR(r.max_tracking_error, step.norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Builtin, EachVehicle, ::testing::Values("generic", "crazyflie"));

TEST(Simulator, StraightLineTrackedWithinTheTargets) {
  for (const char* name : {"generic", "crazyflie"}) {
    const VehicleProfile v = VehicleProfile::builtin(name);
    const Trajectory tr(line(Vector3(10, 50, 20), Vector3(90, 50, 20)), v);
    Simulator sim(open_field(), v);
    const FlightReport r = sim.fly(tr);
    ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << name << ": " << r.event;
    // The targets: generic RMS 0.3 m, max 1 m; crazyflie at 1:10 RMS 3 cm, max 10 cm.
    const double target_rms = v.scale * 0.3, target_max = v.scale * 1.0;
    EXPECT_LE(r.rms_tracking_error, target_rms) << name;
    EXPECT_LE(r.max_tracking_error, target_max) << name;
    EXPECT_TRUE(r.reached_goal) << name << " " << r.final_distance;
    EXPECT_NEAR(r.min_clearance_scenario, 20.0, 1.0) << name;
    EXPECT_EQ(r.zone_intrusions, 0);
    EXPECT_GT(r.max_tracking_error, 0.0);
    EXPECT_NEAR(r.flight_time, tr.duration() + 1.0, 2e-3);
  }
}

TEST(Simulator, StopFromAHookThenFlyOnContinuesFromTheState) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  const Trajectory out(line(Vector3(10, 50, 20), Vector3(90, 50, 20)), v);
  Simulator sim(open_field(), v);
  EXPECT_THROW(sim.fly_on(out), InvalidInput);  // nothing placed yet
  const FlightReport first = sim.fly(out, [](Simulator& s, double t) {
    if (t >= 2.0) s.stop();
  });
  ASSERT_EQ(first.outcome, FlightReport::Outcome::Completed) << first.event;
  EXPECT_TRUE(first.stopped);
  EXPECT_NEAR(first.flight_time, 2.0, 2e-3);
  const BodyState at_stop = sim.state();
  EXPECT_GT(at_stop.velocity.x(), 0.5);  // still moving: the stop keeps the state
  // A new leg from where the vehicle is, flown on without a reset: no jump in position.
  const Trajectory back(line(at_stop.position, Vector3(at_stop.position.x(), 80, 20)), v);
  const FlightReport second = sim.fly_on(back);
  ASSERT_EQ(second.outcome, FlightReport::Outcome::Completed) << second.event << " at " << second.event_time;
  EXPECT_FALSE(second.stopped);
  EXPECT_LT((second.history.position.row(0).transpose() - at_stop.position).norm(), 1e-12);
  EXPECT_GT(second.max_tracking_error, first.rms_tracking_error);  // the carried speed shows
  EXPECT_TRUE(second.reached_goal) << second.final_distance;
}

// Flights over a trimesh terrain (as scenario 4's) in gusts: every part of ODE a flight uses.
FlightReport rugged_flight(int k) {
  Scenario s;
  Eigen::MatrixXd heights(11, 11);
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 11; ++j) heights(i, j) = 3.0 * std::sin(0.7 * i + 0.3 * k) * std::cos(0.5 * j);
  s.terrain = Terrain::grid(0, 0, 10, heights);
  const VehicleProfile v = VehicleProfile::builtin(k % 2 ? "crazyflie" : "generic");
  SimOptions o;
  o.gust_intensity = 0.5;
  o.gust_seed = static_cast<std::uint64_t>(k);
  Simulator sim(s, v, o);
  return sim.fly(Trajectory(line(Vector3(10, 10 + 5 * k, 20), Vector3(90, 60, 25)), v));
}

TEST(Simulator, EightSimulatorsInEightThreadsFlyTheirSingleThreadedFlights) {
  constexpr int kThreads = 8;
  std::vector<FlightReport> alone, together(kThreads);
  for (int k = 0; k < kThreads; ++k) alone.push_back(rugged_flight(k));
  std::vector<std::thread> threads;
  // Three flights a thread: ODE's shared default stepping aborted in one run of two.
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&together, k] {
      for (int repeat = 0; repeat < 3; ++repeat) together[k] = rugged_flight(k);
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) {
    ASSERT_EQ(together[k].outcome, FlightReport::Outcome::Completed) << k << ": " << together[k].event;
    EXPECT_EQ(together[k].steps, alone[k].steps) << k;
    EXPECT_EQ(together[k].history.position, alone[k].history.position) << k;  // bit for bit
    EXPECT_EQ(together[k].rms_tracking_error, alone[k].rms_tracking_error) << k;
  }
  EXPECT_NE(alone[0].history.position, alone[2].history.position);  // the flights differ
}

TEST(Simulator, OneSimulatorFromTwoThreadsIsAClearError) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(open_field(), v);
  const Trajectory tr(line(Vector3(10, 50, 20), Vector3(90, 50, 20)), v);
  std::atomic<bool> in_flight{false}, tried{false};
  std::string second_error, nested_error, state_error;
  std::thread other([&] {
    while (!in_flight) std::this_thread::yield();
    try {
      sim.fly(tr);
    } catch (const std::logic_error& e) {
      second_error = e.what();
    }
    try {
      sim.set_state(BodyState{});
    } catch (const std::logic_error& e) {
      state_error = e.what();
    }
    tried = true;
  });
  const FlightReport r = sim.fly(tr, [&](Simulator& s, double t) {
    if (t < 0.5 || tried) return;
    in_flight = true;
    try {
      s.fly(tr);  // from its own hook
    } catch (const std::logic_error& e) {
      nested_error = e.what();
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!tried && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  });
  other.join();
  EXPECT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;  // the first flight is untouched
  EXPECT_NE(second_error.find("already flying in another thread"), std::string::npos) << second_error;
  EXPECT_NE(nested_error.find("from its own hook"), std::string::npos) << nested_error;
  EXPECT_NE(state_error.find("another thread"), std::string::npos) << state_error;
  EXPECT_EQ(sim.fly(tr).outcome, FlightReport::Outcome::Completed);  // free again after it
}

TEST(Simulator, OptionsBeyondTheLimitsAreRefusedNamingTheField) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  auto message = [&](const SimOptions& o) { return options_error(v, o); };
  SimOptions o;
  o.step = 1e-9;
  EXPECT_NE(message(o).find("step must be in [1e-05, 0.05] s"), std::string::npos) << message(o);
  o = SimOptions{};
  o.gust_intensity = 1e300;
  EXPECT_NE(message(o).find("gust_intensity must be at most 50 m/s"), std::string::npos) << message(o);
  o = SimOptions{};
  o.settle_time = 1e5;
  EXPECT_NE(message(o).find("settle_time must be at most 600 s"), std::string::npos) << message(o);
  o = SimOptions{};
  o.wind.y() = -1e3;
  EXPECT_NE(message(o).find("wind[1] must be finite and at most 100 m/s"), std::string::npos) << message(o);
  // A flight of more steps than Limits::kMaxFlightSteps is refused before it starts.
  Simulator sim(open_field(), v);
  const std::string why = refusal(sim, Vector3(50, 50, 20), 2e5);
  EXPECT_NE(why.find("take a larger step"), std::string::npos) << why;
}

TEST(Simulator, ACancelTokenEndsTheFlightWithinAStep) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  auto token = std::make_shared<CancelToken>();
  SimOptions o;
  o.cancel = token;
  Simulator sim(open_field(), v, o);
  const Vector3 p(50, 50, 20);
  long steps_after = -1;
  EXPECT_THROW(sim.fly([&](double) { return hold(p); }, 100.0, p, 0.0, p,
                       [&](Simulator&, double t) {
                         if (steps_after >= 0) ++steps_after;
                         if (std::abs(t - 1.0) < 1e-9) {
                           token->cancel();
                           steps_after = 0;
                         }
                       }),
               Cancelled);
  EXPECT_EQ(steps_after, 0);  // not one more step after the token was raised
}

TEST(Simulator, AbsurdRatesAndExtremeVehiclesDivergeInsteadOfAbortingInOde) {
  const Vector3 p(50, 50, 20);
  {
    Simulator sim(open_field(), VehicleProfile::builtin("generic"));
    const FlightReport r = sim.fly([&](double) { return hold(p); }, 3.0, p, 0.0, p,
                                   [](Simulator& s, double t) {
                                     if (std::abs(t - 1.0) < 1e-9) {
                                       BodyState b = s.state();
                                       b.body_rates = Vector3(1e200, -1e200, 1e200);
                                       s.set_state(b);
                                     }
                                   });
    ASSERT_EQ(r.outcome, FlightReport::Outcome::Diverged) << r.event;
    EXPECT_NE(r.event.find("body rate"), std::string::npos) << r.event;
  }
  // Every body number at its bound (Limits): whatever happens, a report, not an abort.
  VehicleProfile v = VehicleProfile::builtin("generic");
  for (int corner = 0; corner < 4; ++corner) {
    v.body.arm_length = corner & 1 ? Limits::kMaxVehicleLength : 1e-6;
    v.body.k_m = corner & 2 ? Limits::kMaxRotorCoefficient : 1e-12;
    v.body.k_f = Limits::kMaxRotorCoefficient;
    v.body.max_rotor_speed = Limits::kMaxRotorSpeed;
    v.body.inertia[0] = v.body.inertia[1] = v.body.inertia[2] = Limits::kMinVehicleInertia;
    v.body.drag_coefficient = Limits::kMaxDragCoefficient;
    v.validate();
    SimOptions o;
    o.gust_intensity = Limits::kMaxGustIntensity;
    Simulator sim(open_field(), v, o);
    const FlightReport r = sim.fly([&](double) { return hold(p); }, 2.0, p, 0.0, p);
    EXPECT_TRUE(std::isfinite(r.max_tracking_error)) << corner;
    EXPECT_TRUE(std::isfinite(r.rms_tracking_error)) << corner;
  }
}

TEST(Simulator, InjectedNanIsDivergence) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(open_field(), v);
  const Vector3 p(2.0, 3.0, 1.5);
  const FlightReport r = sim.fly([&](double) { return hold(p); }, 5.0, p, 0.0, p,
                                 [](Simulator& s, double t) {
                                   if (std::abs(t - 1.0) < 1e-9) {
                                     BodyState b = s.state();
                                     b.velocity.x() = std::nan("");
                                     s.set_state(b);
                                   }
                                 });
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Diverged);
  EXPECT_EQ(r.event, "non-finite state");
  EXPECT_NEAR(r.event_time, 1.0, 1e-9);
  EXPECT_FALSE(r.reached_goal);
}

TEST(Simulator, RunawayTrackingErrorIsDivergence) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(open_field(), v);
  const Vector3 p(50.0, 50.0, 30.0);
  // The reference jumps 100 m away: beyond the 20 m divergence distance at once.
  const FlightReport r =
      sim.fly([&](double t) { return hold(t < 0.5 ? p : Vector3(p + Vector3(100, 0, 0))); }, 3.0, p, 0.0, p);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Diverged);
  EXPECT_NE(r.event.find("tracking error"), std::string::npos) << r.event;
  EXPECT_NEAR(r.event_time, 0.5, 2e-3);
}

TEST(Simulator, BadOptionsAndVehiclesAreInvalidInput) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  SimOptions o;
  o.step = 0.0;
  EXPECT_THROW(Simulator(open_field(), v, o), InvalidInput);
  o.step = -1e-3;
  EXPECT_THROW(Simulator(open_field(), v, o), InvalidInput);
  o = SimOptions{};
  o.wind.x() = std::nan("");
  EXPECT_THROW(Simulator(open_field(), v, o), InvalidInput);
  VehicleProfile bare = v;
  bare.has_body = false;
  EXPECT_THROW(Simulator(open_field(), bare), InvalidInput);
  try {
    SimOptions bad;
    bad.step = 0.0;
    Simulator sim(open_field(), v, bad);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos);
  }
}

FlightReport gusty_flight(std::uint64_t seed, double intensity = 1.0) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  SimOptions o;
  o.gust_intensity = intensity;
  o.gust_seed = seed;
  o.history_rate = 50.0;
  Simulator sim(open_field(), v, o);
  return sim.fly(Trajectory(line(Vector3(10, 50, 20), Vector3(60, 50, 20)), v));
}

TEST(Simulator, GustsAreTheSameForASeedAndDifferentForAnother) {
  const FlightReport a = gusty_flight(7), b = gusty_flight(7), c = gusty_flight(8), calm = gusty_flight(7, 0.0);
  ASSERT_EQ(a.outcome, FlightReport::Outcome::Completed) << a.event;
  ASSERT_EQ(c.outcome, FlightReport::Outcome::Completed) << c.event;
  // Bit for bit: every state and every wind sample.
  EXPECT_TRUE((a.history.position.array() == b.history.position.array()).all());
  EXPECT_TRUE((a.history.quaternion.array() == b.history.quaternion.array()).all());
  EXPECT_TRUE((a.history.wind.array() == b.history.wind.array()).all());
  EXPECT_EQ(a.rms_tracking_error, b.rms_tracking_error);
  // Another seed: other gusts, another flight.
  EXPECT_GT((a.history.wind - c.history.wind).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_GT((a.history.position - c.history.position).cwiseAbs().maxCoeff(), 1e-3);
  // Without gusts the wind is zero and the flight another.
  EXPECT_EQ(calm.history.wind.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a.history.position - calm.history.position).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(a.gust_intensity, 1.0);
}

TEST(Simulator, GustsHaveTheirIntensityAndCorrelationTime) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  SimOptions o;
  o.gust_intensity = 2.0;
  o.gust_time_constant = 0.5;
  o.gust_seed = 3;
  o.history_rate = 20.0;
  o.settle_time = 0.0;
  Simulator sim(open_field(), v, o);
  const Vector3 p(50, 50, 20);
  const FlightReport r = sim.fly([&](double) { return hold(p); }, 100.0, p, 0.0, p);
  ASSERT_EQ(r.outcome, FlightReport::Outcome::Completed) << r.event;
  const Points& w = r.history.wind;
  const Eigen::Index n = w.rows();
  for (int k = 0; k < 3; ++k) {
    const double mean = w.col(k).mean();
    const double sd = std::sqrt((w.col(k).array() - mean).square().mean());
    EXPECT_NEAR(sd, k < 2 ? 2.0 : 1.0, k < 2 ? 0.3 : 0.15) << k;  // 200 correlation times
    // Lag-one (0.05 s) correlation exp(−0.05 / 0.5) = 0.905.
    const Eigen::ArrayXd x = w.col(k).array() - mean;
    const double lag1 = (x.head(n - 1) * x.tail(n - 1)).mean() / x.square().mean();
    EXPECT_NEAR(lag1, std::exp(-0.1), 0.03) << k;
  }
}

TEST(Simulator, BadGustsAndControllersAreInvalidInputNamingTheField) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  auto message = [&](const SimOptions& o) { return options_error(v, o); };
  SimOptions o;
  o.gust_intensity = -0.5;
  EXPECT_NE(message(o).find("gust_intensity"), std::string::npos);
  o = SimOptions{};
  o.gust_intensity = std::nan("");
  EXPECT_NE(message(o).find("gust_intensity"), std::string::npos);
  o = SimOptions{};
  o.gust_time_constant = 0.0;
  EXPECT_NE(message(o).find("gust_time_constant"), std::string::npos);
  o = SimOptions{};
  o.controller = "pid";
  EXPECT_NE(message(o).find("controller must be se3 or mellinger, got 'pid'"), std::string::npos);
}

TEST(Simulator, ReportJsonNamesTheOutcome) {
  const VehicleProfile v = VehicleProfile::builtin("generic");
  Simulator sim(open_field(), v);
  const Vector3 p(2.0, 3.0, 1.5);
  const FlightReport r = sim.fly([&](double) { return hold(p); }, 0.5, p, 0.0, p);
  const std::string j = r.to_json();
  EXPECT_NE(j.find("\"outcome\": \"completed\""), std::string::npos);
  EXPECT_NE(j.find("rms_tracking_error_m"), std::string::npos);
  EXPECT_NE(j.find("\"controller\": \"se3\""), std::string::npos);
}

}  // namespace
}  // namespace hhpso
