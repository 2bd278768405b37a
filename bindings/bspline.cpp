// Bindings of hhpso/bspline.hpp: BSpline.

#include "hhpso/bspline.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::BSpline;

void bind_bspline(py::module_& m) {
  py::class_<BSpline>(m, "BSpline", R"doc(
A clamped uniform cubic B-spline with `control_points` control points sampled at
`waypoints` parameters t_i = i / (n - 1): waypoints = basis @ control.
)doc")
      .def(py::init([](const py::handle& control_points, const py::handle& waypoints) {
             return BSpline(static_cast<int>(
                                to_integer(control_points, "control_points", 1, hhpso::Limits::kMaxControlPoints + 2)),
                            static_cast<int>(to_integer(waypoints, "waypoints", 1, hhpso::Limits::kMaxWaypoints)));
           }),
           py::arg("control_points"), py::arg("waypoints"))
      .def_property_readonly_static("DEGREE", [](const py::object&) { return BSpline::kDegree; })
      .def_property_readonly("control_points", &BSpline::control_points, "number of control points m + 1")
      .def_property_readonly("waypoints", &BSpline::waypoints, "number of waypoints n")
      .def_property_readonly(
          "basis", [](const BSpline& b) { return Eigen::MatrixXd(b.basis()); }, "the basis matrix B (n, m + 1)")
      .def_property_readonly(
          "knots", [](const BSpline& b) { return Eigen::VectorXd(b.knots()); },
          "the clamped uniform knot vector (m + 5 knots)")
      .def(
          "evaluate",
          [](const BSpline& b, const py::handle& control) {
            hhpso::Points c = to_points(control, "control", 0);
            if (c.rows() != b.control_points())
              throw py::value_error("control must be a (" + std::to_string(b.control_points()) + ", 3) array, got " +
                                    std::to_string(c.rows()) + " rows");
            py::gil_scoped_release release;
            return b.evaluate(c);
          },
          py::arg("control"), "Waypoints (n, 3) of a control polygon (m + 1, 3).")
      .def(
          "derivatives",
          [](const BSpline& b, const py::handle& control, const py::handle& u, int order) {
            hhpso::Points c = to_points(control, "control", 0);
            if (c.rows() != b.control_points())
              throw py::value_error("control must be a (" + std::to_string(b.control_points()) + ", 3) array, got " +
                                    std::to_string(c.rows()) + " rows");
            Array a = as_array(u, "u");
            require_finite(a.data(), 1, a.size(), "u", false);
            if (order < 0 || order > BSpline::kDegree)
              throw py::value_error("order must be in 0..3, got " + std::to_string(order));
            hhpso::Points out(a.size(), 3);
            double buf[12];
            for (py::ssize_t i = 0; i < a.size(); ++i) {
              b.derivatives(c.data(), a.data()[i], order, buf);
              for (int d = 0; d < 3; ++d) out(i, d) = buf[3 * order + d];
            }
            return out;
          },
          py::arg("control"), py::arg("u"), py::arg("order") = 0,
          "The order-th derivative (0..3) with respect to the parameter of the curve of "
          "`control` at each parameter in `u` (clamped to [0, 1]): an (len(u), 3) array.")
      .def_static("basis_function", &BSpline::basis_function, py::arg("knots"), py::arg("j"), py::arg("k"),
                  py::arg("t"), "Cox-de Boor value of basis function j of degree k at t (0/0 = 0).")
      .def("__repr__", [](const BSpline& b) {
        return "BSpline(control_points=" + std::to_string(b.control_points()) +
               ", waypoints=" + std::to_string(b.waypoints()) + ")";
      });
}

}  // namespace hhpso_py
