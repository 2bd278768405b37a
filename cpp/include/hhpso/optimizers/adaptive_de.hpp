#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/option_fields.hpp"

namespace hhpso {

class Search;

/// The adaptive differential evolution loop JADE [12] and CIPDE [13] share (Zhang &
/// Sanderson 2009, Algorithm 2; Zheng et al. 2017): a population initialized uniformly in
/// the bounds and, each generation,
/// - CR_i ~ N(μ_CR, 0.1) truncated to [0, 1] and F_i ~ Cauchy(μ_F, 0.1), drawn again while
///   F_i <= 0 and truncated to 1;
/// - the mutant v_i = x_i + F_i (g_i − x_i) + F_i (x_r1 − x̃_r2), with the guide g_i of the
///   derived algorithm, r1 ≠ i from the population and r2 ≠ i, r1 from the population and the
///   archive together; binomial crossover with CR_i and one forced gene j_rand; the trial is
///   brought into the bounds by the search layer and evaluated;
/// - after all trials, a trial better than its parent (Search::better under the generation's
///   r) replaces it; the parent enters the archive and CR_i, F_i enter S_CR, S_F; the archive
///   is cut back to its size by removing random members;
/// - μ_CR ← (1 − c) μ_CR + c · mean(S_CR), μ_F ← (1 − c) μ_F + c · Σ F² / Σ F (Lehmer mean),
///   both only when S is not empty.
/// One evaluation per individual per generation: the budget is N × (iterations + 1).
class AdaptiveDe : public Optimizer {
 public:
  using Matrix = DecisionMatrix;

  struct Settings {
    double mu_cr, mu_f, c, archive_factor;
  };
  /// A population of context.particles in `dimension` coordinates.
  AdaptiveDe(const OptimizerContext& context, int dimension, const Settings& settings);

  void initialize(Search& search, double r) override;
  void step(Search& search, double progress, double r) override;
  void finish(Search& search, double r) override { select_best(search, r); }
  BestPoint best() const override { return {x_.row(best_).data(), f_[best_], cv_[best_]}; }

  // State, for tests.
  double mu_cr() const { return mu_cr_; }
  double mu_f() const { return mu_f_; }
  int archive_size() const { return archive_count_; }
  int archive_capacity() const { return archive_capacity_; }
  /// The archive's members are its first archive_size() rows.
  const Matrix& archive() const { return archive_; }
  const Matrix& population() const { return x_; }
  const Eigen::VectorXd& objectives() const { return f_; }
  const Eigen::VectorXd& constraint_values() const { return cv_; }
  /// CR and F of the trials that replaced their parents in the last generation.
  const std::vector<double>& successful_cr() const { return success_cr_; }
  const std::vector<double>& successful_f() const { return success_f_; }

 protected:
  /// Called once a generation after ranking(), before the trials.
  virtual void prepare(Search& /*search*/) {}
  /// The guide g_i of individual i (a pointer into storage that stays valid for the trial).
  virtual const double* guide(Search& search, int i) = 0;
  /// The population's indices, best first under the generation's r.
  const std::vector<int>& ranking() const { return order_; }
  int size() const { return static_cast<int>(x_.rows()); }
  int dimension() const { return static_cast<int>(x_.cols()); }

 private:
  void select_best(const Search& search, double r);
  void add_to_archive(int parent);

  Settings settings_;
  double mu_cr_, mu_f_;
  Matrix x_, trial_x_;
  Eigen::VectorXd f_, cv_, trial_f_, trial_cv_, cr_, fw_;
  int best_ = 0;
  Matrix archive_;  // capacity + N rows: a generation's parents enter before the cut
  int archive_capacity_ = 0, archive_count_ = 0;
  std::vector<int> order_;
  std::vector<double> success_cr_, success_f_;
};

}  // namespace hhpso
