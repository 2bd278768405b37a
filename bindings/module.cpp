// pyhhpso._core: one bind_<group>(m) per bindings/<group>.cpp, each mirroring a header.
// To add a group: write bindings/<group>.cpp (CMake globs it), declare bind_<group> in
// common.hpp and call it below.

#include "common.hpp"
#include "hhpso/error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "hhpso C++ core: scenarios, terrain, threats, no-fly zones, B-splines, the cost "
      "model and the optimization problem of the HHPSO paper.";

  // hhpso::InvalidInput -> pyhhpso.InvalidInput, a ValueError subclass.
  py::register_exception<hhpso::InvalidInput>(m, "InvalidInput", PyExc_ValueError);

  using namespace hhpso_py;
  bind_limits(m);
  bind_terrain(m);
  bind_threats(m);
  bind_no_fly_zone(m);
  bind_scenario(m);
  bind_bspline(m);
  bind_collision(m);
  bind_certification(m);
  bind_cost(m);
  bind_violations(m);
  bind_problem(m);
  bind_auto_size(m);
  bind_route_seed(m);
  bind_planner(m);
  bind_trajectory(m);
  bind_lcm(m);
  bind_sim(m);
  bind_isa(m);
}
