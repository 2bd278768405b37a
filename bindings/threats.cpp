// Bindings of hhpso/threats.hpp: RadarModel, Radar, Missile and the probabilities of eq. 1-2.

#include "hhpso/threats.hpp"
#include "common.hpp"
#include "hhpso/error.hpp"

namespace hhpso_py {

using hhpso::Missile;
using hhpso::Radar;
using hhpso::RadarModel;

/// A range R: finite, > 0, and small enough that R^4 cannot overflow.
static double site_range(const py::handle& r) {
  const double v = to_real(r, "range", 0.0, hhpso::Limits::kMaxCoordinate);
  if (!(v > 0)) throw py::value_error("range must be > 0, got " + number_str(v));
  return v;
}

/// A distance d for the probability functions: finite, >= 0 (beyond any range it gives 0).
static void check_distance(double d, double range) {
  if (!(d >= 0) || !std::isfinite(d)) throw hhpso::InvalidInput("d must be finite and >= 0, got " + number_str(d));
  if (!(range > 0) || !(range <= hhpso::Limits::kMaxCoordinate))
    throw hhpso::InvalidInput("range must be in (0, 1e10], got " + number_str(range));
}

template <class Site>
static void bind_site(py::module_& m, const char* name, const char* doc) {
  py::class_<Site>(m, name, doc)
      .def(py::init([](const py::handle& position, const py::handle& range) {
             Site s;
             s.position = to_point(position, "position");
             s.range = site_range(range);
             return s;
           }),
           py::arg("position"), py::arg("range") = 10.0)
      .def_property(
          "position", [](const Site& s) { return hhpso::Vector3(s.position); },
          [](Site& s, const py::handle& p) { s.position = to_point(p, "position"); }, "site centre [x, y, z] (m)")
      .def_property(
          "range", [](const Site& s) { return s.range; }, [](Site& s, const py::handle& r) { s.range = site_range(r); },
          "range R (m)")
      .def("__repr__", [name](const Site& s) {
        return std::string(name) + "(position=[" + number_str(s.position.x()) + ", " + number_str(s.position.y()) +
               ", " + number_str(s.position.z()) + "], range=" + number_str(s.range) + ")";
      });
}

void bind_threats(py::module_& m) {
  py::class_<RadarModel>(m, "RadarModel", "Radar parameters of eq. 1 (sigma in m^2).")
      .def(py::init([](double sigma, double zeta1, double zeta2) { return RadarModel{sigma, zeta1, zeta2}; }),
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

  m.def("radar_probability", py::vectorize([](double d, double range, RadarModel model) {
          check_distance(d, range);
          if (!(model.sigma >= hhpso::Limits::kMinSigma && model.sigma <= hhpso::Limits::kMaxSigma) ||
              !(model.zeta1 > 0 && model.zeta1 <= hhpso::Limits::kMaxZeta1) ||
              !(model.zeta2 >= 0 && model.zeta2 <= hhpso::Limits::kMaxZeta2))
            throw hhpso::InvalidInput("model must have sigma in [1e-12, 1e12], zeta1 in (0, 4], zeta2 in [0, 1e12]");
          return hhpso::radar_probability(std::min(d, 2 * range), range, model);
        }),
        py::arg("d"), py::arg("range"), py::arg("model") = RadarModel{},
        "Eq. 1: detection probability at 3-D distance d (vectorized over d and range).");
  m.def("missile_probability", py::vectorize([](double d, double range) {
          check_distance(d, range);
          return hhpso::missile_probability(std::min(d, 2 * range), range);
        }),
        py::arg("d"), py::arg("range"), "Eq. 2: kill probability at 3-D distance d (vectorized over d and range).");
}

}  // namespace hhpso_py
