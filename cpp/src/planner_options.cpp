#include "hhpso/planner_options.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hhpso/auto_size.hpp"
#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/optimizers/registry.hpp"

namespace hhpso {

void OptimizerContext::validate() const {
  const auto check = [](const char* field, int v, int hi) {
    detail::check_integer(field, v, FieldRange::between(1, hi));
  };
  check("particles", particles, Limits::kMaxParticles);
  check("iterations", iterations, Limits::kMaxIterations);
}

const OptionFields<ConstraintMargins>& ConstraintMargins::fields() {
  using O = ConstraintMargins;
  static const OptionFields<O> table = {
      {"altitude", &O::altitude, "metres added to H_safe", FieldRange::at_least(0)},
      {"slope", &O::slope, "subtracted from the max climb slope, added to the min glide slope",
       FieldRange::at_least(0)},
      {"turn", &O::turn, "radians subtracted from theta_max", FieldRange::at_least(0)},
      {"nfz", &O::nfz, "metres every no-fly zone is inflated by (footprint and z range)", FieldRange::at_least(0)},
  };
  return table;
}

void ConstraintMargins::validate() const { validate_fields(*this, fields(), "margins"); }

const OptionFields<RefineOptions>& RefineOptions::fields() {
  using O = RefineOptions;
  static const OptionFields<O> table = {
      {"enabled", &O::enabled, "refine every run's plan (off in the paper configuration)"},
      {"evaluations", &O::evaluations, "a refinement's evaluations without a budget", FieldRange::at_least(0)},
      {"initial_step", &O::initial_step, "the first step as a fraction of each coordinate's range",
       FieldRange::above_up_to(0, 1)},
      {"tolerance", &O::tolerance, "stop when the step is below this fraction of the ranges", FieldRange::above(0)},
      {"population", &O::population, "candidates a generation", FieldRange::between(1, Limits::kMaxParticles)},
      {"altitude_margin", &O::altitude_margin, "the refinement's margins.altitude (it checks strictness itself)",
       FieldRange::at_least(0)},
      {"budget_step", &O::budget_step, "the first step under a budget", FieldRange::above_up_to(0, 1)},
      {"budget_population", &O::budget_population, "candidates a generation under a budget",
       FieldRange::between(1, Limits::kMaxParticles)},
      {"swarm_runs", &O::swarm_runs, "swarm runs without a budget, the best of them refined",
       FieldRange::between(1, Limits::kMaxRestarts)},
      {"strict_swarm_runs", &O::strict_swarm_runs,
       "without a budget: more swarm runs while none is strict, up to this many",
       FieldRange::between(1, Limits::kMaxRestarts)},
      {"violation_first", &O::violation_first,
       "rank a refinement's infeasible candidates by their violation alone (Deb's rule)"},
      {"route_violation_first", &O::route_violation_first,
       "the refinements of loop route starts rank infeasible candidates by their violation alone"},
      {"route_starts", &O::route_starts, "refinements from the distinct route seeds after the first run's, at most",
       FieldRange::between(0, Limits::kMaxRestarts)},
  };
  return table;
}

void RefineOptions::validate() const { validate_fields(*this, fields(), "refine"); }

const OptionFields<ResolutionOptions>& ResolutionOptions::fields() {
  using O = ResolutionOptions;
  static const OptionFields<O> table = {
      {"doublings", &O::doublings, "finer resolutions after the first (0 = off)", FieldRange::between(0, 4)},
      {"unbudgeted_doublings", &O::unbudgeted_doublings, "the finer resolutions gone to without a budget",
       FieldRange::between(0, 4)},
      {"evaluations", &O::evaluations, "each finer resolution's evaluations without a budget", FieldRange::at_least(0)},
      {"max_control_points", &O::max_control_points, "no finer resolution with more decision control points than this",
       FieldRange::between(1, Limits::kMaxControlPoints)},
  };
  return table;
}

void ResolutionOptions::validate() const { validate_fields(*this, fields(), "resolution"); }

const OptionFields<PlannerOptions>& PlannerOptions::fields() {
  using O = PlannerOptions;
  static const OptionFields<O> table = {
      {"particles", &O::particles, "population size N (every algorithm)",
       FieldRange::between(1, Limits::kMaxParticles)},
      {"iterations", &O::iterations, "I_max (without a time budget)", FieldRange::between(1, Limits::kMaxIterations)},
      {"time_budget_ms", &O::time_budget_ms, "wall-clock budget of the whole plan (0 = off)",
       FieldRange::between(0, Limits::kMaxTimeBudgetMs)},
      {"evaluation_budget", &O::evaluation_budget,
       "fitness evaluations for the whole plan (0 = off): the same plan on any machine", FieldRange::at_least(0)},
      {"restarts", &O::restarts, "independent runs (the best wins)", FieldRange::between(1, Limits::kMaxRestarts)},
      {"threads", &O::threads, "threads the restarts run on (never changes the result)",
       FieldRange::between(1, Limits::kMaxThreads)},
      {"auto_size", &O::auto_size, "fit the waypoint count to the world (AutoSize)"},
      {"until_strict", &O::until_strict,
       "with a budget: spend it on the portfolio of refined runs even with refinement off"},
      {"feasibility_first", &O::feasibility_first, "compare points feasibility first (off: pure penalty)"},
      {"segment_checks", &O::segment_checks, "check the flown segments during the search"},
      {"strict_archive", &O::strict_archive, "keep the best strictly successful plan met"},
      {"feasible_archive", &O::feasible_archive, "keep the best feasible point met"},
      {"repair", &O::repair, "try a short local repair of a plan that is not strictly successful"},
  };
  return table;
}

long PlannerOptions::matched_evaluations() const {
  const int n = particles;
  long total = n;
  for (int alpha = 1; alpha <= iterations; ++alpha) {
    const double lambda = first_injection_count() * std::pow(pso.injection_decay, alpha - 1.0);
    total += n + n / 2 + std::min<long>(n, std::max(0L, std::lround(lambda)));
  }
  return total;
}

PlannerOptions PlannerOptions::paper(const std::string& algorithm) {
  PlannerOptions o;
  o.algorithm = algorithm;
  o.margins = ConstraintMargins{};
  o.feasibility_first = false;
  o.segment_checks = false;
  o.strict_archive = false;
  o.feasible_archive = false;
  o.repair = false;
  o.refine.enabled = false;
  o.pso.init_clearance_floor = false;
  o.pso.velocity_clamp = 0.0;
  o.pso.route_seed = false;
  o.auto_size = false;
  return o;
}

ProblemOptions PlannerOptions::sized_problem(const Scenario& scenario) const {
  return auto_size ? AutoSize::sized(scenario, problem) : problem;
}

PlannerOptions PlannerOptions::decided() const {
  PlannerOptions o = *this;
  const OptimizerInfo& info = find_optimizer(algorithm);
  if (info.decide) info.decide(o);
  return o;
}

PlannerOptions::Pieces PlannerOptions::pieces() const { return decided().pso.pieces(); }

OptimizerContext PlannerOptions::context(const DecisionMatrix* route_seeds) const {
  OptimizerContext c;
  c.particles = particles;
  c.iterations = iterations;
  c.matched_evaluations = matched_evaluations();
  c.route_seeds = route_seeds;
  return c;
}

void PlannerOptions::validate() const {
  find_optimizer(algorithm);
  validate_fields(*this, fields(), "");
  problem.validate();
  if (until_strict && !budgeted())
    detail::bad_option("time_budget_ms", "> 0 with until_strict", detail::num(time_budget_ms, 17));
  margins.validate();
  refine.validate();
  resolution.validate();
  if (pso.first_injection && *pso.first_injection > particles)
    detail::bad_option("pso.first_injection", "<= particles (" + std::to_string(particles) + ")",
                       detail::num(*pso.first_injection, 17));
  // Every options family once, as the registry lists them (the PSO variants share one).
  std::vector<std::string> seen;
  for (const OptimizerInfo& info : optimizers()) {
    if (std::find(seen.begin(), seen.end(), info.family) != seen.end()) continue;
    seen.push_back(info.family);
    info.validate(*this);
  }
}

}  // namespace hhpso
