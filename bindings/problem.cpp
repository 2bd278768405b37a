// Bindings of hhpso/problem.hpp: ProblemOptions, Problem (with the batched fitness).

#include "hhpso/problem.hpp"
#include "common.hpp"
#include "option_fields.hpp"

namespace hhpso_py {

using hhpso::Problem;
using hhpso::ProblemOptions;

// None or an empty list: no lead-in; else a (k, 3) array of finite points, k <= the limit.
static hhpso::Points lead_in_option(const py::handle& v) {
  if (v.is_none() || (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v) && py::len(v) == 0))
    return hhpso::Points(0, 3);
  hhpso::Points p = to_points(v, "lead_in", 0);
  ProblemOptions check;
  check.lead_in = p;
  check.validate();
  return p;
}

void bind_problem(py::module_& m) {
  // The sizes from their table (checked as they are set), the lead-in, a matrix, apart.
  py::class_<ProblemOptions> options(
      m, "ProblemOptions", fields_doc<ProblemOptions>("Sizes of the decision problem and its lead-in.").c_str());
  bind_keyword_init_and_repr<ProblemOptions>(options, "ProblemOptions", {"lead_in"}, [](const ProblemOptions& o) {
    return o.lead_in.rows() > 0 ? ", lead_in=<" + std::to_string(o.lead_in.rows()) + " points>" : std::string();
  });
  bind_fields(options, "", FieldSetter::Checked);
  options.def_property(
      "lead_in", [](const ProblemOptions& o) { return hhpso::Points(o.lead_in); },
      [](ProblemOptions& o, const py::handle& v) { o.lead_in = lead_in_option(v); },
      "(k, 3) fixed points flown before the start (k <= LIMITS['max_lead_in']; None or [] for "
      "none): the turn at the start after them joins f5 and g3");

  py::class_<Problem>(m, "Problem", R"doc(
The optimization problem of the paper: the decision vector xi = (p_1 .. p_{m-1}) flattened
point-major (x1, y1, z1, x2, ...), the spline turning [S, xi, T] into waypoints, the search
bounds and the cost model.
)doc")
      .def(py::init([](const hhpso::Scenario& scenario, const ProblemOptions& options) {
             scenario.validate();  // attributes may have been changed from Python
             return std::make_unique<Problem>(scenario, options);
           }),
           py::arg("scenario"), py::arg("options") = ProblemOptions{}, py::call_guard<py::gil_scoped_release>(),
           "Validates the scenario and the options (ValueError naming the bad field).")
      .def_property_readonly(
          "scenario", [](const Problem& p) { return p.scenario(); }, "a copy of the scenario")
      .def_property_readonly("cost", &Problem::cost, py::return_value_policy::reference_internal)
      .def_property_readonly("spline", &Problem::spline, py::return_value_policy::reference_internal)
      .def_property_readonly("options", &Problem::options)
      .def_property_readonly("decision_points", &Problem::decision_points)
      .def_property_readonly("dimension", &Problem::dimension, "3 * decision_points")
      .def_property_readonly(
          "lower", [](const Problem& p) { return Eigen::VectorXd(p.lower()); }, "lower box bound of xi")
      .def_property_readonly(
          "upper", [](const Problem& p) { return Eigen::VectorXd(p.upper()); }, "upper box bound of xi")
      .def(
          "fitness",
          [](const Problem& p, const py::handle& xi, const py::handle& r_obj) {
            Eigen::VectorXd x = to_vector(xi, "xi", p.dimension());
            require_in_world(x.data(), 1, p.dimension(), p.cost().world_box(), "xi");
            const double r = to_penalty(r_obj);
            py::gil_scoped_release release;
            Problem::Workspace ws(p);
            return p.fitness(x.data(), r, ws);
          },
          py::arg("xi"), py::arg("r") = hhpso::kFinalPenalty, "Penalized fitness F + r * CV of one decision vector.")
      .def(
          "fitness_batch",
          [](const Problem& p, const py::handle& X, const py::handle& r_obj) {
            const double r = to_penalty(r_obj);
            const py::ssize_t dim = p.dimension();
            Array a = as_array(X, "X");
            if (a.ndim() != 2 || a.shape(1) != dim)
              throw py::value_error("X must be a (k, " + std::to_string(dim) + ") array, got shape " + shape_str(a));
            const py::ssize_t k = a.shape(0);
            require_finite(a.data(), k, dim, "X");
            require_in_world(a.data(), k, dim, p.cost().world_box(), "X");
            py::array_t<double> out(k);
            const double* in = a.data();
            double* o = out.mutable_data();
            {
              py::gil_scoped_release release;
              Problem::Workspace ws(p);
              for (py::ssize_t i = 0; i < k; ++i) o[i] = p.fitness(in + i * dim, r, ws);
            }
            return out;
          },
          py::arg("X"), py::arg("r") = hhpso::kFinalPenalty,
          "Fitness of each row of X (k, dimension), evaluated in C++ with one workspace and "
          "the GIL released. Returns a (k,) array.")
      .def(
          "evaluate",
          [](const Problem& p, const py::handle& xi, const py::handle& strict_obj) {
            const bool strict = to_flag(strict_obj, "strict");
            Eigen::VectorXd x = to_vector(xi, "xi", p.dimension());
            require_in_world(x.data(), 1, p.dimension(), p.cost().world_box(), "xi");
            py::gil_scoped_release release;
            if (strict) return p.evaluate(x);
            Problem::Workspace ws(p);
            hhpso::Evaluation e;
            p.evaluate(x.data(), ws, e);
            return e;
          },
          py::arg("xi"), py::arg("strict") = true,
          "Breakdown of one decision vector; strict=False skips the segment-level checks.")
      .def(
          "control_polygon",
          [](const Problem& p, const py::handle& xi) { return p.control_polygon(to_vector(xi, "xi", p.dimension())); },
          py::arg("xi"), "[S, xi, T] as an (m + 1, 3) array.")
      .def(
          "waypoints",
          [](const Problem& p, const py::handle& xi) { return p.waypoints(to_vector(xi, "xi", p.dimension())); },
          py::arg("xi"), "The (n, 3) waypoints of one decision vector.")
      .def("__repr__", [](const Problem& p) {
        return "Problem('" + p.scenario().name + "', dimension=" + std::to_string(p.dimension()) +
               ", waypoints=" + std::to_string(p.options().waypoints) + ")";
      });
}

}  // namespace hhpso_py
