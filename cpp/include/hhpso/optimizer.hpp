#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hhpso/problem.hpp"
#include "hhpso/result.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/segment_zone_test.hpp"

namespace hhpso {

/// What happens to a coordinate that leaves the search box [lower, upper]. Shared by every
/// optimizer (HHPSO and its ablations here, the baselines later) so that all search the
/// same space in the same way.
enum class BoundsHandling {
  Clamp,    ///< put it on the bound and zero that velocity component
  Reflect,  ///< mirror it back inside and reverse that velocity component
  Random,   ///< redraw it uniformly inside and zero that velocity component
};

std::string to_string(BoundsHandling handling);
/// "clamp", "reflect" or "random"; InvalidInput otherwise.
BoundsHandling bounds_handling_from_string(const std::string& name);

/// Bring x (dim values) back into [lower, upper] with the given rule. `v` (the velocity,
/// may be null) is adjusted as the rule says. `rng` is only used by Random.
void enforce_bounds(double* x, double* v, const double* lower, const double* upper, int dim,
                    BoundsHandling handling, std::mt19937_64& rng);

/// Constraint margins used during the search only (the reported evaluation is always on the
/// scenario as given). They make the optimizer aim a little inside the feasible set, which
/// is what turns the paper's "success" into strict success: the paper's squared penalty
/// barely notices a hair's violation, and a zone's corner can be cut between waypoints.
struct ConstraintMargins {
  double altitude = 0.0;  ///< metres added to H_safe
  double slope = 0.0;     ///< subtracted from the max climb slope, added to the min glide slope
  double turn = 0.0;      ///< radians subtracted from θ_max
  double nfz = 0.0;       ///< metres every no-fly zone is inflated by (footprint and z range)

  bool any() const { return altitude != 0.0 || slope != 0.0 || turn != 0.0 || nfz != 0.0; }
};

/// The scenario with its constraints tightened by `margins` (zones inflated, limits
/// narrowed). Objectives are unchanged.
Scenario tightened_scenario(const Scenario& scenario, const ConstraintMargins& margins);

/// Options of hhpso::plan. Defaults are the paper's settings (Table 1, section 4.1) plus the
/// choices the paper leaves open, taken by measurement (benchmarks/RESULTS-planner.md).
/// The pieces of HHPSO are separate switches; when a switch is unset the algorithm name
/// decides it (see PlannerOptions::pieces()).
struct PlannerOptions {
  /// "hhpso", "heuristic-pso" (heuristic initialization, plain PSO with a fixed penalty)
  /// or "hybrid-pso" (uniform initialization, all hybrid operators).
  std::string algorithm = "hhpso";
  int particles = 30;      ///< N
  int iterations = 25;     ///< I_max (without a time budget)
  int waypoints = 35;      ///< n
  int control_points = ProblemOptions{}.control_points;  ///< decision control points (m − 1)
  std::uint64_t seed = 0;
  /// Wall-clock budget for the whole plan in milliseconds; 0 = off (run `iterations`).
  /// With a budget the planner iterates until time is up, the penalty schedule and the
  /// injection decay stretched over the budget, and returns the best plan found.
  double time_budget_ms = 0.0;
  int restarts = 1;  ///< independent runs (seeds derived from seed and restart index)
  int threads = 1;   ///< threads the restarts run on (never changes the result)

  // PSO (eq. 21–22, Table 1).
  double w = 1.0;
  double c1 = 1.5;
  double c2 = 1.5;
  /// |v_d| <= velocity_clamp × (upper_d − lower_d); 0 = no clamp.
  double velocity_clamp = 0.03;
  BoundsHandling bounds = BoundsHandling::Clamp;

  // Hybrid operators (eq. 31–33, Table 1).
  double cauchy_scale = 2.0;       ///< γ of eq. 32 (metres)
  double injection_decay = 0.9;    ///< ζ of eq. 33
  /// λ_1 in particles (λ is rounded each iteration); unset = half the swarm.
  std::optional<double> first_injection;

  // Heuristic initialization (section 3.2).
  double mission_margin = 5.0;     ///< Δd of eq. 24–25 (metres)
  /// Keep initial control points at least H_safe above the terrain (the paper's z rule is a
  /// random walk in clearance that can start below ground).
  bool init_clearance_floor = true;

  // The pieces; unset = decided by `algorithm`.
  std::optional<bool> heuristic_init;    ///< section 3.2 rules (else uniform in the bounds)
  std::optional<bool> penalty_schedule;  ///< r_α = 10 α²/I_max² (else r = 10 throughout)
  std::optional<bool> mutation;          ///< Cauchy mutation of the worse half
  std::optional<bool> injection;         ///< injection of λ_α new particles

  // Beyond the paper (DESIGN.md): what each buys is measured in RESULTS-planner.md.
  /// Search margins; default: aim 0.1 m above H_safe, so that the flown segments clear the
  /// rugged terrain between the checked points too.
  ConstraintMargins margins = {0.1, 0.0, 0.0, 0.0};
  /// Compare personal/global bests feasibility first (a feasible point beats an infeasible
  /// one; feasible by objective; infeasible by penalized fitness). Off = pure penalty.
  bool feasibility_first = true;
  /// Check the flown segments during the search, not only the waypoints: a segment that
  /// cuts a no-fly zone (SegmentZoneTest) counts as a violation like a waypoint inside one,
  /// and the altitude condition also holds at every segment's midpoint.
  bool segment_checks = true;
  /// Keep the best strictly successful plan met during the search (the global best's
  /// polyline is checked with FCL, at most once an iteration, when it changed and is
  /// feasible) and prefer it at the end.
  bool strict_archive = false;
  /// Keep the best point met whose waypoints satisfy all five conditions on the scenario as
  /// given, with no segment cutting a zone (known from each evaluation at no extra cost when
  /// margins or segment checks make the search's CV differ), and prefer it at the end over a
  /// final best that is not strictly successful.
  bool feasible_archive = true;
  /// If the final plan is not strictly successful, try a short local repair of it.
  bool repair = true;

  /// The paper-exact configuration: no margins, pure penalty, no segment checks, no
  /// archives, no repair, no clearance floor at initialization.
  static PlannerOptions paper(const std::string& algorithm = "hhpso");

  struct Pieces {
    bool heuristic_init, penalty_schedule, mutation, injection;
  };
  /// The pieces after applying the algorithm's defaults to the unset switches.
  Pieces pieces() const;
  /// λ_1: first_injection, or particles / 2 when unset.
  double first_injection_count() const {
    return first_injection ? *first_injection : 0.5 * particles;
  }

  /// Throws InvalidInput naming the first bad option and its value.
  void validate() const;
};

/// The algorithms plan() knows.
const std::vector<std::string>& algorithm_names();

/// Seed of restart k of a plan seeded `seed` (splitmix64 of both), so that a restart's run
/// does not depend on which thread runs it.
std::uint64_t restart_seed(std::uint64_t seed, int restart);

/// The order plans are ranked in when choosing among restarts: strict success, then
/// success, then fitness at r = 10 (then the lower restart index). True if a is better.
bool better_result(const Result& a, const Result& b);

/// Run restarts 0..K−1 of `run` (called as run(restart_index)) on `threads` threads and
/// return the best by better_result. Exceptions in a run are rethrown. Shared by the
/// optimizers so that restarts and threading behave the same for all of them.
Result run_restarts(int restarts, int threads, const std::function<Result(int)>& run);

}  // namespace hhpso
