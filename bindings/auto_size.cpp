// Bindings of hhpso/auto_size.hpp: AutoSize (the world's scale and the sizes it asks for).

#include "hhpso/auto_size.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::AutoSize;
using hhpso::ProblemOptions;
using hhpso::Scenario;

void bind_auto_size(py::module_& m) {
  py::class_<AutoSize::Scale>(m, "AutoSizeScale", R"doc(
What the auto-sizing reads from a world: path_length (a lower bound on a feasible path's
length, lengthened when the slope limits forbid the straight line), required_horizontal
(the horizontal length the slope limits need, 0 if none), straight_horizontal, zone_width
(the narrowest no-fly zone footprint; inf without zones) and terrain_feature (2 pi
rms(h - mean) / rms(|grad h|); inf for flat ground).
)doc")
      .def_readonly("path_length", &AutoSize::Scale::path_length)
      .def_readonly("required_horizontal", &AutoSize::Scale::required_horizontal)
      .def_readonly("straight_horizontal", &AutoSize::Scale::straight_horizontal)
      .def_readonly("zone_width", &AutoSize::Scale::zone_width)
      .def_readonly("terrain_feature", &AutoSize::Scale::terrain_feature);

  py::class_<AutoSize>(m, "AutoSize", R"doc(
The waypoint count that follows the world: enough waypoints that no segment of a plausible
path is longer than ZONE_FRACTION x the narrowest zone nor TERRAIN_FRACTION x the terrain's
feature size (at most MAX_WAYPOINTS). The paper's scenarios get the paper's 35.
)doc")
      .def_readonly_static("ZONE_FRACTION", &AutoSize::kZoneFraction)
      .def_readonly_static("TERRAIN_FRACTION", &AutoSize::kTerrainFraction)
      .def_readonly_static("MAX_WAYPOINTS", &AutoSize::kMaxWaypoints)
      .def_static("scale", &AutoSize::scale, py::arg("scenario"), "The world's scale as the sizing reads it.")
      .def_static("waypoints", &AutoSize::waypoints, py::arg("scale"), py::arg("floor") = 35,
                  "Waypoints for scale, never fewer than floor.")
      .def_static("sized", &AutoSize::sized, py::arg("scenario"), py::arg("base") = ProblemOptions{},
                  "base with its waypoints raised to what scenario needs.");
}

}  // namespace hhpso_py
