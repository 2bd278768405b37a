// Bindings of hhpso/threats.hpp: RadarModel, Radar, Missile and the probabilities of eq. 1-2.

#include "common.hpp"
#include "hhpso/threats.hpp"

namespace hhpso_py {

using hhpso::Missile;
using hhpso::Radar;
using hhpso::RadarModel;

template <class Site>
static void bind_site(py::module_& m, const char* name, const char* doc) {
  py::class_<Site>(m, name, doc)
      .def(py::init([](const py::handle& position, double range) {
             Site s;
             s.position = to_point(position, "position");
             s.range = range;
             return s;
           }),
           py::arg("position"), py::arg("range") = 10.0)
      .def_property(
          "position", [](const Site& s) { return hhpso::Vector3(s.position); },
          [](Site& s, const py::handle& p) { s.position = to_point(p, "position"); },
          "site centre [x, y, z] (m)")
      .def_readwrite("range", &Site::range, "range R (m)")
      .def("__repr__", [name](const Site& s) {
        return std::string(name) + "(position=[" + number_str(s.position.x()) + ", " +
               number_str(s.position.y()) + ", " + number_str(s.position.z()) +
               "], range=" + number_str(s.range) + ")";
      });
}

void bind_threats(py::module_& m) {
  py::class_<RadarModel>(m, "RadarModel", "Radar parameters of eq. 1 (sigma in m^2).")
      .def(py::init([](double sigma, double zeta1, double zeta2) {
             return RadarModel{sigma, zeta1, zeta2};
           }),
           py::arg("sigma") = RadarModel{}.sigma, py::arg("zeta1") = RadarModel{}.zeta1,
           py::arg("zeta2") = RadarModel{}.zeta2)
      .def_readwrite("sigma", &RadarModel::sigma, "radar cross-section (m^2)")
      .def_readwrite("zeta1", &RadarModel::zeta1)
      .def_readwrite("zeta2", &RadarModel::zeta2)
      .def("__repr__", [](const RadarModel& r) {
        return "RadarModel(sigma=" + number_str(r.sigma) + ", zeta1=" + number_str(r.zeta1) +
               ", zeta2=" + number_str(r.zeta2) + ")";
      });

  bind_site<Radar>(m, "Radar", "A ground radar site (eq. 1).");
  bind_site<Missile>(m, "Missile", "A ground missile site (eq. 2).");

  m.def("radar_probability",
        py::vectorize([](double d, double range, RadarModel model) {
          return hhpso::radar_probability(d, range, model);
        }),
        py::arg("d"), py::arg("range"), py::arg("model") = RadarModel{},
        "Eq. 1: detection probability at 3-D distance d (vectorized over d and range).");
  m.def("missile_probability",
        py::vectorize([](double d, double range) { return hhpso::missile_probability(d, range); }),
        py::arg("d"), py::arg("range"),
        "Eq. 2: kill probability at 3-D distance d (vectorized over d and range).");
}

}  // namespace hhpso_py
