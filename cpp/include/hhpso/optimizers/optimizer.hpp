#pragma once

#include <Eigen/Core>

namespace hhpso {

class Search;

/// Decision vectors, one a row (Search::dimension() values each).
using DecisionMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// What every optimizer is built with besides its own options (the one constructor shape
/// of the family: `(const Problem&, const Options&, const OptimizerContext&)`): the settings
/// the plan shares and what the planner prepared for the run.
struct OptimizerContext {
  int particles = 30;   ///< population size N
  int iterations = 25;  ///< I_max (the schedules' length without a time budget)
  /// HHPSO's fitness evaluations at these sizes (PlannerOptions::matched_evaluations): the
  /// budget of an optimizer whose generation costs more than one evaluation per individual.
  long matched_evaluations = 1294;
  /// Route seeds (RouteSeed::fit of the searched problem; null when the world needs none):
  /// an optimizer with a heuristic initialization may start part of its population from
  /// them. They must outlive the optimizer.
  const DecisionMatrix* route_seeds = nullptr;

  /// Throws InvalidInput naming a size out of its range (hhpso::Limits).
  void validate() const;
};

/// A point an optimizer holds: its decision vector (Search::dimension() values), its
/// objective F and its constraint value as the search layer computed them.
struct BestPoint {
  const double* x = nullptr;
  double f = 0.0;
  double cv = 0.0;
};

/// The minimum an optimizer implements; the search layer (Search::run) provides the rest:
/// seeding, iteration counting and time budgets, the penalty schedule, evaluation counting,
/// margins and segment checks, archives, history, the final choice and the repair. Every
/// optimizer evaluates through Search::evaluate, compares through Search::better, keeps
/// points in the box through Search::enforce_bounds and draws from Search::rng, so they all
/// solve the same problem in the same way and differ only in how they move.
class Optimizer {
 public:
  virtual ~Optimizer() = default;

  /// Draw and evaluate the initial population. `r` is the first iteration's penalty.
  virtual void initialize(Search& search, double r) = 0;
  /// One iteration (generation) at schedule progress p in (0, 1] (α / I_max, or the elapsed
  /// fraction of a time budget) under penalty factor r.
  virtual void step(Search& search, double progress, double r) = 0;
  /// Called once after the last step with the final penalty factor.
  virtual void finish(Search& /*search*/, double /*r*/) {}
  /// The best point found so far (what the run reports and the archives watch).
  virtual BestPoint best() const = 0;
  /// Whether the penalty factor follows the schedule r_α = 10 α²/I_max² (eq. 31) or stays
  /// at the final r = 10.
  virtual bool penalty_schedule() const { return true; }
};

}  // namespace hhpso
