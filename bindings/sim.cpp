// Bindings of hhpso/simulator.hpp (the hhpso::sim component), when the module is built with
// it (HHPSO_PY_WITH_SIM); otherwise only HAVE_SIM = False.

#include "common.hpp"
#include "hhpso/vehicle_profile.hpp"

#ifdef HHPSO_PY_WITH_SIM
#include <type_traits>

#include <Eigen/Geometry>

#include "hhpso/error.hpp"
#include "hhpso/flight_exposure.hpp"
#include "hhpso/path_deviation.hpp"
#include "hhpso/polynomial_trajectory.hpp"
#include "hhpso/simulator.hpp"
#endif

namespace hhpso_py {

#ifdef HHPSO_PY_WITH_SIM
namespace {

struct GustArgs {
  double intensity = 0.0, time_constant = 2.0;
  std::uint64_t seed = 0;
  std::string controller;
  std::shared_ptr<hhpso::CancelToken> cancel;
};

hhpso::SimOptions sim_options(double step, double history_rate, const py::object& wind, double settle_time,
                              double goal_tolerance, const GustArgs& extra) {
  hhpso::SimOptions o;
  o.gust_intensity = extra.intensity;
  o.gust_time_constant = extra.time_constant;
  o.gust_seed = extra.seed;
  o.controller = extra.controller;
  o.step = step;
  o.history_rate = history_rate;
  if (!wind.is_none()) o.wind = to_point(wind, "wind");
  o.settle_time = settle_time;
  o.goal_tolerance = goal_tolerance;
  o.cancel = extra.cancel;
  return o;
}

// A field of a visit_fields() list as a Python value: None for an empty optional, a list for
// a point (JSON-ready, as the report's JSON form).
struct FieldToPython {
  py::dict& out;
  template <class T>
  void operator()(const char* key, const T& value) const {
    out[key] = py::cast(value);
  }
  template <class T>
  void operator()(const char* key, const std::optional<T>& value) const {
    out[key] = value ? py::cast(*value) : py::none();
  }
  void operator()(const char* key, const hhpso::Vector3& v) const {
    py::list l;
    for (int i = 0; i < 3; ++i) l.append(v[i]);
    out[key] = l;
  }
};

template <class T>
py::dict fields_dict(const T& object) {
  py::dict d;
  object.visit_fields(FieldToPython{d});
  return d;
}

py::dict state_dict(const hhpso::Simulator& sim) {
  const hhpso::BodyState s = sim.state();
  const Eigen::Quaterniond q(s.rotation);
  const auto& w = sim.motor_speeds();
  py::dict d;
  d["position"] = Eigen::Vector3d(s.position);
  d["velocity"] = Eigen::Vector3d(s.velocity);
  d["quaternion"] = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  d["body_rates"] = Eigen::Vector3d(s.body_rates);
  d["motor_speeds"] = Eigen::Vector4d(w[0], w[1], w[2], w[3]);
  return d;
}

/// Fly with the GIL released; the callback (if any) runs with it, at callback_rate Hz of
/// simulated time. A Python exception in the callback ends the flight and is raised.
/// `on`: fly on from the current state (a Trajectory only).
template <class Timed>
hhpso::FlightReport fly_with_callback(hhpso::Simulator& sim, const Timed& trajectory, const py::object& callback,
                                      double callback_rate, bool on) {
  if (!callback.is_none() && !(callback_rate > 0 && std::isfinite(callback_rate)))
    throw hhpso::InvalidInput("callback_rate must be > 0 and finite (Hz), got " + std::to_string(callback_rate));
  hhpso::Simulator::StepHook hook;
  double next_call = 0.0;
  std::unique_ptr<py::error_already_set> failure;
  if (!callback.is_none()) {
    hook = [&](hhpso::Simulator& s, double t) {
      if (t + 1e-12 < next_call) return;
      next_call += 1.0 / callback_rate;
      py::gil_scoped_acquire gil;
      try {
        if (py::bool_(callback(t, state_dict(s)))) s.stop();
      } catch (py::error_already_set& e) {
        failure = std::make_unique<py::error_already_set>(std::move(e));
        s.stop();
      }
    };
  }
  hhpso::FlightReport r;
  {
    py::gil_scoped_release release;
    if constexpr (std::is_same_v<Timed, hhpso::Trajectory>)
      r = on ? sim.fly_on(trajectory, hook) : sim.fly(trajectory, hook);
    else r = sim.fly(trajectory, hook);
  }
  if (failure) throw std::move(*failure);
  return r;
}

}  // namespace
#endif

void bind_sim(py::module_& m) {
  // The controllers a vehicle profile may name (the one list: ControllerGains).
  m.attr("CONTROLLERS") = py::tuple(py::cast(hhpso::ControllerGains::controller_types()));
#ifdef HHPSO_PY_WITH_SIM
  using hhpso::FlightReport;
  using hhpso::SimOptions;
  m.attr("HAVE_SIM") = true;
  using hhpso::FlightExposure;
  using hhpso::FlightHistory;
  using hhpso::Simulator;
  using Outcome = FlightReport::Outcome;
  py::enum_<Outcome>(m, "Outcome", R"doc(
How a flight ended: Completed (flown to the end), Crashed (the body touched the terrain or
its centre went below the surface), Diverged (a non-finite state or control, a runaway
tracking or attitude error), EnteredZone (the body touched a no-fly zone or its centre
entered one), LeftMap (the centre left the map by more than 5 % of its width). `key` is the
name the report's JSON form uses: completed, crashed, diverged, entered_zone, left_map.)doc")
      .value("Completed", Outcome::Completed)
      .value("Crashed", Outcome::Crashed)
      .value("Diverged", Outcome::Diverged)
      .value("EnteredZone", Outcome::EnteredZone)
      .value("LeftMap", Outcome::LeftMap)
      .def_property_readonly("key", [](Outcome o) { return FlightReport::outcome_name(o); });

  py::class_<FlightHistory> history(m, "FlightHistory", R"doc(
The flown states at the history rate, each a numpy array with row i at time t[i]: t,
position, velocity (vehicle metres), quaternion (w x y z, body to world), body_rates,
motor_speeds (rad/s), reference (the trajectory's position), tracking_error, wind (gusts
included, m/s). to_dict(): the same as a dict of arrays.)doc");
  FlightHistory::visit_series([&history](const char* name, auto member) { history.def_readonly(name, member); });
  history.def(
      "to_dict",
      [](const FlightHistory& h) {
        py::dict d;
        FlightHistory::visit_series([&](const char* name, auto member) { d[name] = py::cast(h.*member); });
        return d;
      },
      "The series as a dict of numpy arrays (copies), in the CSV's order.");

  py::class_<FlightReport>(m, "FlightReport", R"doc(
How a flight went (lengths in the vehicle's metres unless named _scenario): outcome (an
Outcome), vehicle, controller, gust_intensity (m/s), scale, step (s), trajectory_duration,
flight_time (s), reached_goal, final_distance, rms_tracking_error, max_tracking_error,
min_clearance_scenario (scenario metres), zone_intrusions (flown segments at the history
rate touching a zone), first_intrusion_time (-1: none), first_intrusion_zone,
saturation_time (s), event_time, event_position, event (what was hit, or why), steps,
stopped (ended by the callback), history (a FlightHistory). to_dict() / to_json(): the JSON
form, with units in the keys (flight_time_s, ...), without the history.)doc")
      .def_readonly("outcome", &FlightReport::outcome)
      .def_readonly("vehicle", &FlightReport::vehicle)
      .def_readonly("controller", &FlightReport::controller)
      .def_readonly("gust_intensity", &FlightReport::gust_intensity)
      .def_readonly("scale", &FlightReport::scale)
      .def_readonly("step", &FlightReport::step)
      .def_readonly("trajectory_duration", &FlightReport::trajectory_duration)
      .def_readonly("flight_time", &FlightReport::flight_time)
      .def_readonly("reached_goal", &FlightReport::reached_goal)
      .def_readonly("final_distance", &FlightReport::final_distance)
      .def_readonly("rms_tracking_error", &FlightReport::rms_tracking_error)
      .def_readonly("max_tracking_error", &FlightReport::max_tracking_error)
      .def_readonly("min_clearance_scenario", &FlightReport::min_clearance_scenario)
      .def_readonly("zone_intrusions", &FlightReport::zone_intrusions)
      .def_readonly("first_intrusion_time", &FlightReport::first_intrusion_time)
      .def_readonly("first_intrusion_zone", &FlightReport::first_intrusion_zone)
      .def_readonly("saturation_time", &FlightReport::saturation_time)
      .def_readonly("event_time", &FlightReport::event_time)
      .def_readonly("event_position", &FlightReport::event_position)
      .def_readonly("event", &FlightReport::event)
      .def_readonly("steps", &FlightReport::steps)
      .def_readonly("stopped", &FlightReport::stopped)
      .def_readonly("history", &FlightReport::history)
      .def("to_dict", &fields_dict<FlightReport>, "The JSON form as a dict (without the history).")
      .def("to_json", &FlightReport::to_json, py::arg("indent") = 2, "The JSON form (without the history).")
      .def("__repr__", [](const FlightReport& r) {
        return "FlightReport(" + FlightReport::outcome_name(r.outcome) +
               ", flight_time=" + std::to_string(r.flight_time) + ")";
      });

  py::class_<FlightExposure>(m, "FlightExposure", R"doc(
Radar and missile exposure (f3, f4) of a flown path beside its plan's, both at the plan's
waypoints (flight_exposure): plan_f3_radar, plan_f4_missile, flown_f3_radar,
flown_f4_missile (None when fewer than two waypoints were reached or the flight left the
world box), exposure_points (the waypoints reached). to_dict(): the JSON form.)doc")
      .def_readonly("plan_f3_radar", &FlightExposure::plan_f3_radar)
      .def_readonly("plan_f4_missile", &FlightExposure::plan_f4_missile)
      .def_readonly("flown_f3_radar", &FlightExposure::flown_f3_radar)
      .def_readonly("flown_f4_missile", &FlightExposure::flown_f4_missile)
      .def_readonly("exposure_points", &FlightExposure::exposure_points)
      .def("to_dict", &fields_dict<FlightExposure>, "The fields as a dict.");
  m.def(
      "waypoint_times", [](const hhpso::Trajectory& trajectory, int n) { return hhpso::waypoint_times(trajectory, n); },
      py::arg("trajectory"), py::arg("waypoints"),
      "When the trajectory passes a plan's n waypoints: the times it reaches the B-spline "
      "parameters u_i = i / (n - 1) they are sampled at.");
  m.def(
      "flight_exposure",
      [](const hhpso::CostModel& model, const hhpso::Trajectory& trajectory, const FlightHistory& history,
         const py::handle& plan_waypoints) {
        const hhpso::Points plan =
            plan_waypoints.is_none() ? hhpso::Points(0, 3) : to_points(plan_waypoints, "plan_waypoints", 2);
        py::gil_scoped_release release;
        return hhpso::flight_exposure(model, trajectory, history, plan);
      },
      py::arg("model"), py::arg("trajectory"), py::arg("history"), py::arg("plan_waypoints") = py::none(),
      "The FlightExposure of a flight (its trajectory and history) under the model of its "
      "scenario; plan_waypoints (n, 3) or None for a plan given by its control points (35 "
      "waypoints of the planned trajectory).");
  m.def(
      "flight_exposure",
      [](const hhpso::CostModel& model, const hhpso::Trajectory& planned, const hhpso::PolynomialTrajectory& flown,
         const FlightHistory& history, const py::handle& plan_waypoints) {
        const hhpso::Points plan =
            plan_waypoints.is_none() ? hhpso::Points(0, 3) : to_points(plan_waypoints, "plan_waypoints", 2);
        py::gil_scoped_release release;
        return hhpso::flight_exposure(model, planned, flown, history, plan);
      },
      py::arg("model"), py::arg("planned"), py::arg("flown"), py::arg("history"),
      py::arg("plan_waypoints") = py::none(),
      "The FlightExposure of a flight of the polynomials `flown` fitted to the `planned` "
      "trajectory: the flown path taken where the polynomials pass the plan's waypoints (at the "
      "planned trajectory's fraction of the arc length).");
  py::class_<hhpso::PathDeviation>(m, "PathDeviation", R"doc(
How far a flown path strayed from the planned one, whatever the clock (vehicle metres): max
and rms over the history of each flown position's distance to the planned path.
to_dict(): the JSON form (plan_deviation_max_m, plan_deviation_rms_m).)doc")
      .def_readonly("max", &hhpso::PathDeviation::max)
      .def_readonly("rms", &hhpso::PathDeviation::rms)
      .def("to_dict", &fields_dict<hhpso::PathDeviation>, "The fields as a dict.");
  m.def(
      "path_deviation",
      [](const FlightHistory& history, const hhpso::Trajectory& planned) {
        py::gil_scoped_release release;
        return hhpso::path_deviation(history, planned);
      },
      py::arg("history"), py::arg("planned"),
      "The PathDeviation of a flight's history from the planned trajectory's path.");
  py::class_<Simulator>(m, "Simulator", R"doc(
A quadrotor in an ODE world over the scenario scaled by `scale` (the trajectory's metres),
kept between flights: fly() places the vehicle at the trajectory's start, fly_on() flies a
new trajectory on from wherever the vehicle is, the way a vehicle in the air takes a
replanned leg or a trajectory received over LCM. Both return a FlightReport like
simulate_flight. `callback(t, state)` is called at `callback_rate` Hz of simulated time
with the state dict (position, velocity, quaternion w x y z, body_rates, motor_speeds);
returning True ends the flight there (report.stopped).

After every step the flight is checked exactly, whatever ODE's hollow meshes see: the body
touching the terrain or its centre below the terrain surface ends it as "crashed", the body
touching a zone or its centre entering one as "entered_zone", the centre more than 5 % of
the map's width beyond its footprint or ceiling as "left_map"; a non-finite state or a
runaway tracking or attitude error as "diverged". A flight that would start in such a place
raises ValueError before any step.)doc")
      .def(py::init([](const hhpso::Scenario& scenario, const hhpso::VehicleProfile& vehicle, double scale, double step,
                       double history_rate, const py::object& wind, double settle_time, double goal_tolerance,
                       double gust_intensity, double gust_time_constant, const py::object& gust_seed,
                       const std::string& controller, std::shared_ptr<hhpso::CancelToken> cancel) {
             const GustArgs extra{gust_intensity, gust_time_constant, as_seed(gust_seed, "gust_seed"), controller,
                                  std::move(cancel)};
             return std::make_unique<Simulator>(
                 scenario, vehicle, scale, sim_options(step, history_rate, wind, settle_time, goal_tolerance, extra));
           }),
           py::arg("scenario"), py::arg("vehicle"), py::arg("scale"), py::arg("step") = 0.001,
           py::arg("history_rate") = 100.0, py::arg("wind") = py::none(), py::arg("settle_time") = 1.0,
           py::arg("goal_tolerance") = 0.0, py::arg("gust_intensity") = 0.0, py::arg("gust_time_constant") = 2.0,
           py::arg("gust_seed") = 0, py::arg("controller") = "", py::arg("cancel") = nullptr)
      .def(
          "fly",
          [](Simulator& sim, const hhpso::Trajectory& trajectory, const py::object& callback, double callback_rate) {
            return fly_with_callback(sim, trajectory, callback, callback_rate, false);
          },
          py::arg("trajectory"), py::arg("callback") = py::none(), py::arg("callback_rate") = 50.0,
          "Fly the trajectory from its start, at rest. Returns a FlightReport.")
      .def(
          "fly",
          [](Simulator& sim, const hhpso::PolynomialTrajectory& polynomials, const py::object& callback,
             double callback_rate) { return fly_with_callback(sim, polynomials, callback, callback_rate, false); },
          py::arg("polynomials"), py::arg("callback") = py::none(), py::arg("callback_rate") = 50.0,
          "Fly Crazyflie polynomials (vehicle metres) from their start, at rest, holding their end "
          "after it. Returns a FlightReport.")
      .def(
          "fly_on",
          [](Simulator& sim, const hhpso::Trajectory& trajectory, const py::object& callback, double callback_rate) {
            return fly_with_callback(sim, trajectory, callback, callback_rate, true);
          },
          py::arg("trajectory"), py::arg("callback") = py::none(), py::arg("callback_rate") = 50.0,
          "Fly the trajectory on from the current state (no reset). Returns a FlightReport.")
      .def(
          "check_start", [](const Simulator& sim, const hhpso::Vector3& at) { sim.check_start(at); },
          py::arg("position"),
          "ValueError saying why a flight may not start at `position` (vehicle metres): off the map, under the "
          "terrain, in a zone; what fly() and fly_on() check before any step.")
      .def(
          "state", [](const Simulator& sim) { return state_dict(sim); },
          "The current state: position, velocity, quaternion (w x y z), body_rates, motor_speeds.")
      .def_property_readonly("scale", &Simulator::scale)
      .def_property_readonly("controller", &Simulator::controller_type, "se3 or mellinger: the controller that flies")
      .def_property_readonly("hover_rotor_speed", &Simulator::hover_rotor_speed);

  m.def(
      "check_sim_options",
      [](double step, double history_rate, const py::object& wind, double settle_time, double goal_tolerance,
         double gust_intensity, double gust_time_constant, const py::object& gust_seed, const std::string& controller) {
        const GustArgs extra{gust_intensity, gust_time_constant, as_seed(gust_seed, "gust_seed"), controller, nullptr};
        sim_options(step, history_rate, wind, settle_time, goal_tolerance, extra).validate();
      },
      py::arg("step") = 0.001, py::arg("history_rate") = 100.0, py::arg("wind") = py::none(),
      py::arg("settle_time") = 1.0, py::arg("goal_tolerance") = 0.0, py::arg("gust_intensity") = 0.0,
      py::arg("gust_time_constant") = 2.0, py::arg("gust_seed") = 0, py::arg("controller") = "",
      "ValueError naming the first bad option of a flight (SimOptions::validate, the one place "
      "they are checked), before anything is flown; the arguments of simulate_flight.");
  m.def(
      "simulate_polynomials",
      [](const hhpso::Scenario& scenario, const hhpso::PolynomialTrajectory& polynomials,
         const hhpso::VehicleProfile& vehicle, double scale, double step, double history_rate, const py::object& wind,
         double settle_time, double goal_tolerance, double gust_intensity, double gust_time_constant,
         const py::object& gust_seed, const std::string& controller, std::shared_ptr<hhpso::CancelToken> cancel) {
        const GustArgs extra{gust_intensity, gust_time_constant, as_seed(gust_seed, "gust_seed"), controller,
                             std::move(cancel)};
        const SimOptions o = sim_options(step, history_rate, wind, settle_time, goal_tolerance, extra);
        py::gil_scoped_release release;
        Simulator sim(scenario, vehicle, scale, o);
        return sim.fly(polynomials);
      },
      py::arg("scenario"), py::arg("polynomials"), py::arg("vehicle"), py::arg("scale"), py::arg("step") = 0.001,
      py::arg("history_rate") = 100.0, py::arg("wind") = py::none(), py::arg("settle_time") = 1.0,
      py::arg("goal_tolerance") = 0.0, py::arg("gust_intensity") = 0.0, py::arg("gust_time_constant") = 2.0,
      py::arg("gust_seed") = 0, py::arg("controller") = "", py::arg("cancel") = nullptr,
      "simulate_flight for Crazyflie polynomials (a PolynomialTrajectory in the vehicle's metres) "
      "flown by `vehicle` over the scenario scaled by `scale`: the same simulator, controller "
      "and checks. Returns a FlightReport.");
  m.def(
      "simulate_flight",
      [](const hhpso::Scenario& scenario, const hhpso::Trajectory& trajectory, double step, double history_rate,
         const py::object& wind, double settle_time, double goal_tolerance, double gust_intensity,
         double gust_time_constant, const py::object& gust_seed, const std::string& controller,
         std::shared_ptr<hhpso::CancelToken> cancel) {
        const GustArgs extra{gust_intensity, gust_time_constant, as_seed(gust_seed, "gust_seed"), controller,
                             std::move(cancel)};
        const SimOptions o = sim_options(step, history_rate, wind, settle_time, goal_tolerance, extra);
        py::gil_scoped_release release;
        Simulator sim(scenario, trajectory.vehicle(), trajectory.scale(), o);
        return sim.fly(trajectory);
      },
      py::arg("scenario"), py::arg("trajectory"), py::arg("step") = 0.001, py::arg("history_rate") = 100.0,
      py::arg("wind") = py::none(), py::arg("settle_time") = 1.0, py::arg("goal_tolerance") = 0.0,
      py::arg("gust_intensity") = 0.0, py::arg("gust_time_constant") = 2.0, py::arg("gust_seed") = 0,
      py::arg("controller") = "", py::arg("cancel") = nullptr,
      R"doc(
Fly a trajectory on the ODE-simulated quadrotor of its vehicle (which needs a body and
controller section) over the scenario scaled by the trajectory's scale. Returns a
FlightReport (outcome, tracking errors in vehicle metres, min_clearance_scenario,
zone_intrusions, saturation_time, event ..., and the history at history_rate: t, position,
velocity, quaternion w x y z, body_rates, motor_speeds, reference, tracking_error, wind).
goal_tolerance 0: half a scenario
metre. gust_intensity (m/s, 0: none), gust_time_constant (s) and gust_seed: seeded
first-order Gauss-Markov gusts on top of wind (the same seed, the same flight). controller:
"se3", "mellinger" or "" for the profile's. cancel: a CancelToken whose cancel() (from
another thread) ends the flight within a step with Cancelled.)doc");
#else
  m.attr("HAVE_SIM") = false;
#endif
}

}  // namespace hhpso_py
