// Bindings of hhpso/simulator.hpp (the hhpso::sim component), when the module is built with
// it (HHPSO_PY_WITH_SIM); otherwise only HAVE_SIM = False.

#include "common.hpp"

#ifdef HHPSO_PY_WITH_SIM
#include <Eigen/Geometry>

#include "hhpso/error.hpp"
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

py::tuple report_and_history(const hhpso::FlightReport& r) {
  py::dict report = py::module_::import("json").attr("loads")(r.to_json());
  py::dict h;
  h["t"] = r.history.t;
  h["position"] = r.history.position;
  h["velocity"] = r.history.velocity;
  h["quaternion"] = r.history.quaternion;
  h["body_rates"] = r.history.body_rates;
  h["motor_speeds"] = r.history.motor_speeds;
  h["reference"] = r.history.reference;
  h["tracking_error"] = r.history.tracking_error;
  h["wind"] = r.history.wind;
  return py::make_tuple(report, h);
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
py::tuple fly_with_callback(hhpso::Simulator& sim, const hhpso::Trajectory& trajectory, const py::object& callback,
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
    r = on ? sim.fly_on(trajectory, hook) : sim.fly(trajectory, hook);
  }
  if (failure) throw std::move(*failure);
  return report_and_history(r);
}

}  // namespace
#endif

void bind_sim(py::module_& m) {
#ifdef HHPSO_PY_WITH_SIM
  using hhpso::FlightReport;
  using hhpso::SimOptions;
  m.attr("HAVE_SIM") = true;
  using hhpso::Simulator;
  py::class_<Simulator>(m, "Simulator", R"doc(
A quadrotor in an ODE world over the scenario scaled by `scale` (the trajectory's metres),
kept between flights: fly() places the vehicle at the trajectory's start, fly_on() flies a
new trajectory on from wherever the vehicle is, the way a vehicle in the air takes a
replanned leg or a trajectory received over LCM. Both return (report, history) like
simulate_flight. `callback(t, state)` is called at `callback_rate` Hz of simulated time
with the state dict (position, velocity, quaternion w x y z, body_rates, motor_speeds);
returning True ends the flight there (report["stopped"]).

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
             return std::make_unique<Simulator>(scenario, vehicle, scale,
                                                sim_options(step, history_rate, wind, settle_time, goal_tolerance, extra));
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
          "Fly the trajectory from its start, at rest. Returns (report, history).")
      .def(
          "fly_on",
          [](Simulator& sim, const hhpso::Trajectory& trajectory, const py::object& callback, double callback_rate) {
            return fly_with_callback(sim, trajectory, callback, callback_rate, true);
          },
          py::arg("trajectory"), py::arg("callback") = py::none(), py::arg("callback_rate") = 50.0,
          "Fly the trajectory on from the current state (no reset). Returns (report, history).")
      .def(
          "check_start", [](const Simulator& sim, const hhpso::Vector3& at) { sim.check_start(at); }, py::arg("position"),
          "ValueError saying why a flight may not start at `position` (vehicle metres): off the map, under the "
          "terrain, in a zone; what fly() and fly_on() check before any step.")
      .def("state", [](const Simulator& sim) { return state_dict(sim); },
           "The current state: position, velocity, quaternion (w x y z), body_rates, motor_speeds.")
      .def_property_readonly("scale", &Simulator::scale)
      .def_property_readonly("controller", &Simulator::controller_type, "se3 or mellinger: the controller that flies")
      .def_property_readonly("hover_rotor_speed", &Simulator::hover_rotor_speed);

  m.def(
      "simulate_flight",
      [](const hhpso::Scenario& scenario, const hhpso::Trajectory& trajectory, double step, double history_rate,
         const py::object& wind, double settle_time, double goal_tolerance, double gust_intensity,
         double gust_time_constant, const py::object& gust_seed, const std::string& controller,
         std::shared_ptr<hhpso::CancelToken> cancel) {
        const GustArgs extra{gust_intensity, gust_time_constant, as_seed(gust_seed, "gust_seed"), controller,
                             std::move(cancel)};
        const SimOptions o = sim_options(step, history_rate, wind, settle_time, goal_tolerance, extra);
        FlightReport r;
        {
          py::gil_scoped_release release;
          Simulator sim(scenario, trajectory.vehicle(), trajectory.scale(), o);
          r = sim.fly(trajectory);
        }
        return report_and_history(r);
      },
      py::arg("scenario"), py::arg("trajectory"), py::arg("step") = 0.001, py::arg("history_rate") = 100.0,
      py::arg("wind") = py::none(), py::arg("settle_time") = 1.0, py::arg("goal_tolerance") = 0.0,
      py::arg("gust_intensity") = 0.0, py::arg("gust_time_constant") = 2.0, py::arg("gust_seed") = 0,
      py::arg("controller") = "", py::arg("cancel") = nullptr,
      R"doc(
Fly a trajectory on the ODE-simulated quadrotor of its vehicle (which needs a body and
controller section) over the scenario scaled by the trajectory's scale. Returns (report,
history): the report a dict (outcome completed/crashed/entered_zone/left_map/diverged, as
Simulator says; tracking errors in vehicle
metres, min_clearance_scenario_m, zone_intrusions, saturation_time_s, event ...), the
history a dict of numpy arrays at history_rate (t, position, velocity, quaternion w x y z,
body_rates, motor_speeds, reference, tracking_error, wind). goal_tolerance 0: half a scenario
metre. gust_intensity (m/s, 0: none), gust_time_constant (s) and gust_seed: seeded
first-order Gauss-Markov gusts on top of wind (the same seed, the same flight). controller:
"se3", "mellinger" or "" for the profile's. cancel: a CancelToken whose cancel() (from
another thread) ends the flight within a step with Cancelled.)doc");
#else
  m.attr("HAVE_SIM") = false;
#endif
}

}  // namespace hhpso_py
