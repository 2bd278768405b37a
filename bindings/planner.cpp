// Bindings of the planner headers (algorithm.hpp, planner_options.hpp, planner.hpp,
// search.hpp, result.hpp): ConstraintMargins, PsoOptions, the baselines' option structs,
// PlannerOptions, Result, plan().

#include "common.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

namespace hhpso_py {

using hhpso::CipdeOptions;
using hhpso::CipsoOptions;
using hhpso::ConstraintMargins;
using hhpso::GaOptions;
using hhpso::JadeOptions;
using hhpso::MwpsOptions;
using hhpso::PlannerOptions;
using hhpso::PsoOptions;
using hhpso::RefineOptions;
using hhpso::ResolutionOptions;
using hhpso::Result;

void bind_planner(py::module_& m) {
  py::class_<ConstraintMargins>(m, "ConstraintMargins", R"doc(
Constraint margins used during the search only (results are always evaluated on the
scenario as given): metres added to H_safe, slope subtracted from the climb limit and added
to the glide limit, radians subtracted from theta_max, metres every no-fly zone is inflated.
)doc")
      .def(py::init([](double altitude, double slope, double turn, double nfz) {
             return ConstraintMargins{altitude, slope, turn, nfz};
           }),
           py::arg("altitude") = 0.0, py::arg("slope") = 0.0, py::arg("turn") = 0.0,
           py::arg("nfz") = 0.0)
      .def_readwrite("altitude", &ConstraintMargins::altitude)
      .def_readwrite("slope", &ConstraintMargins::slope)
      .def_readwrite("turn", &ConstraintMargins::turn)
      .def_readwrite("nfz", &ConstraintMargins::nfz)
      .def("any", &ConstraintMargins::any)
      .def("__repr__", [](const ConstraintMargins& c) {
        return "ConstraintMargins(altitude=" + number_str(c.altitude) +
               ", slope=" + number_str(c.slope) + ", turn=" + number_str(c.turn) +
               ", nfz=" + number_str(c.nfz) + ")";
      });

  py::class_<hhpso::CancelToken, std::shared_ptr<hhpso::CancelToken>>(m, "CancelToken", R"doc(
A flag that stops a plan from another thread: set it as PlannerOptions.cancel and call
cancel(); plan() then raises Cancelled within about one iteration. pyhhpso.plan() uses one
of its own so that Ctrl-C stops a plan (KeyboardInterrupt).
)doc")
      .def(py::init<>())
      .def("cancel", &hhpso::CancelToken::cancel)
      .def_property_readonly("cancelled", &hhpso::CancelToken::cancelled);
  py::register_exception<hhpso::Cancelled>(m, "Cancelled", PyExc_RuntimeError);

  py::class_<PsoOptions>(m, "PsoOptions", R"doc(
Settings of the PSO loop behind hhpso, heuristic-pso and hybrid-pso (Table 1 defaults:
w = 1, c1 = c2 = 1.5, Cauchy scale 2, injection decay 0.9). heuristic_init,
penalty_schedule, mutation and injection are None (decided by the algorithm) or a bool that
overrides it; first_injection None means half the swarm.
)doc")
      .def(py::init<>())
      .def_readwrite("w", &PsoOptions::w)
      .def_readwrite("c1", &PsoOptions::c1)
      .def_readwrite("c2", &PsoOptions::c2)
      .def_readwrite("velocity_clamp", &PsoOptions::velocity_clamp)
      .def_readwrite("cauchy_scale", &PsoOptions::cauchy_scale)
      .def_readwrite("injection_decay", &PsoOptions::injection_decay)
      .def_readwrite("first_injection", &PsoOptions::first_injection)
      .def_readwrite("mission_margin", &PsoOptions::mission_margin)
      .def_readwrite("init_clearance_floor", &PsoOptions::init_clearance_floor)
      .def_readwrite("route_seed", &PsoOptions::route_seed,
                     "seed part of the swarm with RouteSeed routes where the world needs them")
      .def_readwrite("route_share", &PsoOptions::route_share,
                     "fraction of the initial swarm drawn from the route seeds")
      .def_property(
          "init_lateral_band",
          [](const PsoOptions& o) {
            return std::string(o.init_lateral_band == hhpso::LateralBand::Clamp ? "clamp" : "truncate");
          },
          [](PsoOptions& o, const std::string& v) {
            if (v == "clamp") o.init_lateral_band = hhpso::LateralBand::Clamp;
            else if (v == "truncate") o.init_lateral_band = hhpso::LateralBand::Truncate;
            else throw hhpso::InvalidInput("pso.init_lateral_band must be 'clamp' or 'truncate', got '" + v + "'");
          },
          "how y^R is kept in the mission band: 'clamp' (default) or 'truncate'")
      .def_readwrite("heuristic_init", &PsoOptions::heuristic_init)
      .def_readwrite("penalty_schedule", &PsoOptions::penalty_schedule)
      .def_readwrite("mutation", &PsoOptions::mutation)
      .def_readwrite("injection", &PsoOptions::injection);

  py::class_<RefineOptions>(m, "RefineOptions", R"doc(
The local refinement each run ends with (a CMA-ES from the run's plan on the batch
evaluation that never returns a plan less strict than its start): enabled (off in
PlannerOptions.paper()), evaluations (a refinement's budget without a time or evaluation
budget; under one it runs until it converges), initial_step (the first step as a fraction of
each coordinate's box range), tolerance (stop below this step), population (candidates a
generation), swarm_runs (without a budget: swarm runs a plan starts, the best refined) and
strict_swarm_runs (without a budget: more swarm runs while none is strict, up to this many).
)doc")
      .def(py::init<>())
      .def_readwrite("enabled", &RefineOptions::enabled)
      .def_readwrite("evaluations", &RefineOptions::evaluations)
      .def_readwrite("initial_step", &RefineOptions::initial_step)
      .def_readwrite("tolerance", &RefineOptions::tolerance)
      .def_readwrite("population", &RefineOptions::population)
      .def_readwrite("budget_step", &RefineOptions::budget_step)
      .def_readwrite("budget_population", &RefineOptions::budget_population)
      .def_readwrite("swarm_runs", &RefineOptions::swarm_runs)
      .def_readwrite("strict_swarm_runs", &RefineOptions::strict_swarm_runs)
      .def_readwrite("altitude_margin", &RefineOptions::altitude_margin,
                     "the refinement's margins.altitude (it checks strictness itself)");

  py::class_<ResolutionOptions>(m, "ResolutionOptions", R"doc(
The refinement's finer resolutions: after a run's refinement its control polygon is doubled
by knot insertion (the same curve, 4 -> 7 -> 13 decision control points) and refined again,
up to doublings times (0 = off); without a time or evaluation budget only the first
unbudgeted_doublings of them, evaluations each (under a budget each runs until it converges);
none with more than max_control_points decision control points.
)doc")
      .def(py::init<>())
      .def_readwrite("doublings", &ResolutionOptions::doublings)
      .def_readwrite("unbudgeted_doublings", &ResolutionOptions::unbudgeted_doublings)
      .def_readwrite("evaluations", &ResolutionOptions::evaluations)
      .def_readwrite("max_control_points", &ResolutionOptions::max_control_points);

  py::class_<GaOptions>(m, "GaOptions", R"doc(
Settings of the GA baseline [10] (Table 1: alpha = 0.5, beta = 0.5, fr = 10): crossover is
BLX-alpha's alpha, mutation the probability that a child is mutated, elite_percent the share
of the population kept as elites, mutation_scale the Gaussian sigma as a fraction of a range.
)doc")
      .def(py::init<>())
      .def_readwrite("crossover", &GaOptions::crossover)
      .def_readwrite("mutation", &GaOptions::mutation)
      .def_readwrite("elite_percent", &GaOptions::elite_percent)
      .def_readwrite("mutation_scale", &GaOptions::mutation_scale);

  py::class_<CipsoOptions>(m, "CipsoOptions", R"doc(
Settings of the CIPSO baseline [18] (Table 1: w in [0.4, 0.9], c in [0.5, 3.5]): inertia
falling from w_max to w_min, c1 falling from c_max to c_min and c2 rising from c_min to
c_max, the chaotic mutation's rate and scale, and the velocity clamp (fraction of a range).
)doc")
      .def(py::init<>())
      .def_readwrite("w_max", &CipsoOptions::w_max)
      .def_readwrite("w_min", &CipsoOptions::w_min)
      .def_readwrite("c_max", &CipsoOptions::c_max)
      .def_readwrite("c_min", &CipsoOptions::c_min)
      .def_readwrite("mutation_rate", &CipsoOptions::mutation_rate)
      .def_readwrite("mutation_scale", &CipsoOptions::mutation_scale)
      .def_readwrite("velocity_clamp", &CipsoOptions::velocity_clamp);

  py::class_<JadeOptions>(m, "JadeOptions", R"doc(
Settings of the JADE baseline [12] (Zhang & Sanderson 2009; Table 1: mu_CR = mu_F = 0.5):
the initial mu_cr and mu_f, the adaptation rate c, the pbest share p and the archive size
as a multiple of the population (0 = no archive).
)doc")
      .def(py::init<>())
      .def_readwrite("mu_cr", &JadeOptions::mu_cr)
      .def_readwrite("mu_f", &JadeOptions::mu_f)
      .def_readwrite("c", &JadeOptions::c)
      .def_readwrite("p", &JadeOptions::p)
      .def_readwrite("archive_factor", &JadeOptions::archive_factor);

  py::class_<CipdeOptions>(m, "CipdeOptions", R"doc(
Settings of the CIPDE baseline [13] (Table 1: mu_F = 0.7, mu_CR = 0.5, c = 0.1): the
initial mu_f and mu_cr, the adaptation rate c, the number m of best individuals in the
collective vector, and the archive size as a multiple of the population.
)doc")
      .def(py::init<>())
      .def_readwrite("mu_f", &CipdeOptions::mu_f)
      .def_readwrite("mu_cr", &CipdeOptions::mu_cr)
      .def_readwrite("c", &CipdeOptions::c)
      .def_readwrite("collective", &CipdeOptions::collective)
      .def_readwrite("archive_factor", &CipdeOptions::archive_factor);

  py::class_<MwpsOptions>(m, "MwpsOptions", R"doc(
Settings of the mWPS baseline [17] (Table 1: Eliminated-Qty 5, Safari-Wolves-Qty 5): the
wolves replaced each cycle, the scout wolves, the directions a scout tries and the scouting
step as a fraction of a range.
)doc")
      .def(py::init<>())
      .def_readwrite("eliminated", &MwpsOptions::eliminated)
      .def_readwrite("scouts", &MwpsOptions::scouts)
      .def_readwrite("directions", &MwpsOptions::directions)
      .def_readwrite("step_fraction", &MwpsOptions::step_fraction);

  py::class_<PlannerOptions>(m, "PlannerOptions", R"doc(
Options of plan(): the settings every algorithm shares (particles = population size,
iterations, problem sizes, seed, time budget, restarts, threads, bounds handling and the
search layer's strict machinery), and one nested options object per algorithm family
(`pso`, `ga`, `cipso`, `jade`, `cipde`, `mwps`). Defaults are the paper's settings (30 particles, 25 iterations, 35
waypoints) plus the measured choices the paper leaves open and hhpso's strict-success
improvements; PlannerOptions.paper() turns the improvements off. `algorithm` is one of
algorithm_names(); `bounds` is "clamp", "reflect" or "random"; time_budget_ms = 0 means no
budget.
)doc")
      .def(py::init<>())
      .def_static("paper",
                  [](const std::string& algorithm) {
                    return PlannerOptions::paper(hhpso::algorithm_from_string(algorithm));
                  },
                  py::arg("algorithm") = "hhpso",
                  "The paper-exact configuration: no margins, pure penalty comparisons, no "
                  "segment checks, no archives, no repair, no refinement, no clearance floor, "
                  "no velocity clamp.")
      .def_property(
          "algorithm", [](const PlannerOptions& o) { return hhpso::to_string(o.algorithm); },
          [](PlannerOptions& o, const std::string& name) {
            o.algorithm = hhpso::algorithm_from_string(name);
          })
      .def_readwrite("particles", &PlannerOptions::particles)
      .def_readwrite("iterations", &PlannerOptions::iterations)
      .def_readwrite("problem", &PlannerOptions::problem, "the sizes: waypoints, control_points")
      .def_property(
          "seed", [](const PlannerOptions& o) { return o.seed; },
          [](PlannerOptions& o, const py::object& seed) { o.seed = as_seed(seed, "seed"); },
          "the run's seed, an integer in [0, 2**64)")
      .def_readwrite("time_budget_ms", &PlannerOptions::time_budget_ms)
      .def_readwrite("evaluation_budget", &PlannerOptions::evaluation_budget,
                     "fitness evaluations for the whole plan (0 = off): a budget that gives the "
                     "same plan on any machine")
      .def_readwrite("restarts", &PlannerOptions::restarts)
      .def_readwrite("threads", &PlannerOptions::threads)
      .def_readwrite("auto_size", &PlannerOptions::auto_size,
                     "fit the waypoint count to the world (AutoSize); off: problem.waypoints "
                     "as given")
      .def_readwrite("until_strict", &PlannerOptions::until_strict,
                     "with a budget: spend it on the portfolio of refined short runs even with "
                     "refinement off (with refine.enabled every budgeted plan does)")
      .def("sized_problem", &PlannerOptions::sized_problem, py::arg("scenario"),
           "problem with its waypoints fitted to scenario when auto_size is on")
      .def_property(
          "cancel",
          [](const PlannerOptions& o) { return std::const_pointer_cast<hhpso::CancelToken>(o.cancel); },
          [](PlannerOptions& o, std::shared_ptr<hhpso::CancelToken> token) { o.cancel = std::move(token); },
          "a CancelToken that stops the plan when raised, or None")
      .def_property(
          "bounds", [](const PlannerOptions& o) { return hhpso::to_string(o.bounds); },
          [](PlannerOptions& o, const std::string& name) {
            o.bounds = hhpso::bounds_handling_from_string(name);
          })
      .def_readwrite("margins", &PlannerOptions::margins)
      .def_readwrite("feasibility_first", &PlannerOptions::feasibility_first)
      .def_readwrite("segment_checks", &PlannerOptions::segment_checks)
      .def_readwrite("strict_archive", &PlannerOptions::strict_archive)
      .def_readwrite("feasible_archive", &PlannerOptions::feasible_archive)
      .def_readwrite("repair", &PlannerOptions::repair)
      .def_readwrite("refine", &PlannerOptions::refine)
      .def_readwrite("resolution", &PlannerOptions::resolution)
      .def_readwrite("pso", &PlannerOptions::pso)
      .def_readwrite("ga", &PlannerOptions::ga)
      .def_readwrite("cipso", &PlannerOptions::cipso)
      .def_readwrite("jade", &PlannerOptions::jade)
      .def_readwrite("cipde", &PlannerOptions::cipde)
      .def_readwrite("mwps", &PlannerOptions::mwps)
      .def("matched_evaluations", &PlannerOptions::matched_evaluations,
           "HHPSO's fitness evaluations at these sizes (the budget of mWPS).")
      .def("pieces",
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
      .def("validate", &PlannerOptions::validate,
           "Raise ValueError naming the first bad option and its value.")
      .def("__repr__", [](const PlannerOptions& o) {
        return "PlannerOptions(algorithm='" + hhpso::to_string(o.algorithm) + "', particles=" +
               std::to_string(o.particles) + ", iterations=" + std::to_string(o.iterations) +
               ", waypoints=" + std::to_string(o.problem.waypoints) + ", control_points=" +
               std::to_string(o.problem.control_points) + ", seed=" + std::to_string(o.seed) + ")";
      });

  py::class_<Result>(m, "Result", R"doc(
A plan: the algorithm and seed, the control polygon [S, xi, T] and the sampled waypoints
((m + 1, 3) and (n, 3) read-only numpy arrays), the full Evaluation on the scenario as
given (fitness at r = 10, success, strict_success), the per-iteration history of the
global best's fitness and constraint value, the fitness evaluations and the wall time.
)doc")
      .def(py::init<>())
      .def_readonly("algorithm", &Result::algorithm)
      .def_readonly("seed", &Result::seed)
      .def_readonly("scenario", &Result::scenario, "the scenario's name")
      .def_readonly("control_points", &Result::control_points)
      .def_readonly("waypoints", &Result::waypoints)
      .def_readonly("evaluation", &Result::evaluation)
      .def_property_readonly("history_fitness",
                             [](const Result& r) { return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                                                       r.history_fitness.data(),
                                                       static_cast<Eigen::Index>(r.history_fitness.size()))); },
                             "global best fitness at r = 10 after each iteration")
      .def_property_readonly(
          "history_constraint_value",
          [](const Result& r) {
            return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
                r.history_constraint_value.data(),
                static_cast<Eigen::Index>(r.history_constraint_value.size())));
          },
          "global best constraint value after each iteration")
      .def_readonly("evaluations", &Result::evaluations)
      .def_readonly("iterations", &Result::iterations)
      .def_readonly("restart", &Result::restart, "index of the winning restart")
      .def_readonly("time_s", &Result::time_s)
      .def_property_readonly("fitness", &Result::fitness, "F + 10 CV")
      .def_property_readonly("success", &Result::success)
      .def_property_readonly("strict_success", &Result::strict_success)
      .def_property_readonly("constraint_value",
                             [](const Result& r) { return r.evaluation.constraint_value; })
      .def_property_readonly("objective", [](const Result& r) { return r.evaluation.objective; })
      .def("to_json", &Result::to_json, py::arg("indent") = 2,
           "JSON with the keys algorithm seed scenario success strict_success fitness "
           "constraint_value objectives constraints waypoints control_points evaluations "
           "time_s history; indent < 0 for one line.")
      .def_static("from_json", &Result::from_json, py::arg("text"))
      .def("to_dict",
           [](const Result& r) { return py::module_::import("json").attr("loads")(r.to_json(-1)); },
           "The JSON document as Python objects.")
      .def("__repr__", [](const Result& r) {
        return "<Result " + r.algorithm + " seed=" + std::to_string(r.seed) + " on '" +
               r.scenario + "': fitness " + number_str(r.fitness()) +
               (r.evaluation.strict_success ? ", strict success"
                                            : (r.evaluation.success ? ", success" : ", failed")) +
               ">";
      });

  m.def("algorithm_names", &hhpso::algorithm_names, "The algorithms plan() knows.");
  m.def("restart_seed", &hhpso::restart_seed, py::arg("seed"), py::arg("restart"),
        "Seed of restart k of a plan seeded `seed`.");
  m.def("tightened_scenario", &hhpso::tightened_scenario, py::arg("scenario"),
        py::arg("margins"), "The scenario with its constraints tightened by the margins.");
  m.def("plan", &hhpso::plan, py::arg("scenario"), py::arg("options") = PlannerOptions{},
        py::call_guard<py::gil_scoped_release>(),
        "Plan a path on `scenario` with `options` (PlannerOptions); releases the GIL.");
}

}  // namespace hhpso_py
