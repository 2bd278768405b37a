// Bindings of the planner headers (optimizers/registry.hpp, planner_options.hpp,
// planner.hpp, search.hpp, result.hpp): every options struct from its field table
// (option_fields.hpp), the baselines' through the registry's list, PlannerOptions, Result,
// plan().

#include "common.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"
#include "option_fields.hpp"

namespace hhpso_py {

using hhpso::ConstraintMargins;
using hhpso::PlannerOptions;
using hhpso::PsoOptions;
using hhpso::RefineOptions;
using hhpso::ResolutionOptions;
using hhpso::Result;

void bind_planner(py::module_& m) {
  bind_options<ConstraintMargins>(m, "ConstraintMargins", "margins", R"doc(
Constraint margins used during the search only (results are always evaluated on the
scenario as given).
)doc")
      .def("any", &ConstraintMargins::any);

  py::class_<hhpso::CancelToken, std::shared_ptr<hhpso::CancelToken>>(m, "CancelToken", R"doc(
A flag that stops a plan from another thread: set it as PlannerOptions.cancel and call
cancel(); plan() then raises Cancelled within about one iteration. pyhhpso.plan() uses one
of its own so that Ctrl-C stops a plan (KeyboardInterrupt).
)doc")
      .def(py::init<>())
      .def("cancel", &hhpso::CancelToken::cancel)
      .def_property_readonly("cancelled", &hhpso::CancelToken::cancelled);
  py::register_exception<hhpso::Cancelled>(m, "Cancelled", PyExc_RuntimeError);

  bind_options<PsoOptions>(m, "PsoOptions", "pso", R"doc(
Settings of the PSO loop behind hhpso, heuristic-pso and hybrid-pso (Table 1 defaults:
w = 1, c1 = c2 = 1.5, Cauchy scale 2, injection decay 0.9). heuristic_init,
penalty_schedule, mutation and injection are None (decided by the algorithm) or a bool that
overrides it; first_injection None means half the swarm.
)doc");

  bind_options<RefineOptions>(m, "RefineOptions", "refine", R"doc(
The local refinement each run ends with (a CMA-ES from the run's plan on the batch
evaluation that never returns a plan less strict than its start; off in
PlannerOptions.paper()). Under a time or evaluation budget it runs until it converges.
)doc");

  bind_options<ResolutionOptions>(m, "ResolutionOptions", "resolution", R"doc(
The refinement's finer resolutions: after a run's refinement its control polygon is doubled
by knot insertion (the same curve, 4 -> 7 -> 13 decision control points) and refined again,
up to doublings times (under a budget each runs until it converges).
)doc");

  // One options class per line of HHPSO_OPTIMIZERS (hhpso/optimizers/algorithms.hpp).
#define HHPSO_BIND_OPTIONS(Class, name, description)              \
  bind_options<hhpso::Class::Options>(m, #Class "Options", #name, \
                                      std::string("Settings of '" #name "' (") + description + ").");
  HHPSO_OPTIMIZERS(HHPSO_BIND_OPTIONS)
#undef HHPSO_BIND_OPTIONS

  py::class_<PlannerOptions> planner(m, "PlannerOptions",
                                     fields_doc<PlannerOptions>(R"doc(
Options of plan(): the settings every algorithm shares (particles = population size,
iterations, problem sizes, seed, time budget, restarts, threads, bounds handling and the
search layer's strict machinery), and one nested options object per options family
(OPTION_FIELDS lists each family's fields). Defaults are the paper's settings (30
particles, 25 iterations, 35 waypoints) plus the measured choices the paper leaves open and
hhpso's strict-success improvements; PlannerOptions.paper() turns the improvements off.
`algorithm` is one of algorithm_names(); `bounds` is "clamp", "reflect" or "random".
)doc")
                                         .c_str());
  planner.def(py::init<>())
      .def_static(
          "paper",
          [](const std::string& algorithm) {
            hhpso::find_optimizer(algorithm);
            return PlannerOptions::paper(algorithm);
          },
          py::arg("algorithm") = "hhpso",
          "The paper-exact configuration: no margins, pure penalty comparisons, no "
          "segment checks, no archives, no repair, no refinement, no clearance floor, "
          "no velocity clamp.")
      .def_property(
          "algorithm", [](const PlannerOptions& o) { return o.algorithm; },
          [](PlannerOptions& o, const std::string& name) {
            hhpso::find_optimizer(name);
            o.algorithm = name;
          },
          "the algorithm's name, one of algorithm_names()")
      .def_readwrite("problem", &PlannerOptions::problem, "the sizes: waypoints, control_points")
      .def_property(
          "seed", [](const PlannerOptions& o) { return o.seed; },
          [](PlannerOptions& o, const py::object& seed) { o.seed = as_seed(seed, "seed"); },
          "the run's seed, an integer in [0, 2**64)")
      .def("sized_problem", &PlannerOptions::sized_problem, py::arg("scenario"),
           "problem with its waypoints fitted to scenario when auto_size is on")
      .def_property(
          "cancel", [](const PlannerOptions& o) { return std::const_pointer_cast<hhpso::CancelToken>(o.cancel); },
          [](PlannerOptions& o, std::shared_ptr<hhpso::CancelToken> token) { o.cancel = std::move(token); },
          "a CancelToken that stops the plan when raised, or None")
      .def_property(
          "bounds", [](const PlannerOptions& o) { return hhpso::to_string(o.bounds); },
          [](PlannerOptions& o, const std::string& name) { o.bounds = hhpso::bounds_handling_from_string(name); })
      .def_readwrite("margins", &PlannerOptions::margins)
      .def_readwrite("refine", &PlannerOptions::refine)
      .def_readwrite("resolution", &PlannerOptions::resolution)
      .def_readwrite("pso", &PlannerOptions::pso);
#define HHPSO_BIND_MEMBER(Class, name, description) \
  planner.def_readwrite(#name, &PlannerOptions::name, "the options of " #name);
  HHPSO_OPTIMIZERS(HHPSO_BIND_MEMBER)
#undef HHPSO_BIND_MEMBER
  bind_fields(planner, "");
  planner
      .def("matched_evaluations", &PlannerOptions::matched_evaluations,
           "HHPSO's fitness evaluations at these sizes (the budget of mWPS).")
      .def(
          "pieces",
          [](const PlannerOptions& o) {
            const auto p = o.pieces();
            py::dict d;
            d["heuristic_init"] = p.heuristic_init;
            d["penalty_schedule"] = p.penalty_schedule;
            d["mutation"] = p.mutation;
            d["injection"] = p.injection;
            return d;
          },
          "The PSO pieces after applying the algorithm's defaults, as a dict of bools.")
      .def("validate", &PlannerOptions::validate, "Raise ValueError naming the first bad option and its value.")
      .def("__repr__", [](const PlannerOptions& o) {
        return "PlannerOptions(algorithm='" + o.algorithm + "', particles=" + std::to_string(o.particles) +
               ", iterations=" + std::to_string(o.iterations) + ", waypoints=" + std::to_string(o.problem.waypoints) +
               ", control_points=" + std::to_string(o.problem.control_points) + ", seed=" + std::to_string(o.seed) +
               ")";
      });

  py::class_<FieldDescription>(m, "OptionField", R"doc(
One field of an options table (the C++ struct's field table, its one description): name,
kind ("real", "integer", "flag", "optional real" where None is allowed, "optional flag" or
"choice"), doc, the names a choice takes, and the range [minimum, maximum] (minimum
excluded when minimum_open).
)doc")
      .def_readonly("name", &FieldDescription::name)
      .def_readonly("kind", &FieldDescription::kind)
      .def_readonly("doc", &FieldDescription::doc)
      .def_readonly("choices", &FieldDescription::choices)
      .def_readonly("minimum", &FieldDescription::minimum)
      .def_readonly("maximum", &FieldDescription::maximum)
      .def_readonly("minimum_open", &FieldDescription::minimum_open)
      .def("__repr__", [](const FieldDescription& d) { return "<OptionField " + d.name + ": " + d.kind + ">"; });

  // Every options family's fields, keyed as the PlannerOptions member (and pyhhpso.plan's
  // keyword) that holds them; "planner" is the shared settings of PlannerOptions itself,
  // "problem" the sizes (plain keywords of pyhhpso.plan, like the planner's and the PSO's).
  py::dict families;
  families["planner"] = describe_fields<PlannerOptions>();
  families["problem"] = describe_fields<hhpso::ProblemOptions>();
  families["margins"] = describe_fields<ConstraintMargins>();
  families["refine"] = describe_fields<RefineOptions>();
  families["resolution"] = describe_fields<ResolutionOptions>();
  families["pso"] = describe_fields<PsoOptions>();
#define HHPSO_DESCRIBE(Class, name, description) families[#name] = describe_fields<hhpso::Class::Options>();
  HHPSO_OPTIMIZERS(HHPSO_DESCRIBE)
#undef HHPSO_DESCRIBE
  m.attr("OPTION_FIELDS") = families;

  py::class_<Result>(m, "Result", R"doc(
A plan: the algorithm and seed, the control polygon [S, xi, T] and the sampled waypoints
((m + 1, 3) and (n, 3) read-only numpy arrays), the full Evaluation on the scenario as
given (fitness at r = 10, success, strict_success), FCL's certification of the waypoints'
polyline (certified, certification), the per-iteration history of the global best's fitness
and constraint value, the fitness evaluations and the wall time.
)doc")
      .def(py::init<>())
      .def_readonly("algorithm", &Result::algorithm)
      .def_readonly("seed", &Result::seed)
      .def_readonly("scenario", &Result::scenario, "the scenario's name")
      .def_readonly("control_points", &Result::control_points)
      .def_readonly("waypoints", &Result::waypoints)
      .def_readonly("evaluation", &Result::evaluation)
      .def_property_readonly(
          "history_fitness",
          [](const Result& r) {
            return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                r.history_fitness.data(), static_cast<Eigen::Index>(r.history_fitness.size())));
          },
          "global best fitness at r = 10 after each iteration")
      .def_property_readonly(
          "history_constraint_value",
          [](const Result& r) {
            return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                r.history_constraint_value.data(), static_cast<Eigen::Index>(r.history_constraint_value.size())));
          },
          "global best constraint value after each iteration")
      .def_readonly("evaluations", &Result::evaluations)
      .def_readonly("iterations", &Result::iterations)
      .def_readonly("restart", &Result::restart, "index of the winning restart")
      .def_readonly("time_s", &Result::time_s)
      .def_property_readonly("fitness", &Result::fitness, "F + 10 CV")
      .def_property_readonly("success", &Result::success)
      .def_property_readonly("strict_success", &Result::strict_success)
      .def_property_readonly("certified", &Result::certified,
                             "FCL finds the flown polyline clear of the zones and the terrain")
      .def_readonly("certification", &Result::certification)
      .def_property_readonly("constraint_value", [](const Result& r) { return r.evaluation.constraint_value; })
      .def_property_readonly("objective", [](const Result& r) { return r.evaluation.objective; })
      .def("to_json", &Result::to_json, py::arg("indent") = 2,
           "JSON with the keys algorithm seed scenario success strict_success certified fitness "
           "constraint_value objectives constraints certification waypoints control_points "
           "evaluations time_s history; indent < 0 for one line.")
      .def_static("from_json", &Result::from_json, py::arg("text"))
      .def(
          "to_dict", [](const Result& r) { return py::module_::import("json").attr("loads")(r.to_json(-1)); },
          "The JSON document as Python objects.")
      .def("__repr__", [](const Result& r) {
        return "<Result " + r.algorithm + " seed=" + std::to_string(r.seed) + " on '" + r.scenario + "': fitness " +
               number_str(r.fitness()) +
               (r.evaluation.strict_success ? ", strict success" : (r.evaluation.success ? ", success" : ", failed")) +
               ">";
      });

  m.def("algorithm_names", &hhpso::algorithm_names, "The algorithms plan() knows.");
  m.def("restart_seed", &hhpso::restart_seed, py::arg("seed"), py::arg("restart"),
        "Seed of restart k of a plan seeded `seed`.");
  m.def("tightened_scenario", &hhpso::tightened_scenario, py::arg("scenario"), py::arg("margins"),
        "The scenario with its constraints tightened by the margins.");
  m.def("plan", &hhpso::plan, py::arg("scenario"), py::arg("options") = PlannerOptions{},
        py::call_guard<py::gil_scoped_release>(),
        "Plan a path on `scenario` with `options` (PlannerOptions); releases the GIL.");
}

}  // namespace hhpso_py
