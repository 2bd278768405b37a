#pragma once

#include <chrono>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hhpso/heuristic_init.hpp"
#include "hhpso/optimizer.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/result.hpp"

namespace hhpso {

/// The population of a PSO run: positions, velocities, personal bests and the global best.
/// Each point carries its objective F and constraint value CV separately, so its penalized
/// fitness F + r·CV under any penalty factor r is known without re-evaluating.
struct Swarm {
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Matrix x, v, best_x;                 // N × dim
  Eigen::VectorXd f, cv, best_f, best_cv;
  Eigen::VectorXd global_x;
  double global_f = 0, global_cv = 0;

  int size() const { return static_cast<int>(x.rows()); }
  int dimension() const { return static_cast<int>(x.cols()); }
};

/// HHPSO (Algorithm 1) with its pieces switchable: heuristic-PSO and hybrid-PSO are this
/// optimizer with pieces off. One run per object at a time; each thread uses its own.
///
/// `report` is the problem on the scenario as given, on which the history and the result
/// are evaluated; `search` is the one the swarm optimizes: the same object, or the scenario
/// with its zones inflated by margins.nfz (tightened_scenario). The other margins are
/// applied to g1..g4 directly. Both problems must outlive the optimizer.
class Hhpso {
 public:
  using Clock = std::chrono::steady_clock;

  Hhpso(const Problem& search, const Problem& report, const PlannerOptions& options);

  /// One complete run from `seed`. With options.time_budget_ms > 0 (or a deadline given),
  /// iterates until the deadline; else runs options.iterations iterations.
  Result run(std::uint64_t seed);
  Result run(std::uint64_t seed, Clock::time_point start, Clock::time_point deadline);

  // The pieces, public so that tests can drive them one by one.

  /// Seed the generator and draw the initial swarm (velocities 0, personal bests = positions).
  void initialize(std::uint64_t seed);
  /// Penalty factor at schedule progress p in (0, 1]: 10 p² with the schedule, 10 without.
  /// In an iteration run, iteration α of I_max has p = α / I_max (eq. 31).
  double penalty(double progress) const;
  /// λ at schedule progress p: λ_1 ζ^(p·I_max − 1), i.e. λ_α = λ_1 ζ^(α−1) (eq. 33).
  double injection_count(double progress) const;
  /// Re-select the global best among the personal bests (and itself) under penalty r.
  void select_global(double r);
  /// One PSO move of every particle (eq. 21–22) with clamping and bounds; evaluates them
  /// and updates personal and global bests.
  void move(double r);
  /// Cauchy mutation of the worse half (eq. 32): a trial replaces a particle (velocity reset)
  /// only if it is better under r. Returns the number of accepted trials.
  int mutate(double r);
  /// Draw `count` new particles (heuristic or uniform, as the initialization) and keep the
  /// best N of the swarm and them together; a replaced particle's memory is dropped.
  /// Returns how many new particles entered the swarm.
  int inject(int count, double r);

  /// True if (fa, cva) is better than (fb, cvb) under penalty r (feasibility first if on).
  bool better(double fa, double cva, double fb, double cvb, double r) const;

  const Swarm& swarm() const { return swarm_; }
  Swarm& swarm() { return swarm_; }
  long evaluations() const { return evaluations_; }
  const PlannerOptions& options() const { return options_; }
  const PlannerOptions::Pieces& pieces() const { return pieces_; }
  /// Evaluate ξ for the search (counts as one evaluation): F, and the search's constraint
  /// value: CV with the margins applied (g1..g4 offset by them) and, with segment_checks,
  /// g4 taken over the segments' midpoints too and the number of segments cutting a zone
  /// added.
  void evaluate(const double* xi, double& f, double& cv);

 private:
  void draw(double* xi);
  void consider_global(const double* xi, double f, double cv, double r);
  void check_strict_candidate();
  void record_history();
  /// Distance of ξ from strict success on the report problem without FCL (0 when strict).
  double strict_violation(const double* xi);
  /// Move ξ to strict success if a short local search can; true if it did.
  bool repair(Eigen::VectorXd& xi);

  const Problem* search_;
  const Problem* report_;
  PlannerOptions options_;
  PlannerOptions::Pieces pieces_;
  HeuristicInitializer init_;
  SegmentZoneTest zones_;
  bool tight_ = false;  // the search's CV differs from the report's
  Problem::Workspace ws_, report_ws_;
  Evaluation eval_;
  std::mt19937_64 rng_;
  Swarm swarm_;
  long evaluations_ = 0;
  bool global_changed_ = false;  // since the last strict check
  bool history_dirty_ = false;   // since the last history entry
  // Best strictly successful plan met (strict_archive).
  Eigen::VectorXd strict_x_;
  double strict_fitness_ = 0;
  bool have_strict_ = false;
  // Best point feasible on the scenario as given, segments included (feasible_archive).
  Eigen::VectorXd feasible_x_;
  double feasible_f_ = 0;
  bool have_feasible_ = false;
  // Indices and scratch for sorting, preallocated.
  std::vector<int> order_, inject_order_;
  Swarm::Matrix new_x_;
  Eigen::VectorXd new_f_, new_cv_, trial_, leader_, vmax_;
  // The global best on the report problem (history), refreshed when it changes.
  double report_f_ = 0, report_cv_ = 0;
  std::vector<double> history_f_, history_cv_;
};

/// Plan a path on `scenario`: validates the options, builds the problem once, runs
/// `restarts` independent runs of the algorithm on `threads` threads and returns the best
/// (strict success, then success, then fitness). The result for a seed does not depend on
/// the thread count (without a time budget).
Result plan(const Scenario& scenario, const PlannerOptions& options = {});

}  // namespace hhpso
