// Bindings of hhpso/vehicle_profile.hpp, hhpso/trajectory.hpp, hhpso/polynomial_trajectory.hpp and
// hhpso/motion_peaks.hpp: VehicleProfile, Trajectory, PolynomialTrajectory, MotionPeaks.

#include "hhpso/trajectory.hpp"
#include "common.hpp"
#include "hhpso/error.hpp"
#include "hhpso/motion_peaks.hpp"
#include "hhpso/polynomial_trajectory.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso_py {

using hhpso::MotionPeaks;
using hhpso::PolynomialTrajectory;
using hhpso::Trajectory;
using hhpso::TrajectorySamples;
using hhpso::TrajectoryTiming;
using hhpso::VehicleProfile;

namespace {

py::dict samples_dict(const TrajectorySamples& s) {
  py::dict d;
  d["t"] = s.t;
  d["position"] = s.position;
  d["velocity"] = s.velocity;
  d["acceleration"] = s.acceleration;
  d["jerk"] = s.jerk;
  d["yaw"] = s.yaw;
  d["yaw_rate"] = s.yaw_rate;
  return d;
}

Eigen::VectorXd as_vector(const py::handle& values, const char* name) {
  Array a = as_array(values, name);
  Eigen::VectorXd v(a.size());
  std::copy(a.data(), a.data() + a.size(), v.data());
  return v;
}

}  // namespace

static void bind_polynomial_trajectory(py::module_& m) {
  py::class_<PolynomialTrajectory>(m, "PolynomialTrajectory", R"doc(
Piecewise 7th-degree polynomials in x, y, z and yaw, each piece with its duration (s): the
Crazyflie firmware's poly4d, what `hhpso export --format crazyflie` writes. durations (k,),
coefficients (k, 32): per piece x^0..x^7, y^0..y^7, z^0..z^7, yaw^0..yaw^7, ascending powers
of the time since the piece began (the CSV's columns). ValueError naming the piece, the
column and the value for a duration <= 0 or a non-finite number. The simulator flies it
(Simulator.fly, simulate_polynomials); evaluate() and sample() are its one evaluation.)doc")
      .def(py::init([](const py::handle& durations, const Eigen::MatrixXd& coefficients) {
             return PolynomialTrajectory(as_vector(durations, "durations"), coefficients);
           }),
           py::arg("durations"), py::arg("coefficients"))
      .def_static(
          "piece_problem",
          [](double duration, const Eigen::RowVectorXd& coefficients) {
            return PolynomialTrajectory::piece_problem(duration, coefficients);
          },
          py::arg("duration"), py::arg("coefficients"),
          "What is wrong with one piece (its duration and 32 coefficients), named by the CSV's "
          "column, or '' when nothing is: the one check of a piece.")
      .def_property_readonly_static(
          "COLUMNS",
          [](const py::object&) {
            std::vector<std::string> names;
            for (int j = 0; j < PolynomialTrajectory::kCoefficients; ++j)
              names.push_back(PolynomialTrajectory::column_name(j));
            return names;
          },
          "The coefficient columns, x^0 .. yaw^7.")
      .def_property_readonly("pieces", &PolynomialTrajectory::pieces)
      .def_property_readonly("duration", &PolynomialTrajectory::duration, "s")
      .def_property_readonly("durations", [](const PolynomialTrajectory& p) { return Eigen::VectorXd(p.durations()); })
      .def_property_readonly("coefficients",
                             [](const PolynomialTrajectory& p) { return Eigen::MatrixXd(p.coefficients()); })
      .def_property_readonly("starts", [](const PolynomialTrajectory& p) { return Eigen::VectorXd(p.starts()); })
      .def(
          "evaluate",
          [](const PolynomialTrajectory& p, const py::handle& times, int order) {
            const Eigen::VectorXd t = as_vector(times, "times");
            py::gil_scoped_release release;
            return p.evaluate(t, order);
          },
          py::arg("times"), py::arg("order") = 0,
          "The order-th time derivative of x, y, z, yaw at each time (clamped to [0, duration]; a "
          "joint belongs to the piece it starts): an (n, 4) array.")
      .def(
          "evaluate_in_pieces",
          [](const PolynomialTrajectory& p, const Eigen::VectorXi& pieces, const py::handle& tau, int order) {
            const Eigen::VectorXd t = as_vector(tau, "tau");
            py::gil_scoped_release release;
            return p.evaluate_in_pieces(pieces, t, order);
          },
          py::arg("pieces"), py::arg("tau"), py::arg("order") = 0,
          "The same at times tau within the given pieces (clamped to [0, duration_i]): a piece "
          "up to its own end.")
      .def(
          "sample",
          [](const PolynomialTrajectory& p, const py::handle& times) {
            const Eigen::VectorXd t = as_vector(times, "times");
            TrajectorySamples samples;
            {
              py::gil_scoped_release release;  // the dict is built with the GIL held
              samples = p.sample(t);
            }
            return samples_dict(samples);
          },
          py::arg("times"),
          "The reference at each time, as Trajectory.sample gives it: t, position, velocity, "
          "acceleration, jerk (n, 3), yaw (wrapped to [-pi, pi]), yaw_rate (n,).")
      .def("__repr__", [](const PolynomialTrajectory& p) {
        return "<PolynomialTrajectory: " + std::to_string(p.pieces()) + " pieces, " + number_str(p.duration()) + " s>";
      });
}

void bind_trajectory(py::module_& m) {
  py::class_<VehicleProfile>(m, "VehicleProfile", R"doc(
What a vehicle can fly and the scale at which it flies a scenario: v_max (m/s), a_max
(m/s^2, tangential and normal each), yaw_rate_max (rad/s), j_max (m/s^3, optional), scale (vehicle metres per
scenario metre), with a source for every number. Profiles are JSON files; the built-in
ones are VehicleProfile.builtin("generic") and VehicleProfile.builtin("crazyflie").
)doc")
      .def(py::init([](double v_max, double a_max, double yaw_rate_max, double scale, const std::string& name,
                       const py::object& j_max) {
             VehicleProfile p;
             if (!j_max.is_none()) {
               p.j_max = j_max.cast<double>();
               if (!(p.j_max > 0))  // 0 would read as "no limit" inside: refuse it here
                 throw hhpso::InvalidInput("vehicle '" + name + "': limits.j_max must be > 0, got " +
                                           number_str(p.j_max));
             }
             p.v_max = v_max;
             p.a_max = a_max;
             p.yaw_rate_max = yaw_rate_max;
             p.scale = scale;
             p.name = name;
             p.validate();
             return p;
           }),
           py::arg("v_max"), py::arg("a_max"), py::arg("yaw_rate_max"), py::arg("scale") = 1.0,
           py::arg("name") = "custom", py::arg("j_max") = py::none())
      .def_readonly("name", &VehicleProfile::name)
      .def_readonly("description", &VehicleProfile::description)
      .def_readonly("scale", &VehicleProfile::scale)
      .def_readonly("v_max", &VehicleProfile::v_max)
      .def_readonly("a_max", &VehicleProfile::a_max)
      .def_readonly("yaw_rate_max", &VehicleProfile::yaw_rate_max)
      .def_property_readonly(
          "j_max",
          [](const VehicleProfile& p) -> py::object {
            return p.has_j_max() ? py::object(py::float_(p.j_max)) : py::object(py::none());
          },
          "The jerk limit (m/s^3), or None when the profile gives none.")
      .def_readonly("sources", &VehicleProfile::sources)
      .def_property_readonly(
          "has_body", [](const VehicleProfile& p) { return p.has_body; },
          "Whether it has the body and controller sections a simulation needs.")
      .def_property_readonly(
          "collision_radius", [](const VehicleProfile& p) { return p.body.collision_radius; },
          "The radius of the sphere that collides in the simulator (m; 0 without a body).")
      .def_property_readonly(
          "controller_type", [](const VehicleProfile& p) { return p.controller.type; },
          "The controller the profile flies with: se3 or mellinger.")
      .def_static("from_json", &VehicleProfile::from_json, py::arg("text"))
      .def_static("load", &VehicleProfile::load, py::arg("path"))
      .def_static("builtin", &VehicleProfile::builtin, py::arg("name"))
      .def_static("builtin_names", &VehicleProfile::builtin_names)
      .def_static("named_or_file", &VehicleProfile::named_or_file, py::arg("name_or_path"),
                  "A built-in profile by name, else a profile JSON file.")
      .def("to_json", &VehicleProfile::to_json, py::arg("indent") = 2)
      .def("__repr__", [](const VehicleProfile& p) {
        return "VehicleProfile('" + p.name + "', v_max=" + number_str(p.v_max) + ", a_max=" + number_str(p.a_max) +
               ", yaw_rate_max=" + number_str(p.yaw_rate_max) + ", scale=" + number_str(p.scale) + ")";
      });

  py::class_<Trajectory>(m, "Trajectory", R"doc(
A plan's cubic B-spline (control points in scenario metres) scaled to the vehicle's metres
and re-timed as fast as the vehicle's limits allow: speed <= v_max, tangential and normal
acceleration <= a_max each, yaw rate <= yaw_rate_max, from rest (or from initial_speed) to
rest. Sample it at any
time (sample) or at a rate (sample_at_rate); both return dicts of numpy arrays t (n,),
position, velocity, acceleration, jerk (n, 3), yaw, yaw_rate (n,).
)doc")
      .def(py::init([](const py::handle& control, const VehicleProfile& vehicle, py::object scale, int grid,
                       double initial_speed, const std::string& profile, bool total_acceleration_cap) {
             hhpso::Points c = to_points(control, "control_points", 4);
             const double s = scale.is_none() ? vehicle.scale : scale.cast<double>();
             TrajectoryTiming timing;
             timing.profile = TrajectoryTiming::parse_profile(profile);
             timing.total_acceleration_cap = total_acceleration_cap;
             py::gil_scoped_release release;
             return Trajectory(c, vehicle, s, grid, initial_speed, timing);
           }),
           py::arg("control_points"), py::arg("vehicle"), py::arg("scale") = py::none(),
           py::arg("grid_intervals") = Trajectory::kDefaultGridIntervals, py::arg("initial_speed") = 0.0,
           py::arg("profile") = "time-optimal", py::arg("total_acceleration_cap") = false,
           "control_points (m + 1, 3) in scenario metres; scale defaults to the vehicle's; "
           "initial_speed: the path speed at the start (vehicle m/s, clamped to what the "
           "limits allow; 0 = from rest); profile: time-optimal (bang-bang) or smooth "
           "(acceleration continuous and zero at both ends, jerk <= j_max; from rest only); "
           "total_acceleration_cap (smooth only): |a| <= a_max for tangential and normal together.")
      .def_property_readonly("profile",
                             [](const Trajectory& t) { return TrajectoryTiming::profile_name(t.timing().profile); })
      .def_property_readonly("total_acceleration_cap",
                             [](const Trajectory& t) { return t.timing().total_acceleration_cap; })
      .def_property_readonly("smoothing_window", &Trajectory::smoothing_window,
                             "the smooth profile's averaging window T = a_max / j_max (after the checks), s; 0 "
                             "for time-optimal")
      .def_property_readonly_static("PROFILES", [](const py::object&) { return TrajectoryTiming::profile_names(); })
      .def_property_readonly("initial_speed", &Trajectory::initial_speed,
                             "the path speed at t = 0 after the clamping, m/s")
      .def_property_readonly("duration", &Trajectory::duration, "s")
      .def_property_readonly("length", &Trajectory::length, "arc length of the scaled curve, m")
      .def_property_readonly("scale", &Trajectory::scale)
      .def_property_readonly("vehicle", &Trajectory::vehicle)
      .def_property_readonly("control_points", &Trajectory::control_points,
                             "the scaled control points (vehicle metres)")
      .def_property_readonly("knots", [](const Trajectory& t) { return Eigen::VectorXd(t.knots()); })
      .def_property_readonly_static("DEGREE", [](const py::object&) { return Trajectory::degree(); })
      .def(
          "sample",
          [](const Trajectory& tr, const py::handle& times) {
            Array a = as_array(times, "times");
            Eigen::VectorXd t(a.size());
            std::copy(a.data(), a.data() + a.size(), t.data());
            require_finite(t.data(), 1, t.size(), "times", false);
            TrajectorySamples s;
            {
              py::gil_scoped_release release;
              s = tr.sample(t);
            }
            return samples_dict(s);
          },
          py::arg("times"), "The state at each time in `times` (clamped to [0, duration]).")
      .def(
          "sample_at_rate",
          [](const Trajectory& tr, double rate) {
            TrajectorySamples s;
            {
              py::gil_scoped_release release;
              s = tr.sample_at_rate(rate);
            }
            return samples_dict(s);
          },
          py::arg("rate_hz"), "Samples at t = 0, 1/rate, ... and at the duration.")
      .def("parameter", &Trajectory::parameter, py::arg("t"), "The B-spline parameter reached at time t.")
      .def_property_readonly(
          "node_times", [](const Trajectory& t) { return Eigen::VectorXd(t.node_times()); },
          "times of the timing grid's nodes")
      .def_property_readonly("node_parameters",
                             [](const Trajectory& t) { return Eigen::VectorXd(t.node_parameters()); })
      .def_property_readonly("node_arc_lengths",
                             [](const Trajectory& t) { return Eigen::VectorXd(t.node_arc_lengths()); })
      .def_property_readonly("node_speeds", &Trajectory::node_speeds)
      .def("__repr__", [](const Trajectory& t) {
        return "<Trajectory " + t.vehicle().name + ": " + number_str(t.length()) + " m in " + number_str(t.duration()) +
               " s>";
      });

  py::class_<MotionPeaks>(m, "MotionPeaks", R"doc(
The largest speed (m/s), tangential, normal and total acceleration (m/s^2), jerk (m/s^3) and
yaw rate (rad/s) of sampled motion; worst_ratio(vehicle, total_acceleration_cap) compares
them with the vehicle's limits (<= 1: within), time_stretch(...) is the factor by which
slowing the motion uniformly in time brings them within.
)doc")
      .def_readonly("speed", &MotionPeaks::speed)
      .def_readonly("tangential_acceleration", &MotionPeaks::tangential_acceleration)
      .def_readonly("normal_acceleration", &MotionPeaks::normal_acceleration)
      .def_readonly("acceleration", &MotionPeaks::acceleration)
      .def_readonly("jerk", &MotionPeaks::jerk)
      .def_readonly("yaw_rate", &MotionPeaks::yaw_rate)
      .def("worst_ratio", &MotionPeaks::worst_ratio, py::arg("vehicle"), py::arg("total_acceleration_cap") = false)
      .def("time_stretch", &MotionPeaks::time_stretch, py::arg("vehicle"), py::arg("total_acceleration_cap") = false)
      .def("to_dict",
           [](const MotionPeaks& p) {
             py::dict d;
             d["speed"] = p.speed;
             d["tangential_acceleration"] = p.tangential_acceleration;
             d["normal_acceleration"] = p.normal_acceleration;
             d["acceleration"] = p.acceleration;
             d["jerk"] = p.jerk;
             d["yaw_rate"] = p.yaw_rate;
             return d;
           })
      .def("__repr__", [](const MotionPeaks& p) {
        return "MotionPeaks(speed=" + number_str(p.speed) +
               ", tangential_acceleration=" + number_str(p.tangential_acceleration) +
               ", normal_acceleration=" + number_str(p.normal_acceleration) +
               ", acceleration=" + number_str(p.acceleration) + ", jerk=" + number_str(p.jerk) +
               ", yaw_rate=" + number_str(p.yaw_rate) + ")";
      });

  m.def(
      "motion_peaks",
      [](const py::handle& velocity, const py::handle& acceleration, const py::handle& jerk,
         const py::handle& yaw_rate) {
        const hhpso::Points v = to_points(velocity, "velocity", 0), a = to_points(acceleration, "acceleration", 0);
        const hhpso::Points j = jerk.is_none() ? hhpso::Points(0, 3) : to_points(jerk, "jerk", 0);
        Eigen::VectorXd w;
        if (!yaw_rate.is_none()) {
          Array y = as_array(yaw_rate, "yaw_rate");
          w.resize(y.size());
          std::copy(y.data(), y.data() + y.size(), w.data());
          require_finite(w.data(), 1, w.size(), "yaw_rate", false);
        }
        return hhpso::motion_peaks(v, a, j, w);
      },
      py::arg("velocity"), py::arg("acceleration"), py::arg("jerk") = py::none(), py::arg("yaw_rate") = py::none(),
      "The MotionPeaks of samples: velocity, acceleration, jerk (n, 3), yaw_rate (n,).");
  m.def(
      "motion_components",
      [](const py::handle& velocity, const py::handle& acceleration) {
        const auto c =
            hhpso::motion_components(to_points(velocity, "velocity", 0), to_points(acceleration, "acceleration", 0));
        py::dict d;
        d["speed"] = c.speed;
        d["tangential"] = c.tangential;
        d["normal"] = c.normal;
        return d;
      },
      py::arg("velocity"), py::arg("acceleration"),
      "Per sample: speed |v|, tangential acceleration a.v/|v| (signed) and normal acceleration "
      "(at rest along the nearest moving sample's direction).");
  bind_polynomial_trajectory(m);
}

}  // namespace hhpso_py
