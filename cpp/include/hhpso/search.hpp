#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/planner_options.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/result.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/tightened_scenario.hpp"  // tightened_scenario: the problem the search sees

namespace hhpso {

/// Penalty factor at schedule progress p in (0, 1]: 10 p² with the schedule (eq. 31, p =
/// α / I_max), the final 10 without.
double scheduled_penalty(double progress, bool schedule);

/// The problems of one plan, built once and shared (read-only) by all its runs: `report`
/// on the scenario as given, on which results are evaluated, and `search`, the one the
/// optimizers see: the same object, or the scenario with its zones inflated by
/// margins.nfz plus the vehicle's collision radius. The other margins are offsets of g1..g4
/// inside Search::evaluate.
class SearchProblems {
 public:
  SearchProblems(const Scenario& scenario, const PlannerOptions& options);
  SearchProblems(const SearchProblems&) = delete;
  SearchProblems& operator=(const SearchProblems&) = delete;

  const Problem& report() const { return report_; }
  const Problem& search() const { return tightened_ ? *tightened_ : report_; }

 private:
  Problem report_;
  std::unique_ptr<Problem> tightened_;
};

/// The search layer between a Problem and an optimizer, shared by every optimizer: it turns
/// the paper's success into strict success for all of them alike. It evaluates points with
/// the margins and segment checks (and counts the evaluations), compares them (feasibility
/// first or pure penalty), handles the bounds, owns the random generator, keeps the
/// archives and the history, and makes the final choice among the optimizer's best and the
/// archived points, with a repair when none is strictly successful.
///
/// One run at a time; each thread uses its own Search (the problems are shared).
class Search {
 public:
  /// Populations are evaluated in chunks of at most this many paths (a multiple of
  /// CostModel::kBatchBlock, so that a chunk's stride is no larger).
  static constexpr int kMaxChunk = 64;
  static_assert(kMaxChunk % CostModel::kBatchBlock == 0, "the stride of a chunk must stay within kMaxChunk");

  using Clock = std::chrono::steady_clock;

  /// Both problems must outlive the Search and have the same sizes.
  Search(const Problem& search, const Problem& report, const PlannerOptions& options);

  // What optimizers use.
  const Problem& problem() const { return *search_; }  ///< the searched problem
  const Problem& report() const { return *report_; }   ///< the scenario as given
  const PlannerOptions& options() const { return options_; }
  int dimension() const { return search_->dimension(); }
  const double* lower() const { return search_->lower().data(); }
  const double* upper() const { return search_->upper().data(); }
  std::mt19937_64& rng() { return rng_; }
  /// Evaluate ξ (counts as one evaluation): F, and the search's constraint value: CV with
  /// the margins applied (g1..g4 offset by them) and, with segment_checks, g4 taken over the
  /// segments' midpoints too and the number of segments cutting a zone added. Updates the
  /// feasible archive.
  void evaluate(const double* xi, double& f, double& cv);
  /// The same for `count` points at once (xs row-major, count × dimension()), through the
  /// batch hot path: f[k], cv[k] and the archive exactly as `count` calls of evaluate() in
  /// order would give them, faster. Optimizers evaluate whole populations with it.
  void evaluate_batch(const double* xs, int count, double* f, double* cv);
  /// True if (fa, cva) is better than (fb, cvb) under penalty r (feasibility first if on).
  bool better(double fa, double cva, double fb, double cvb, double r) const;
  /// Bring x back into the box with options().bounds; v (may be null) as the rule says.
  void enforce_bounds(double* x, double* v);
  /// ξ uniform in the box (the baselines' and hybrid-PSO's initialization).
  void sample_uniform(double* xi);

  /// Seed the generator and clear the counters, archives and history (run() does it).
  void reset(std::uint64_t seed);
  /// One complete run of `optimizer` from `seed`: with options().time_budget_ms > 0 until
  /// that budget is spent, else options().iterations iterations.
  Result run(Optimizer& optimizer, std::uint64_t seed);
  /// The same with an explicit deadline (Clock::time_point::max() = iteration count).
  Result run(Optimizer& optimizer, std::uint64_t seed, Clock::time_point start, Clock::time_point deadline);
  /// options().iterations iterations with their schedules, cut short at the deadline or when
  /// `max_evaluations` (> 0) would be passed: what a budget's portfolio runs are, so that a
  /// larger budget replays a smaller one's runs and goes on. A budget that the
  /// initialization shows too short for the iterations gets the schedules stretched over it
  /// (as run() with a deadline) and iterations until it ends.
  Result run_iterations(Optimizer& optimizer, std::uint64_t seed, Clock::time_point deadline, long max_evaluations);

  long evaluations() const { return evaluations_; }
  /// The feasible archive: the best point met whose waypoints satisfy all five conditions
  /// on the scenario as given with no segment cutting a zone (null if none yet).
  const Eigen::VectorXd* feasible_point() const { return have_feasible_ ? &feasible_x_ : nullptr; }
  /// The strict archive: the best strictly successful best point (null if none yet).
  const Eigen::VectorXd* strict_point() const { return have_strict_ ? &strict_x_ : nullptr; }
  /// Check the optimizer's best for the strict archive if it changed (a full evaluation).
  void check_strict_candidate(const BestPoint& best);
  /// Append the best's fitness at r = 10 and CV on the report problem to the history.
  void record_history(const BestPoint& best);
  /// The final choice among `best` and the archives (strict success first), then a repair
  /// of each candidate in turn while none is strictly successful.
  Result choose(const double* best_x, std::uint64_t seed);
  /// Distance of ξ from strict success on the report problem without FCL (0 when strict;
  /// counts as one evaluation).
  double strict_violation(const double* xi);

 private:
  /// The loop of both runs: `by_clock`, the schedules follow the elapsed share of
  /// [start, deadline]; else the iteration count, and the deadline and the evaluation cap
  /// only end the run early.
  Result run_loop(Optimizer& optimizer, std::uint64_t seed, Clock::time_point start, Clock::time_point deadline,
                  bool by_clock, long max_evaluations);
  /// The segment checks of `count` paths (a structure of arrays of the given stride, as
  /// Problem::BatchWorkspace::waypoints; one row-major n × 3 path is stride 1): cuts[p], the
  /// segments of path p that cut a zone, and g4[p] (which comes in as its g4_altitude) raised
  /// by the clearance at the segments' midpoints. The same operations for each path, across
  /// the paths in loops that vectorize. g4 needs room for `stride` values.
  void segment_checks(const double* waypoints, int stride, int count, int* cuts, double* g4) const;
  /// The search's F and CV of ξ from its breakdown (and, with segment checks, their `cuts`
  /// and `g4`), and the feasible archive's update: the shared half of evaluate().
  void finish_evaluation(const double* xi, const Evaluation& e, int cuts, double g4, double& f, double& cv);
  /// Move ξ to strict success if a short local search can; true if it did.
  bool repair(Eigen::VectorXd& xi);

  const Problem* search_;
  const Problem* report_;
  PlannerOptions options_;
  bool tight_ = false;  // the search's CV differs from the report's
  Problem::Workspace ws_, report_ws_;
  Problem::BatchWorkspace batch_;
  std::vector<int> cuts_;  // segment_checks' results for a batch
  std::vector<double> g4_;
  Evaluation eval_;
  std::mt19937_64 rng_;
  long evaluations_ = 0;
  // The best point last checked for the strict archive and last recorded in the history:
  // a best that has not moved is neither checked nor evaluated again.
  Eigen::VectorXd checked_x_, recorded_x_;
  bool have_checked_ = false, have_recorded_ = false;
  Eigen::VectorXd strict_x_;
  double strict_fitness_ = 0;
  bool have_strict_ = false;
  Eigen::VectorXd feasible_x_;
  double feasible_f_ = 0;
  bool have_feasible_ = false;
  double report_f_ = 0, report_cv_ = 0;  // the recorded best on the report problem
  std::vector<double> history_f_, history_cv_;
};

}  // namespace hhpso
