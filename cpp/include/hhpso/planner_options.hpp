#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hhpso/algorithm.hpp"
#include "hhpso/bounds.hpp"
#include "hhpso/cancel.hpp"
#include "hhpso/heuristic_init.hpp"
#include "hhpso/limits.hpp"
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
  double nfz = 0.0;       ///< metres every no-fly zone is inflated by (footprint and z range), for the waypoints and, with segment_checks, the segments between them

  bool any() const { return altitude != 0.0 || slope != 0.0 || turn != 0.0 || nfz != 0.0; }
};

/// Settings of the PSO loop behind HHPSO and its ablations (eq. 21–27, 31–33, Table 1).
/// The four pieces are separate switches; when a switch is unset the algorithm decides it
/// (PlannerOptions::pieces()).
struct PsoOptions {
  double w = 1.0;    ///< inertia (Table 1)
  double c1 = 1.5;   ///< cognitive factor (Table 1)
  double c2 = 1.5;   ///< social factor (Table 1)
  /// |v_d| <= velocity_clamp × (upper_d − lower_d) a step; 0 = no clamp (the paper has
  /// none; with w = 1 an unclamped swarm never settles, so the default clamps).
  double velocity_clamp = 0.03;
  double cauchy_scale = 2.0;     ///< γ of eq. 32 (metres)
  double injection_decay = 0.9;  ///< ζ of eq. 33
  /// λ_1 in particles (λ is rounded each iteration); unset = half the swarm.
  std::optional<double> first_injection;
  double mission_margin = 5.0;   ///< Δd of eq. 24–25 (metres; the paper gives no value)
  /// Keep initial control points at least H_safe above the terrain (the paper's z rule is a
  /// random walk in clearance that can start below ground).
  bool init_clearance_floor = true;
  /// How y^R is kept inside the mission band (section 3.2): clamped onto its edges (the
  /// default: it plans better, docs/model.md) or drawn from the window ∩ band.
  LateralBand init_lateral_band = LateralBand::Clamp;
  /// Seed part of the initial swarm with coarse routes where the heuristic cannot reach a
  /// strict plan: a detour through gaps in ground-to-sky zones, or the lengthened path of a
  /// climb or descent too steep for the straight line (RouteSeed, route_seed.hpp). It
  /// triggers only in such worlds: the paper's scenarios plan as without it.
  bool route_seed = true;
  /// Fraction of the initial swarm drawn from the route seeds when they trigger.
  double route_share = 1.0 / 3.0;

  std::optional<bool> heuristic_init;    ///< section 3.2 rules (else uniform in the bounds)
  std::optional<bool> penalty_schedule;  ///< r_α = 10 α²/I_max² (else r = 10 throughout)
  std::optional<bool> mutation;          ///< Cauchy mutation of the worse half
  std::optional<bool> injection;         ///< injection of λ_α new particles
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
  double initial_step = 0.01;  ///< σ0 as a fraction of each coordinate's box range
  int population = 16;         ///< λ, candidates a generation (at least 4 + 3 ln n)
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
};

/// GA [10] (Table 1: α = 0.5, β = 0.5, fr = 10): real-coded, generational, elitist. How each
/// Table 1 value is read is documented in ga.hpp.
struct GaOptions {
  double crossover = 0.5;       ///< α of the BLX-α blend crossover
  double mutation = 0.5;        ///< β: probability that a child is mutated
  double elite_percent = 10.0;  ///< fr: share of the population kept as elites (percent)
  double mutation_scale = 0.05; ///< Gaussian mutation σ as a fraction of each bound's range
};

/// CIPSO [18] (Table 1: w in [0.4, 0.9], c in [0.5, 3.5]); see cipso.hpp.
struct CipsoOptions {
  double w_max = 0.9, w_min = 0.4;  ///< inertia, linearly decreasing over the run
  double c_max = 3.5, c_min = 0.5;  ///< c1 falls from c_max to c_min, c2 rises from c_min to c_max
  double mutation_rate = 0.1;       ///< probability that a moved particle is chaotically mutated
  double mutation_scale = 0.1;      ///< chaotic mutation amplitude, fraction of each range
  double velocity_clamp = 0.2;      ///< |v_d| <= velocity_clamp × range_d
};

/// JADE [12] (Zhang & Sanderson 2009; Table 1: μ_CR = 0.5, μ_F = 0.5, a = 2); see jade.hpp.
struct JadeOptions {
  double mu_cr = 0.5;           ///< initial μ_CR
  double mu_f = 0.5;            ///< initial μ_F
  double c = 0.1;               ///< adaptation rate of μ_CR and μ_F
  double p = 0.05;              ///< the guide is one of the best 100p % (at least one)
  double archive_factor = 2.0;  ///< archive size = archive_factor × population (0 = no archive)
};

/// CIPDE [13] (Zheng et al. 2017; Table 1: μ_F = 0.7, μ_CR = 0.5, c = 0.1); see cipde.hpp.
struct CipdeOptions {
  double mu_f = 0.7;            ///< initial μ_F
  double mu_cr = 0.5;           ///< initial μ_CR
  double c = 0.1;               ///< adaptation rate of μ_CR and μ_F
  int collective = 3;  ///< m: the best m individuals form the collective vector (at most N)
  double archive_factor = 1.0;  ///< archive size = archive_factor × population (0 = no archive)
};

/// mWPS [17] (Table 1: Eliminated-Qty 5, Safari-Wolves-Qty 5); see mwps.hpp.
struct MwpsOptions {
  int eliminated = 5;           ///< worst wolves replaced by new ones each cycle (at most N − 1)
  int scouts = 5;               ///< safari (scout) wolves (at most N − 1)
  int directions = 4;           ///< h: directions a scout tries
  double step_fraction = 0.05;  ///< scouting step as a fraction of each range (raid 2×, siege ½×)
};

/// Options of hhpso::plan: the settings every optimizer shares (sizes, budget, seed,
/// restarts, threads, bounds handling and the strict machinery of the search layer), and
/// one nested struct per algorithm family. Defaults are the paper's settings (Table 1,
/// section 4.1) plus the choices the paper leaves open, taken by measurement
/// (docs/results-planner.md).
struct PlannerOptions {
  Algorithm algorithm = Algorithm::Hhpso;
  int particles = 30;   ///< population size N (every algorithm)
  int iterations = 25;  ///< I_max (without a time budget)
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
  int threads = 1;   ///< threads the restarts run on (never changes the result)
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

  RefineOptions refine;  ///< the local refinement of every algorithm's runs
  ResolutionOptions resolution;  ///< the refinement's finer resolutions

  PsoOptions pso;  ///< hhpso, heuristic-pso, hybrid-pso
  GaOptions ga;
  CipsoOptions cipso;
  JadeOptions jade;
  CipdeOptions cipde;
  MwpsOptions mwps;

  /// The paper-exact configuration of `algorithm`: every switch the paper does not have is
  /// off: no margins, pure penalty comparisons, no segment checks, no archives, no repair,
  /// no refinement, no clearance floor at initialization and no velocity clamp (pso.velocity_clamp = 0).
  /// Where the paper is silent the choice stays hhpso's: bounds handling clamps a
  /// coordinate that leaves the box and zeroes that velocity component; the first injection
  /// is half the swarm; Δd = 5 m; the scenario's own constants (H_safe, θ_max, ζ1, ζ2, σ).
  static PlannerOptions paper(Algorithm algorithm = Algorithm::Hhpso);

  /// `problem` with its waypoints fitted to `scenario` when auto_size is on.
  ProblemOptions sized_problem(const Scenario& scenario) const;

  struct Pieces {
    bool heuristic_init, penalty_schedule, mutation, injection;
  };
  /// The PSO pieces after applying the algorithm's defaults to the unset switches.
  Pieces pieces() const;
  /// λ_1: pso.first_injection, or particles / 2 when unset.
  double first_injection_count() const {
    return pso.first_injection ? *pso.first_injection : 0.5 * particles;
  }

  /// The fitness evaluations of an HHPSO run with these sizes and PSO settings: N initial
  /// ones, then per iteration N moves, N/2 mutations and round(λ_α) injections (1294 at the
  /// defaults). The budget of baselines whose generation costs more than one evaluation per
  /// individual.
  long matched_evaluations() const;

  /// Throws InvalidInput naming the first bad option and its value. Besides the rules of
  /// each option, the sizes have upper limits (hhpso::Limits, limits.hpp) so that no option can make a
  /// plan allocate without bound or run for days.
  void validate() const;
  /// A time or evaluation budget is set.
  bool budgeted() const { return time_budget_ms > 0 || evaluation_budget > 0; }
  /// True if the cancel token was raised.
  bool cancelled() const { return cancel && cancel->cancelled(); }
};

}  // namespace hhpso
