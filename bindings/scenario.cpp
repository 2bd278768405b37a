// Bindings of hhpso/scenario.hpp and hhpso/scenario_generator.hpp:
// MapBounds, VehicleLimits, Scenario, GeneratorOptions, generate_scenario.

#include <limits>

#include "common.hpp"
#include "hhpso/atomic_file.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/scenario_generator.hpp"

namespace hhpso_py {

using hhpso::GeneratorOptions;
using hhpso::MapBounds;
using hhpso::Scenario;
using hhpso::VehicleLimits;

void bind_scenario(py::module_& m) {
  py::class_<MapBounds>(m, "MapBounds", "The map footprint and the altitude ceiling (m).")
      .def(py::init([](double x_min, double x_max, double y_min, double y_max, double z_max) {
             return MapBounds{x_min, x_max, y_min, y_max, z_max};
           }),
           py::arg("x_min") = 0.0, py::arg("x_max") = 100.0, py::arg("y_min") = 0.0, py::arg("y_max") = 100.0,
           py::arg("z_max") = 100.0)
      .def_readwrite("x_min", &MapBounds::x_min)
      .def_readwrite("x_max", &MapBounds::x_max)
      .def_readwrite("y_min", &MapBounds::y_min)
      .def_readwrite("y_max", &MapBounds::y_max)
      .def_readwrite("z_max", &MapBounds::z_max)
      .def("__repr__", [](const MapBounds& b) {
        return "MapBounds(x=[" + number_str(b.x_min) + ", " + number_str(b.x_max) + "], y=[" + number_str(b.y_min) +
               ", " + number_str(b.y_max) + "], z_max=" + number_str(b.z_max) + ")";
      });

  py::class_<VehicleLimits>(m, "VehicleLimits", "The vehicle limits of eq. 13-19.")
      .def(py::init<>())
      .def_readwrite("h_safe", &VehicleLimits::h_safe, "minimum clearance above terrain (m)")
      .def_readwrite("collision_radius", &VehicleLimits::collision_radius,
                     "the vehicle's collision radius (m): the plan keeps it from every zone and "
                     "h_safe plus it from the terrain")
      .def_property_readonly("terrain_clearance", &VehicleLimits::terrain_clearance,
                             "h_safe + collision_radius: what every flown point keeps above the terrain")
      .def_readwrite("theta_max", &VehicleLimits::theta_max, "maximum horizontal turn (rad)")
      .def_readwrite("climb", &VehicleLimits::climb, "alpha(z) = c0 z^2 + c1 z + c2 (eq. 15)")
      .def_readwrite("glide", &VehicleLimits::glide, "beta(z) = c0 z^2 + c1 z + c2 (eq. 16)")
      .def("max_climb", &VehicleLimits::max_climb, py::arg("z"), "alpha(z), max climb slope")
      .def("min_glide", &VehicleLimits::min_glide, py::arg("z"), "beta(z), min glide slope")
      .def("__repr__", [](const VehicleLimits& v) {
        return "VehicleLimits(h_safe=" + number_str(v.h_safe) + ", collision_radius=" + number_str(v.collision_radius) +
               ", theta_max=" + number_str(v.theta_max) + ")";
      });

  py::class_<Scenario>(m, "Scenario", R"doc(
Everything that defines a planning problem of the paper: map bounds, start, goal, terrain,
radars, missiles, no-fly zones, vehicle limits, radar model and objective weights.

List attributes (radars, missiles, no_fly_zones) are returned as copies: assign a new list
to change them, e.g. ``s.radars = s.radars + [Radar([50, 50, 0], 10)]``.
)doc")
      .def(py::init<>())
      .def_readwrite("name", &Scenario::name)
      .def_readwrite("bounds", &Scenario::bounds)
      .def_property(
          "start", [](const Scenario& s) { return hhpso::Vector3(s.start); },
          [](Scenario& s, const py::handle& p) { s.start = to_point(p, "start"); }, "start [x, y, z] (absolute, m)")
      .def_property(
          "goal", [](const Scenario& s) { return hhpso::Vector3(s.goal); },
          [](Scenario& s, const py::handle& p) { s.goal = to_point(p, "goal"); }, "goal [x, y, z] (absolute, m)")
      .def_readwrite("terrain", &Scenario::terrain)
      .def_readwrite("radars", &Scenario::radars)
      .def_readwrite("missiles", &Scenario::missiles)
      .def_readwrite("no_fly_zones", &Scenario::no_fly_zones)
      .def_readwrite("limits", &Scenario::limits)
      .def_readwrite("radar_model", &Scenario::radar_model)
      .def_readwrite("geo", &Scenario::geo,
                     "the geo block of an imported world as JSON text ('' if none; docs/real-worlds.md)")
      .def(
          "zone_sources", [](const Scenario& s) { return hhpso::zone_sources(s.no_fly_zones); },
          "For each of no_fly_zones, the index of the zone in the scenario JSON (the convex pieces of a "
          "non-convex polygon share one).")
      .def_property(
          "weights", [](const Scenario& s) { return s.weights; },
          [](Scenario& s, const py::handle& w) {
            const Array a = as_array(w, "weights");
            if (a.ndim() != 1 || a.shape(0) != 5)
              throw py::value_error("weights must be 5 numbers (w1..w5), got shape " + shape_str(a));
            for (int i = 0; i < 5; ++i) s.weights[static_cast<std::size_t>(i)] = a.at(i);
          },
          "objective weights w1..w5 (eq. 7)")
      .def("validate", &Scenario::validate, "Raise ValueError (InvalidInput) naming the first bad field.")
      .def_static(
          "from_json",
          [](const py::handle& text) {
            const std::string t = to_text(text, "text");
            py::gil_scoped_release release;
            return Scenario::from_json(t);
          },
          py::arg("text"), "Parse and validate a scenario document (format: docs/scenario-format.md).")
      .def_static(
          "load",
          [](const py::object& path) {
            const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
            py::gil_scoped_release release;
            return Scenario::load(p);
          },
          py::arg("path"), "Read and validate a scenario JSON file.")
      .def("to_json", &Scenario::to_json, py::arg("frozen") = false, py::arg("indent") = 2,
           py::call_guard<py::gil_scoped_release>(),
           "Serialize; with frozen=True the terrain is written as its explicit height grid.")
      .def(
          "save",
          [](const Scenario& s, const py::object& path, bool frozen) {
            const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
            py::gil_scoped_release release;
            s.save(p, frozen);
          },
          py::arg("path"), py::arg("frozen") = false, "Write atomically (temporary file, then rename).")
      .def("copy", [](const Scenario& s) { return Scenario(s); })
      .def("__copy__", [](const Scenario& s) { return Scenario(s); })
      .def(
          "__deepcopy__", [](const Scenario& s, py::dict) { return Scenario(s); }, py::arg("memo"))
      .def(py::pickle([](const Scenario& s) { return s.to_json(false, -1); },
                      [](const std::string& text) { return Scenario::from_json(text); }))
      .def("__repr__", [](const Scenario& s) {
        std::ostringstream o;
        o << "Scenario('" << s.name << "', " << s.radars.size() << " radars, " << s.missiles.size() << " missiles, "
          << s.no_fly_zones.size() << " no-fly zones, " << (s.terrain.is_flat() ? "flat" : "rugged") << " terrain)";
        return o.str();
      });

  m.def("write_file_atomically", &hhpso::write_file_atomically, py::arg("path"), py::arg("text"),
        py::call_guard<py::gil_scoped_release>(), "Write text to path whole or not at all (temporary file + rename).");

  py::class_<GeneratorOptions>(m, "GeneratorOptions", "How to draw a random scenario of the paper's kind.")
      .def(py::init([](const py::handle& radars, const py::handle& missiles, const py::handle& no_fly_zones,
                       bool rugged, const py::handle& seed, double threat_range, double start_goal_clearance,
                       const std::string& name) {
             GeneratorOptions o;
             o.radars = static_cast<int>(to_integer(radars, "radars", 0, hhpso::Limits::kMaxRadars));
             o.missiles = static_cast<int>(to_integer(missiles, "missiles", 0, hhpso::Limits::kMaxMissiles));
             o.no_fly_zones =
                 static_cast<int>(to_integer(no_fly_zones, "no_fly_zones", 0, hhpso::Limits::kMaxNoFlyZones));
             o.rugged = rugged;
             if (PyBool_Check(seed.ptr()) || !py::isinstance<py::int_>(seed) || seed < py::int_(0) ||
                 seed > py::int_(std::numeric_limits<std::uint64_t>::max()))
               throw py::value_error("seed must be an integer in [0, 2**64), got " + std::string(py::repr(seed)));
             o.seed = seed.cast<std::uint64_t>();
             o.threat_range = threat_range;
             o.start_goal_clearance = start_goal_clearance;
             o.name = name;
             return o;
           }),
           py::kw_only(), py::arg("radars") = GeneratorOptions{}.radars,
           py::arg("missiles") = GeneratorOptions{}.missiles, py::arg("no_fly_zones") = GeneratorOptions{}.no_fly_zones,
           py::arg("rugged") = GeneratorOptions{}.rugged, py::arg("seed") = GeneratorOptions{}.seed,
           py::arg("threat_range") = GeneratorOptions{}.threat_range,
           py::arg("start_goal_clearance") = GeneratorOptions{}.start_goal_clearance,
           py::arg("name") = GeneratorOptions{}.name)
      .def_readwrite("radars", &GeneratorOptions::radars)
      .def_readwrite("missiles", &GeneratorOptions::missiles)
      .def_readwrite("no_fly_zones", &GeneratorOptions::no_fly_zones)
      .def_readwrite("rugged", &GeneratorOptions::rugged)
      .def_readwrite("seed", &GeneratorOptions::seed)
      .def_readwrite("threat_range", &GeneratorOptions::threat_range)
      .def_readwrite("start_goal_clearance", &GeneratorOptions::start_goal_clearance)
      .def_readwrite("name", &GeneratorOptions::name)
      .def("__repr__", [](const GeneratorOptions& o) {
        std::ostringstream s;
        s << "GeneratorOptions(radars=" << o.radars << ", missiles=" << o.missiles
          << ", no_fly_zones=" << o.no_fly_zones << ", rugged=" << (o.rugged ? "True" : "False") << ", seed=" << o.seed
          << ", name='" << o.name << "')";
        return s.str();
      });

  m.def("generate_scenario", &hhpso::generate_scenario, py::arg("options"), py::call_guard<py::gil_scoped_release>(),
        "Draw a random scenario of the paper's kind; the same options give the same scenario.");
  m.def("paper_scenario_options", &hhpso::paper_scenario_options, py::arg("k"),
        "Generator options of the paper's scenario k (1..4), from fixed seeds.");
}

}  // namespace hhpso_py
