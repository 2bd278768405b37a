// Bindings of hhpso/route_seed.hpp: RouteSeed (coarse routes that seed the swarm where the
// heuristic initialization cannot reach a strict plan).

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.hpp"
#include "hhpso/route_seed.hpp"

namespace hhpso_py {

using hhpso::Problem;
using hhpso::RouteSeed;
using hhpso::Scenario;

void bind_route_seed(py::module_& m) {
  py::class_<RouteSeed>(m, "RouteSeed", R"doc(
The route seeds a world needs (RouteSeed(scenario)). need is "none", "blocked" (ground-to-sky
zones force a detour: a shortest grid path around them, when it leaves the straight line by
more than DETOUR_TRIGGER x |ST|) or "slope" (a descent too steep for the glide limit on the
straight line: sine-bulge detours, left and right, long enough for SLOPE_USES of the limit,
flying the lowest profile at PROFILE_USES of the limits). Climbs are left to the heuristic.
routes are the polylines (k x 3, start to goal); fit(problem) gives their decision control
points (one row each), which the PSO puts in part of its initial swarm (pso.route_share).
)doc")
      .def(py::init<const Scenario&>(), py::arg("scenario"), py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("need",
                             [](const RouteSeed& r) {
                               switch (r.need()) {
                                 case RouteSeed::Need::Blocked: return "blocked";
                                 case RouteSeed::Need::Slope: return "slope";
                                 case RouteSeed::Need::None: break;
                               }
                               return "none";
                             })
      .def_property_readonly("active", &RouteSeed::active)
      .def_property_readonly("routes", &RouteSeed::routes)
      .def_property_readonly("detour", &RouteSeed::detour,
                             "largest distance of the grid route's vertices from the line (m)")
      .def_property_readonly("bends", &RouteSeed::bends)
      .def("control_points", &RouteSeed::control_points, py::arg("given") = 4,
           "decision control points the route's bends call for (never fewer than given)")
      .def("waypoints", &RouteSeed::waypoints, py::arg("given") = 35,
           "waypoints the blocked route calls for (one every ROUTE_SPACING m, never fewer than given)")
      .def("fit", &RouteSeed::fit, py::arg("problem"), "the routes as decision vectors of problem, one row each")
      .def_static("resample", &RouteSeed::resample, py::arg("route"), py::arg("n"))
      .def_readonly_static("DETOUR_TRIGGER", &RouteSeed::kDetourTrigger)
      .def_property_readonly_static("SLOPE_USES",
                                    [](py::object) {
                                      return std::vector<double>(std::begin(RouteSeed::kSlopeUses),
                                                                 std::end(RouteSeed::kSlopeUses));
                                    })
      .def_property_readonly_static("PROFILE_USES",
                                    [](py::object) {
                                      return std::vector<double>(std::begin(RouteSeed::kProfileUses),
                                                                 std::end(RouteSeed::kProfileUses));
                                    })
      .def_readonly_static("CONTROL_PER_BEND", &RouteSeed::kControlPerBend)
      .def_readonly_static("ROUTE_SPACING", &RouteSeed::kRouteSpacing)
      .def_readonly_static("MAX_ROUTE_WAYPOINTS", &RouteSeed::kMaxRouteWaypoints);
}

}  // namespace hhpso_py
