#include "hhpso/planner_options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hhpso/detail/format.hpp"
#include "hhpso/auto_size.hpp"
#include "hhpso/error.hpp"

namespace hhpso {

namespace {

/// Option values quoted in full precision: the value given, not a rounding of it.
std::string num(double v) { return detail::num(v, 17); }

[[noreturn]] void bad(const std::string& field, const std::string& rule, const std::string& got) {
  throw InvalidInput(field + " must be " + rule + ", got " + got);
}

void require_finite(const std::string& field, double v) {
  if (!std::isfinite(v)) bad(field, "finite", num(v));
}

void require_at_least(const std::string& field, double v, double lo, bool strict = false) {
  require_finite(field, v);
  if (strict ? !(v > lo) : !(v >= lo)) bad(field, (strict ? "> " : ">= ") + num(lo), num(v));
}

void require_at_most(const std::string& field, double v, double hi) {
  if (v > hi) bad(field, "<= " + num(hi), num(v));
}

void validate_pso(const PsoOptions& o, int particles) {
  require_finite("pso.w", o.w);
  require_at_least("pso.c1", o.c1, 0.0);
  require_at_least("pso.c2", o.c2, 0.0);
  require_at_least("pso.velocity_clamp", o.velocity_clamp, 0.0);
  require_at_least("pso.cauchy_scale", o.cauchy_scale, 0.0, true);
  require_at_least("pso.injection_decay", o.injection_decay, 0.0);
  require_at_most("pso.injection_decay", o.injection_decay, 1.0);
  if (o.first_injection) {
    require_at_least("pso.first_injection", *o.first_injection, 0.0);
    if (*o.first_injection > particles)
      bad("pso.first_injection", "<= particles (" + std::to_string(particles) + ")",
          num(*o.first_injection));
  }
  require_at_least("pso.mission_margin", o.mission_margin, 0.0);
  require_at_least("pso.route_share", o.route_share, 0.0);
  require_at_most("pso.route_share", o.route_share, 1.0);
}

void require_unit(const std::string& field, double v) {
  require_at_least(field, v, 0.0);
  require_at_most(field, v, 1.0);
}

void validate_baselines(const PlannerOptions& o) {
  require_at_least("ga.crossover", o.ga.crossover, 0.0);
  require_unit("ga.mutation", o.ga.mutation);
  require_at_least("ga.elite_percent", o.ga.elite_percent, 0.0);
  require_at_most("ga.elite_percent", o.ga.elite_percent, 100.0);
  require_at_least("ga.mutation_scale", o.ga.mutation_scale, 0.0);

  require_finite("cipso.w_max", o.cipso.w_max);
  require_finite("cipso.w_min", o.cipso.w_min);
  require_at_least("cipso.c_max", o.cipso.c_max, 0.0);
  require_at_least("cipso.c_min", o.cipso.c_min, 0.0);
  require_unit("cipso.mutation_rate", o.cipso.mutation_rate);
  require_at_least("cipso.mutation_scale", o.cipso.mutation_scale, 0.0);
  require_at_least("cipso.velocity_clamp", o.cipso.velocity_clamp, 0.0, true);

  require_unit("jade.mu_cr", o.jade.mu_cr);
  require_at_least("jade.mu_f", o.jade.mu_f, 0.0, true);
  require_at_most("jade.mu_f", o.jade.mu_f, 1.0);
  require_unit("jade.c", o.jade.c);
  require_at_least("jade.p", o.jade.p, 0.0, true);
  require_at_most("jade.p", o.jade.p, 1.0);
  require_at_least("jade.archive_factor", o.jade.archive_factor, 0.0);
  require_at_most("jade.archive_factor", o.jade.archive_factor, 100.0);

  require_unit("cipde.mu_cr", o.cipde.mu_cr);
  require_at_least("cipde.mu_f", o.cipde.mu_f, 0.0, true);
  require_at_most("cipde.mu_f", o.cipde.mu_f, 1.0);
  require_unit("cipde.c", o.cipde.c);
  if (o.cipde.collective < 1) bad("cipde.collective", ">= 1", std::to_string(o.cipde.collective));
  require_at_least("cipde.archive_factor", o.cipde.archive_factor, 0.0);
  require_at_most("cipde.archive_factor", o.cipde.archive_factor, 100.0);

  if (o.mwps.eliminated < 0) bad("mwps.eliminated", ">= 0", std::to_string(o.mwps.eliminated));
  if (o.mwps.scouts < 0) bad("mwps.scouts", ">= 0", std::to_string(o.mwps.scouts));
  if (o.mwps.directions < 1) bad("mwps.directions", ">= 1", std::to_string(o.mwps.directions));
  require_at_least("mwps.step_fraction", o.mwps.step_fraction, 0.0, true);
}

}  // namespace

long PlannerOptions::matched_evaluations() const {
  const int n = particles;
  long total = n;
  for (int alpha = 1; alpha <= iterations; ++alpha) {
    const double lambda = first_injection_count() * std::pow(pso.injection_decay, alpha - 1.0);
    total += n + n / 2 + std::min<long>(n, std::max(0L, std::lround(lambda)));
  }
  return total;
}

PlannerOptions PlannerOptions::paper(Algorithm algorithm) {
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

PlannerOptions::Pieces PlannerOptions::pieces() const {
  Pieces p{true, true, true, true};
  if (algorithm == Algorithm::HeuristicPso) {
    p = {true, false, false, false};
  } else if (algorithm == Algorithm::HybridPso) {
    p = {false, true, true, true};
  }
  if (pso.heuristic_init) p.heuristic_init = *pso.heuristic_init;
  if (pso.penalty_schedule) p.penalty_schedule = *pso.penalty_schedule;
  if (pso.mutation) p.mutation = *pso.mutation;
  if (pso.injection) p.injection = *pso.injection;
  return p;
}

void PlannerOptions::validate() const {
  to_string(algorithm);  // an enum value out of range reads as "hhpso"; nothing to check
  auto in_range = [](const char* field, int v, int lo, int hi) {
    if (v < lo) bad(field, ">= " + std::to_string(lo), std::to_string(v));
    if (v > hi) bad(field, "<= " + std::to_string(hi), std::to_string(v));
  };
  in_range("particles", particles, 1, Limits::kMaxParticles);
  in_range("iterations", iterations, 1, Limits::kMaxIterations);
  problem.validate();
  require_at_least("time_budget_ms", time_budget_ms, 0.0);
  require_at_most("time_budget_ms", time_budget_ms, Limits::kMaxTimeBudgetMs);
  in_range("restarts", restarts, 1, Limits::kMaxRestarts);
  if (evaluation_budget < 0) bad("evaluation_budget", ">= 0", std::to_string(evaluation_budget));
  if (until_strict && !budgeted())
    bad("time_budget_ms", "> 0 with until_strict", num(time_budget_ms));
  in_range("threads", threads, 1, Limits::kMaxThreads);
  require_at_least("margins.altitude", margins.altitude, 0.0);
  require_at_least("margins.slope", margins.slope, 0.0);
  require_at_least("margins.turn", margins.turn, 0.0);
  require_at_least("margins.nfz", margins.nfz, 0.0);
  if (refine.evaluations < 0) bad("refine.evaluations", ">= 0", std::to_string(refine.evaluations));
  in_range("refine.swarm_runs", refine.swarm_runs, 1, Limits::kMaxRestarts);
  in_range("refine.strict_swarm_runs", refine.strict_swarm_runs, 1, Limits::kMaxRestarts);
  require_at_least("refine.initial_step", refine.initial_step, 0.0, true);
  require_at_most("refine.initial_step", refine.initial_step, 1.0);
  require_at_least("refine.tolerance", refine.tolerance, 0.0, true);
  in_range("refine.population", refine.population, 1, Limits::kMaxParticles);
  require_at_least("refine.altitude_margin", refine.altitude_margin, 0.0);
  require_at_least("refine.budget_step", refine.budget_step, 0.0, true);
  require_at_most("refine.budget_step", refine.budget_step, 1.0);
  in_range("refine.budget_population", refine.budget_population, 1, Limits::kMaxParticles);
  in_range("resolution.doublings", resolution.doublings, 0, 4);
  in_range("resolution.unbudgeted_doublings", resolution.unbudgeted_doublings, 0, 4);
  in_range("resolution.max_control_points", resolution.max_control_points, 1, Limits::kMaxControlPoints);
  if (resolution.evaluations < 0)
    bad("resolution.evaluations", ">= 0", std::to_string(resolution.evaluations));
  validate_pso(pso, particles);
  validate_baselines(*this);
}

}  // namespace hhpso
