// Bindings of hhpso/certification.hpp (Certification, Certifier, certify: FCL's check of a
// plan) and of hhpso/zone_clearance.hpp (zone_distance, what it is checked against).

#include "hhpso/certification.hpp"
#include "common.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/zone_clearance.hpp"

namespace hhpso_py {

using hhpso::Certification;
using hhpso::Certifier;

void bind_certification(py::module_& m) {
  py::class_<Certification>(m, "Certification", R"doc(
FCL's check of a flown polyline (docs/model.md, "Certification"): certified when every
segment, as a capsule of the vehicle's collision radius, is clear of every zone and of the
terrain's triangle mesh; the smallest Euclidean distances to a zone (inf without zones;
nearest_zone its index in the scenario file) and to the terrain's surface.
)doc")
      .def(py::init<>())
      .def_readonly("certified", &Certification::certified)
      .def_readonly("zone_clearance", &Certification::zone_clearance)
      .def_readonly("nearest_zone", &Certification::nearest_zone)
      .def_readonly("terrain_clearance", &Certification::terrain_clearance)
      .def("__repr__", [](const Certification& c) {
        return std::string("Certification(certified=") + (c.certified ? "True" : "False") +
               ", zone_clearance=" + number_str(c.zone_clearance) + ", nearest_zone=" + std::to_string(c.nearest_zone) +
               ", terrain_clearance=" + number_str(c.terrain_clearance) + ")";
      });
  m.attr("CERTIFICATION_TOLERANCE") = hhpso::kCertificationTolerance;

  py::class_<Certifier>(m, "Certifier", R"doc(
FCL certification of plans on one scenario: its zones as FCL prisms and its terrain as
triangles (FCL's capsule-triangle distance where exact bounds cannot rule a triangle out).
)doc")
      .def(py::init<const hhpso::Scenario&>(), py::arg("scenario"), py::call_guard<py::gil_scoped_release>())
      .def(
          "certify",
          [](const Certifier& c, const py::handle& polyline) {
            hhpso::Points p = to_points(polyline, "polyline", 2);
            py::gil_scoped_release release;
            return c.certify(p);
          },
          py::arg("polyline"), "Certify the flown polyline (n, 3).")
      .def(
          "zone_distance",
          [](const Certifier& c, const py::handle& a, const py::handle& b) {
            int zone = -1;
            const double d = c.zone_distance(to_point(a, "a"), to_point(b, "b"), &zone);
            return py::make_tuple(d, zone);
          },
          py::arg("a"), py::arg("b"),
          "FCL's distance from segment a -> b to the nearest zone, and that zone's index (inf, -1 without zones).")
      .def(
          "terrain_distance",
          [](const Certifier& c, const py::handle& a, const py::handle& b) {
            return c.terrain_distance(to_point(a, "a"), to_point(b, "b"));
          },
          py::arg("a"), py::arg("b"), "FCL's distance from segment a -> b to the terrain's surface.")
      .def_property_readonly("terrain_triangles", &Certifier::terrain_triangles,
                             "triangles of the terrain's surface (grid and skirts)");
  m.def(
      "zone_distance",
      [](const hhpso::NoFlyZone& zone, const py::handle& a, const py::handle& b) {
        return hhpso::zone_distance(zone, to_point(a, "a"), to_point(b, "b"));
      },
      py::arg("zone"), py::arg("a"), py::arg("b"),
      "The exact Euclidean distance from segment a -> b to the zone's prism (the strict check's, "
      "hhpso/zone_clearance.hpp).");
  m.def(
      "certify",
      [](const hhpso::Scenario& s, const py::handle& polyline) {
        hhpso::Points p = to_points(polyline, "polyline", 2);
        py::gil_scoped_release release;
        return hhpso::certify(s, p);
      },
      py::arg("scenario"), py::arg("polyline"), "FCL's certification of a flown polyline on the scenario.");
}

}  // namespace hhpso_py
