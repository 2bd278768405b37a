#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hhpso/bounds.hpp"
#include "hhpso/cancel.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/optimizers/algorithms.hpp"
#include "hhpso/option_fields.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/scenario.hpp"

namespace hhpso {

/// Constraint margins used during the search only (the reported evaluation is always on the
/// scenario as given). They make the optimizer aim a little inside the feasible set, which
/// is what turns the paper's "success" into strict success: the paper's squared penalty
/// barely notices a hair's violation, and a zone's corner can be cut between waypoints.
struct ConstraintMargins {
  double altitude = 0.0;  ///< metres added to H_safe
  double slope = 0.0;     ///< subtracted from the max climb slope, added to the min glide slope
  double turn = 0.0;      ///< radians subtracted from θ_max
  double nfz = 0.0;  ///< metres every no-fly zone is inflated by (footprint and z range), for the waypoints and, with
                     ///< segment_checks, the segments between them

  bool any() const { return altitude != 0.0 || slope != 0.0 || turn != 0.0 || nfz != 0.0; }

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<ConstraintMargins>& fields();
  void validate() const;  ///< InvalidInput naming the first bad field ("margins.nfz")
};

/// The local refinement each run ends with (Refiner, refine.hpp): a CMA-ES from the run's
/// plan that keeps strict success as a hard condition.
struct RefineOptions {
  bool enabled = true;  ///< off in PlannerOptions::paper()
  /// Without a budget (the defaults): a refinement of this many evaluations, from a step of
  /// `initial_step` with `population` candidates a generation (a short, local search: a
  /// wider one gained less in so few evaluations; docs/refinement-and-budgets.md).
  long evaluations = 3000;
  /// Without a budget: swarm runs a plan starts (the first from the plan's seed, the others
  /// from seeds derived from it), of which only the best (better_result) is refined: the
  /// first run's basin is what a local refinement cannot leave, and a second basin costs a
  /// swarm run, not a refinement (docs/refinement-and-budgets.md). 1 = one run.
  int swarm_runs = 1;
  /// Without a budget: more swarm runs while none is strict, up to this many in all (at
  /// least swarm_runs): a run that ends outside the strict set is rarely made strict by a
  /// local refinement, another run usually is, and a world whose first run is strict pays
  /// nothing (docs/refinement-and-budgets.md). 1 = none more.
  int strict_swarm_runs = 3;
  /// Refinements from the route seeds as fitted (RouteSeed, route_seed.hpp), at most this
  /// many distinct ones, each of `evaluations`, after the first run's refinement; the best
  /// plan wins. The swarm keeps the seeds whose start is best, the shortest routes, and
  /// ends in their basin; a longer loop or bulge that flies low for longer refines to a
  /// lower F (docs/refinement-and-budgets.md). Only worlds with route seeds pay. 0 = off.
  int route_starts = 4;
  /// Rank a refinement's infeasible candidates by their violation alone (Deb's rule), not by
  /// penalized fitness: at a slope or turn limit the feasible set is thin, and ranked by
  /// F + r CV the mean drifts along its outside, never back in. It helps the loop worlds and
  /// hurts most others (docs/refinement-and-budgets.md), so by default only the refinements
  /// of loop route starts (route_violation_first) rank so.
  bool violation_first = false;
  bool route_violation_first = true;  ///< violation_first for the route starts of loop routes
  double initial_step = 0.01;         ///< σ0 as a fraction of each coordinate's box range
  int population = 16;                ///< λ, candidates a generation (at least 4 + 3 ln n)
  /// Under a budget each refinement runs until it converges, wider: from budget_step with
  /// budget_population candidates (it then reaches better basins nearby).
  double budget_step = 0.04;
  int budget_population = 32;
  double tolerance = 1e-5;  ///< stop when the step is below this fraction of the ranges
  /// The refinement's margins.altitude (its other margins are the plan's): it checks strict
  /// success itself, so it needs none to stay strict; a height margin for safety goes here.
  double altitude_margin = 0.0;

  /// These settings with the budget's step and population in place of the defaults'.
  RefineOptions under_budget() const {
    RefineOptions o = *this;
    o.initial_step = budget_step;
    o.population = budget_population;
    return o;
  }

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<RefineOptions>& fields();
  void validate() const;  ///< InvalidInput naming the first bad field ("refine.tolerance")
};

/// Multi-resolution refinement (Refiner at finer resolutions, refine.hpp): after a run's
/// refinement its control polygon is doubled by knot insertion (BSpline::doubled: the same
/// curve with 4 → 7 → 13 decision control points) and refined again in that encoding, up to
/// `doublings` times; the best plan of every resolution wins. With the refinement only.
struct ResolutionOptions {
  int doublings = 2;  ///< finer resolutions after the first (0 = off; at most 4)
  /// Without a budget: the finer resolutions gone to (at most `doublings`) and each one's
  /// evaluations (under a budget every one runs until it converges, as the first does).
  /// None by default: one doubling of 1,200 evaluations gave scenario 4's default plan 3 %
  /// lower F for 1.37x the CPU, but plans whose time-optimal flight broke the tests' limits
  /// (normal acceleration 0.12 % over a_max between nodes on a tight profile, a mission's
  /// tracking error 1.18 m against 1 m); until the trajectory follows the finer curves as
  /// closely, the finer resolutions are for budgets (docs/refinement-and-budgets.md).
  int unbudgeted_doublings = 0;
  long evaluations = 1200;
  /// No finer resolution with more decision control points than this: the CMA-ES's
  /// covariance work grows as the dimension's square to cube, and a loop world's 10 → 19 → 37
  /// points cost far more in it than in their evaluations (docs/refinement-and-budgets.md).
  int max_control_points = 24;

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<ResolutionOptions>& fields();
  void validate() const;  ///< InvalidInput naming the first bad field ("resolution.doublings")
};

/// Options of hhpso::plan: the settings every optimizer shares (sizes, budget, seed,
/// restarts, threads, bounds handling and the strict machinery of the search layer), and
/// one nested struct per options family (each defined with its algorithm in
/// hhpso/optimizers/, the registry says which algorithm reads which). Defaults are the
/// paper's settings (Table 1, section 4.1) plus the choices the paper leaves open, taken by measurement
/// (docs/results-planner.md).
struct PlannerOptions {
  /// The algorithm's name, one of algorithm_names() (the registry, optimizers/registry.hpp).
  std::string algorithm = "hhpso";
  int particles = 30;      ///< population size N (every algorithm)
  int iterations = 25;     ///< I_max (without a time budget)
  ProblemOptions problem;  ///< waypoints n and decision control points
  std::uint64_t seed = 0;
  /// Wall-clock budget for the whole plan in milliseconds; 0 = off (run `iterations`).
  /// With a budget the optimizer iterates until time is up, its schedules stretched over
  /// the budget, and returns the best plan found.
  double time_budget_ms = 0.0;
  /// Fitness evaluations for the whole plan; 0 = off. Like time_budget_ms but counted, so
  /// that a budgeted plan is the same on any machine; with both, whichever ends first.
  long evaluation_budget = 0;
  int restarts = 1;  ///< independent runs (seeds derived from seed and restart index)
  /// Fit the waypoint count to the world (AutoSize, auto_size.hpp): problem.waypoints is
  /// raised to what the world needs, never lowered; off: problem.waypoints as given.
  /// plan() uses sized_problem().
  bool auto_size = true;
  /// Needs a budget. Spend it on the portfolio (runs of `iterations` iterations with new
  /// seeds, each refined) even with refinement off. With refine.enabled (the default) every
  /// budgeted plan does so; this is kept for the paper configuration and older callers.
  bool until_strict = false;
  int threads = 1;  ///< threads the restarts run on (never changes the result)
  /// Raise it from another thread to stop the plan: plan() then throws Cancelled.
  std::shared_ptr<const CancelToken> cancel;
  BoundsHandling bounds = BoundsHandling::Clamp;

  // The search layer's strict machinery (what each buys: docs/results-planner.md).
  /// Search margins; default: aim 0.1 m above H_safe, so that the flown segments clear the
  /// rugged terrain between the checked points too. Zones get none: the path is a point's,
  /// as in the paper, and the refinement takes it to a zone's edge where that is shorter;
  /// to fly it, plan with the vehicle's size as margins.nfz (`hhpso fly` does).
  ConstraintMargins margins = {0.1, 0.0, 0.0, 0.0};
  /// Compare points feasibility first (a feasible point beats an infeasible one; feasible
  /// by objective; infeasible by penalized fitness). Off = pure penalty.
  bool feasibility_first = true;
  /// Check the flown segments during the search, not only the waypoints: a segment that
  /// cuts a no-fly zone (SegmentZoneIntersector) counts as a violation like a waypoint inside one,
  /// and the altitude condition also holds at every segment's midpoint.
  bool segment_checks = true;
  /// Keep the best strictly successful plan met during the search (the optimizer's best
  /// polyline is checked with FCL, at most once an iteration, when it changed and is
  /// feasible) and prefer it at the end.
  bool strict_archive = false;
  /// Keep the best point met whose waypoints satisfy all five conditions on the scenario as
  /// given, with no segment cutting a zone, and prefer it at the end over a final best that
  /// is not strictly successful.
  bool feasible_archive = true;
  /// If the final plan is not strictly successful, try a short local repair of it.
  bool repair = true;

  RefineOptions refine;          ///< the local refinement of every algorithm's runs
  ResolutionOptions resolution;  ///< the refinement's finer resolutions

  PsoOptions pso;  ///< hhpso, heuristic-pso, hybrid-pso
  /// One options family per line of HHPSO_OPTIMIZERS (optimizers/algorithms.hpp), named as
  /// its algorithm: GaOptions ga, CipsoOptions cipso, JadeOptions jade, CipdeOptions cipde,
  /// MwpsOptions mwps.
#define HHPSO_OPTIONS_MEMBER(Class, name, description) Class::Options name;
  HHPSO_OPTIMIZERS(HHPSO_OPTIONS_MEMBER)
#undef HHPSO_OPTIONS_MEMBER

  /// The paper-exact configuration of `algorithm`: every switch the paper does not have is
  /// off: no margins, pure penalty comparisons, no segment checks, no archives, no repair,
  /// no refinement, no clearance floor at initialization and no velocity clamp (pso.velocity_clamp = 0).
  /// Where the paper is silent the choice stays hhpso's: bounds handling clamps a
  /// coordinate that leaves the box and zeroes that velocity component; the first injection
  /// is half the swarm; Δd = 5 m; the scenario's own constants (H_safe, θ_max, ζ1, ζ2, σ).
  static PlannerOptions paper(const std::string& algorithm = "hhpso");

  /// `problem` with its waypoints fitted to `scenario` when auto_size is on.
  ProblemOptions sized_problem(const Scenario& scenario) const;

  using Pieces = PsoOptions::Pieces;
  /// These options with what the algorithm decides filled in where they are unset (the PSO
  /// variants' pieces: OptimizerInfo::decide): what its optimizer is built from.
  PlannerOptions decided() const;
  /// The PSO pieces after applying the algorithm's defaults to the unset switches.
  Pieces pieces() const;
  /// λ_1: pso.first_injection, or particles / 2 when unset.
  double first_injection_count() const { return pso.first_injection_count(particles); }
  /// What every run's optimizer is built with besides its options family, with the route
  /// seeds prepared for it (may be null).
  OptimizerContext context(const DecisionMatrix* route_seeds = nullptr) const;

  /// The fitness evaluations of an HHPSO run with these sizes and PSO settings: N initial
  /// ones, then per iteration N moves, N/2 mutations and round(λ_α) injections (1294 at the
  /// defaults). The budget of baselines whose generation costs more than one evaluation per
  /// individual.
  long matched_evaluations() const;

  /// The field table of the shared scalar settings (particles … repair; the nested structs
  /// have their own, the seed, algorithm, bounds, problem and cancel token are checked apart).
  static const OptionFields<PlannerOptions>& fields();
  /// Throws InvalidInput naming the first bad option and its value: the algorithm's name,
  /// the shared settings' table, then each nested struct's own validate(). Besides the rules
  /// of each option, the sizes have upper limits (hhpso::Limits, limits.hpp) so that no
  /// option can make a plan allocate without bound or run for days.
  void validate() const;
  /// A time or evaluation budget is set.
  bool budgeted() const { return time_budget_ms > 0 || evaluation_budget > 0; }
  /// True if the cancel token was raised.
  bool cancelled() const { return cancel && cancel->cancelled(); }
};

}  // namespace hhpso
