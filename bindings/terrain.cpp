// Bindings of hhpso/terrain.hpp: PerlinLayer, Terrain.

#include "hhpso/terrain.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::PerlinLayer;
using hhpso::Terrain;

void bind_terrain(py::module_& m) {
  py::class_<PerlinLayer>(m, "PerlinLayer", "One octave of Perlin noise.")
      .def(py::init([](double frequency, double amplitude) { return PerlinLayer{frequency, amplitude}; }),
           py::arg("frequency"), py::arg("amplitude"))
      .def_readwrite("frequency", &PerlinLayer::frequency, "cycles per metre")
      .def_readwrite("amplitude", &PerlinLayer::amplitude, "metres")
      .def("__repr__", [](const PerlinLayer& l) {
        return "PerlinLayer(frequency=" + number_str(l.frequency) + ", amplitude=" + number_str(l.amplitude) + ")";
      });

  py::class_<Terrain> terrain(m, "Terrain", R"doc(
A height grid over the map, read with linear interpolation on triangles.

Node (k, l) sits at x = x0 + l*spacing, y = y0 + k*spacing; each cell is split by the
diagonal from (x_l, y_k) to (x_{l+1}, y_{k+1}); points outside are clamped to the border.
)doc");

  py::enum_<Terrain::Source>(terrain, "Source")
      .value("Flat", Terrain::Source::Flat)
      .value("Perlin", Terrain::Source::Perlin)
      .value("Grid", Terrain::Source::Grid);

  terrain.def(py::init<>())
      .def_static("flat", &Terrain::flat, py::arg("x0"), py::arg("y0"), py::arg("width"), py::arg("depth"),
                  py::arg("spacing") = 1.0, "Flat ground at z = 0 over [x0, x0 + width] x [y0, y0 + depth].")
      .def_static("perlin", &Terrain::perlin, py::arg("x0"), py::arg("y0"), py::arg("width"), py::arg("depth"),
                  py::arg("spacing"), py::arg("layers"), py::arg("seed"), py::call_guard<py::gil_scoped_release>(),
                  "Sum of Perlin layers from a seed, shifted so the lowest node is at 0.")
      .def_static(
          "from_grid",
          [](double x0, double y0, double spacing, const py::handle& heights) {
            Array a = as_array(heights, "heights");
            if (a.ndim() != 2)
              throw py::value_error("heights must be a 2-D array (rows along y), got shape " + shape_str(a));
            require_finite(a.data(), a.shape(0), a.shape(1), "heights");
            Eigen::MatrixXd h(a.shape(0), a.shape(1));
            for (py::ssize_t k = 0; k < a.shape(0); ++k)
              for (py::ssize_t l = 0; l < a.shape(1); ++l) h(k, l) = a.at(k, l);
            return Terrain::grid(x0, y0, spacing, std::move(h));
          },
          py::arg("x0"), py::arg("y0"), py::arg("spacing"), py::arg("heights"),
          "An explicit grid: `heights[k][l]` at y = y0 + k*spacing, x = x0 + l*spacing "
          "(C++ Terrain::grid; the name grid is the height-grid property here).")
      .def(
          "height",
          [](const Terrain& t, const py::handle& x, const py::handle& y) {
            const double lim = hhpso::Limits::kMaxCoordinate;
            return t.height(to_real(x, "x", -lim, lim), to_real(y, "y", -lim, lim));
          },
          py::arg("x"), py::arg("y"), "Height at (x, y) by triangle interpolation.")
      .def(
          "heights",
          [](const Terrain& t, const py::handle& points) {
            Array a = as_array(points, "points");
            if (a.ndim() != 2 || (a.shape(1) != 2 && a.shape(1) != 3))
              throw py::value_error("points must be a (k, 3) or (k, 2) array, got shape " + shape_str(a));
            const py::ssize_t k = a.shape(0), c = a.shape(1);
            require_finite(a.data(), k, c, "points");
            hhpso::Points p = hhpso::Points::Zero(k, 3);
            const double* d = a.data();
            for (py::ssize_t i = 0; i < k; ++i) {
              p(i, 0) = d[i * c];
              p(i, 1) = d[i * c + 1];
            }
            Eigen::VectorXd h;
            {
              py::gil_scoped_release release;
              h = t.heights(p);
            }
            return h;
          },
          py::arg("points"), "Heights under many points ((k, 3) or (k, 2); z is ignored).")
      .def(
          "min_clearance_along",
          [](const Terrain& t, const py::handle& a, const py::handle& b) {
            return t.min_clearance_along(to_point(a, "a"), to_point(b, "b"));
          },
          py::arg("a"), py::arg("b"), "Lowest clearance z - height along the straight segment a -> b (exact).")
      .def_property_readonly("source", &Terrain::source)
      .def_property_readonly("is_flat", &Terrain::is_flat)
      .def_property_readonly("x0", &Terrain::x0)
      .def_property_readonly("y0", &Terrain::y0)
      .def_property_readonly("spacing", &Terrain::spacing)
      .def_property_readonly("width", &Terrain::width)
      .def_property_readonly("depth", &Terrain::depth)
      .def_property_readonly("rows", &Terrain::rows, "nodes along y")
      .def_property_readonly("cols", &Terrain::cols, "nodes along x")
      .def_property_readonly(
          "grid", [](const Terrain& t) { return Eigen::MatrixXd(t.grid()); },
          "The height grid (rows along y, cols along x), a copy.")
      .def_property_readonly(
          "xs",
          [](const Terrain& t) {
            return Eigen::VectorXd(Eigen::VectorXd::LinSpaced(t.cols(), 0.0, static_cast<double>(t.cols() - 1)) *
                                       t.spacing() +
                                   Eigen::VectorXd::Constant(t.cols(), t.x0()));
          },
          "x of each grid column")
      .def_property_readonly(
          "ys",
          [](const Terrain& t) {
            return Eigen::VectorXd(Eigen::VectorXd::LinSpaced(t.rows(), 0.0, static_cast<double>(t.rows() - 1)) *
                                       t.spacing() +
                                   Eigen::VectorXd::Constant(t.rows(), t.y0()));
          },
          "y of each grid row")
      .def_property_readonly("min_height", &Terrain::min_height)
      .def_property_readonly("max_height", &Terrain::max_height)
      .def_property_readonly("max_rise_x", &Terrain::max_rise_x,
                             "largest height difference between neighbouring nodes along x (m)")
      .def_property_readonly("max_rise_y", &Terrain::max_rise_y,
                             "largest height difference between neighbouring nodes along y (m)")
      .def_property_readonly("layers", &Terrain::layers)
      .def_property_readonly("seed", &Terrain::seed)
      .def("__repr__", [](const Terrain& t) {
        const char* src = t.source() == Terrain::Source::Flat     ? "flat"
                          : t.source() == Terrain::Source::Perlin ? "perlin"
                                                                  : "grid";
        std::ostringstream s;
        s << "Terrain(" << src << ", " << t.cols() << "x" << t.rows() << " nodes, spacing " << t.spacing()
          << ", heights " << t.min_height() << ".." << t.max_height() << ")";
        return s.str();
      });
}

}  // namespace hhpso_py
