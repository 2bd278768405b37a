// Bindings of hhpso/no_fly_zone.hpp: NoFlyZone.

#include "hhpso/no_fly_zone.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::NoFlyZone;

static const char* shape_name(NoFlyZone::Shape s) {
  switch (s) {
    case NoFlyZone::Shape::Box: return "box";
    case NoFlyZone::Shape::Cylinder: return "cylinder";
    case NoFlyZone::Shape::Polygon: return "polygon";
  }
  return "?";
}

/// A footprint's vertices, any (k, 2) array-like, as the core's matrix.
static Eigen::MatrixX2d footprint(const py::handle& vertices) {
  Array a = as_matrix(vertices, "vertices", 2, 0);
  Eigen::MatrixX2d v(a.shape(0), 2);
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    v(i, 0) = a.at(i, 0);
    v(i, 1) = a.at(i, 1);
  }
  return v;
}

void bind_no_fly_zone(py::module_& m) {
  py::class_<NoFlyZone> zone(m, "NoFlyZone", R"doc(
A no-fly zone (eq. 3): a vertical prism over a box, circle or convex-polygon footprint,
between z_min and z_max (by default from below any ground to above any flight). A non-convex
polygon is several zones, its convex pieces (polygon_pieces).
)doc");

  py::enum_<NoFlyZone::Shape>(zone, "Shape")
      .value("Box", NoFlyZone::Shape::Box)
      .value("Cylinder", NoFlyZone::Shape::Cylinder)
      .value("Polygon", NoFlyZone::Shape::Polygon);

  zone.attr("DEFAULT_Z_MIN") = NoFlyZone::kDefaultZMin;
  zone.attr("DEFAULT_Z_MAX") = NoFlyZone::kDefaultZMax;

  zone.def_static("box", &NoFlyZone::box, py::arg("cx"), py::arg("cy"), py::arg("length"), py::arg("width"),
                  py::arg("yaw") = 0.0, py::arg("z_min") = NoFlyZone::kDefaultZMin,
                  py::arg("z_max") = NoFlyZone::kDefaultZMax,
                  "Box footprint centred at (cx, cy), `length` along the yaw direction "
                  "(radians), `width` across it.")
      .def_static("cylinder", &NoFlyZone::cylinder, py::arg("cx"), py::arg("cy"), py::arg("radius"),
                  py::arg("z_min") = NoFlyZone::kDefaultZMin, py::arg("z_max") = NoFlyZone::kDefaultZMax)
      .def_static(
          "polygon",
          [](const py::handle& vertices, double z_min, double z_max) {
            return NoFlyZone::polygon(footprint(vertices), z_min, z_max);
          },
          py::arg("vertices"), py::arg("z_min") = NoFlyZone::kDefaultZMin, py::arg("z_max") = NoFlyZone::kDefaultZMax,
          "Convex polygon footprint, vertices (k, 2) in either winding.")
      .def_static(
          "polygon_pieces",
          [](const py::handle& vertices, double z_min, double z_max) {
            return NoFlyZone::polygon_pieces(footprint(vertices), z_min, z_max);
          },
          py::arg("vertices"), py::arg("z_min") = NoFlyZone::kDefaultZMin, py::arg("z_max") = NoFlyZone::kDefaultZMax,
          "Any simple polygon footprint, vertices (k, 2) in either winding: [one zone] if convex, else "
          "its convex pieces, whose union is exactly the polygon (ValueError if self-intersecting).")
      .def(
          "contains",
          [](const NoFlyZone& z, const py::handle& p) {
            Array a = as_array(p, "point");
            if (a.ndim() == 1) return py::object(py::bool_(z.contains(to_point(p, "point"))));
            hhpso::Points pts = to_points(p, "points", 0);
            py::array_t<bool> out(pts.rows());
            auto o = out.mutable_unchecked<1>();
            for (Eigen::Index i = 0; i < pts.rows(); ++i) o(i) = z.contains(pts.row(i).transpose());
            return py::object(out);
          },
          py::arg("p"), "Whether a point [x, y, z] is inside (boundary counts); (k, 3) gives a bool array.")
      .def("contains_xy", &NoFlyZone::contains_xy, py::arg("x"), py::arg("y"))
      .def_property_readonly("shape", &NoFlyZone::shape)
      .def_property_readonly(
          "shape_name", [](const NoFlyZone& z) { return std::string(shape_name(z.shape())); },
          "'box', 'cylinder' or 'polygon'")
      .def_property_readonly("center", &NoFlyZone::center)
      .def_property_readonly("length", &NoFlyZone::length)
      .def_property_readonly("width", &NoFlyZone::width)
      .def_property_readonly("yaw", &NoFlyZone::yaw, "radians")
      .def_property_readonly("radius", &NoFlyZone::radius, "cylinder radius")
      .def_property_readonly("z_min", &NoFlyZone::z_min)
      .def_property_readonly("z_max", &NoFlyZone::z_max)
      .def_property_readonly(
          "vertices", [](const NoFlyZone& z) { return Eigen::MatrixX2d(z.vertices()); },
          "footprint vertices (k, 2), counter-clockwise (cylinder: empty)")
      .def("outline", &NoFlyZone::outline, "Footprint outline (k, 2) for drawing.")
      .def_property_readonly("is_piece", &NoFlyZone::is_piece,
                             "whether this zone is a convex piece of a non-convex polygon")
      .def_property_readonly(
          "whole_vertices", [](const NoFlyZone& z) { return Eigen::MatrixX2d(z.whole_vertices()); },
          "the outline (k, 2) of the polygon this zone is a piece of, counter-clockwise; else vertices")
      .def_property_readonly("circumradius", &NoFlyZone::circumradius)
      .def("area", &NoFlyZone::area, "Footprint area (m^2).")
      .def_property_readonly("lower", &NoFlyZone::lower, "footprint bounding box, lower corner")
      .def_property_readonly("upper", &NoFlyZone::upper, "footprint bounding box, upper corner")
      .def("__repr__", [](const NoFlyZone& z) {
        std::ostringstream s;
        s << "NoFlyZone(" << shape_name(z.shape()) << ", center=[" << z.center().x() << ", " << z.center().y() << "]";
        if (z.shape() == NoFlyZone::Shape::Box)
          s << ", size=[" << z.length() << ", " << z.width() << "], yaw=" << z.yaw();
        else if (z.shape() == NoFlyZone::Shape::Cylinder) s << ", radius=" << z.radius();
        else s << ", " << z.vertices().rows() << " vertices";
        s << ")";
        return s.str();
      });
}

}  // namespace hhpso_py
