// Bindings of hhpso/collision.hpp: CollisionWorld (FCL).

#include "hhpso/collision.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::CollisionWorld;

void bind_collision(py::module_& m) {
  py::class_<CollisionWorld>(m, "CollisionWorld", R"doc(
The no-fly zones as FCL collision objects in a broad-phase manager; exact point, segment
and polyline queries. Indices refer to the zone list it was built from; -1 means none.
)doc")
      .def(py::init<const std::vector<hhpso::NoFlyZone>&>(), py::arg("zones"))
      .def("__len__", &CollisionWorld::size)
      .def_property_readonly("size", &CollisionWorld::size)
      .def(
          "zone_containing",
          [](const CollisionWorld& w, const py::handle& p) { return w.zone_containing(to_point(p, "p")); },
          py::arg("p"), "Index of a zone holding point p, or -1.")
      .def(
          "zone_hit_by_segment",
          [](const CollisionWorld& w, const py::handle& a, const py::handle& b, double radius) {
            hhpso::Vector3 pa = to_point(a, "a"), pb = to_point(b, "b");
            py::gil_scoped_release release;
            return w.zone_hit_by_segment(pa, pb, radius);
          },
          py::arg("a"), py::arg("b"), py::arg("radius") = 0.0,
          "Index of a zone that the segment a -> b (a capsule of this radius) touches, or -1.")
      .def(
          "first_segment_hit",
          [](const CollisionWorld& w, const py::handle& polyline, double radius) {
            hhpso::Points p = to_points(polyline, "polyline", 2);
            py::gil_scoped_release release;
            return w.first_segment_hit(p, radius);
          },
          py::arg("polyline"), py::arg("radius") = 0.0,
          "Index of the first polyline segment that touches a zone, or -1.");
}

}  // namespace hhpso_py
