#pragma once

#include <Eigen/Core>

#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/option_fields.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

class Search;

/// CIPSO [18] (Table 1: w in [0.4, 0.9], c in [0.5, 3.5]); how they are read: Cipso below.
struct CipsoOptions {
  double w_max = 0.9, w_min = 0.4;  ///< inertia, linearly decreasing over the run
  double c_max = 3.5, c_min = 0.5;  ///< c1 falls from c_max to c_min, c2 rises from c_min to c_max
  double mutation_rate = 0.1;       ///< probability that a moved particle is chaotically mutated
  double mutation_scale = 0.1;      ///< chaotic mutation amplitude, fraction of each range
  double velocity_clamp = 0.2;      ///< |v_d| <= velocity_clamp × range_d

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<CipsoOptions>& fields();
  /// Throws InvalidInput naming the first bad field ("cipso.w_max") and its value.
  void validate() const;
};

/// CIPSO [18]: the comprehensively improved PSO for UAV path planning in war scenarios, as
/// the HHPSO paper summarizes it: a PSO with chaos-based logistic-map initialization and
/// mutation, with Table 1's w in [0.4, 0.9] and c in [0.5, 3.5].
///
/// - Initialization: the logistic map z ← 4 z (1 − z), one chaotic sequence per dimension
///   started at a uniform z_0 and iterated from particle to particle; x = lower + z × range,
///   inside the bounds. This is CIPSO's own published initialization, kept instead of the
///   uniform one of the other baselines. Velocities start at zero.
/// - Moves: v = w v + c1 r1 (pb − x) + c2 r2 (gb − x), |v_d| <= velocity_clamp × range_d,
///   with w falling linearly from w_max = 0.9 to w_min = 0.4 over the run and time-varying
///   acceleration (c1 from c_max = 3.5 to c_min = 0.5, c2 from 0.5 to 3.5): our reading of
///   Table 1's ranges.
/// - Chaotic mutation: a moved particle is, with probability mutation_rate (0.1, our choice),
///   displaced by (2 z_d − 1) × mutation_scale × (1 − progress) × range_d on every gene, z_d
///   the particle's own logistic-map state, before it is evaluated (no extra evaluation).
/// Personal and global bests by Search::better under the generation's r; bounds by the
/// search layer. Budget: N evaluations a generation (780 in all at the defaults).
class Cipso final : public Optimizer {
 public:
  using Matrix = DecisionMatrix;
  using Options = CipsoOptions;

  /// On `problem`'s box (the searched problem).
  Cipso(const Problem& problem, const CipsoOptions& options, const OptimizerContext& context);

  void initialize(Search& search, double r) override;
  void step(Search& search, double progress, double r) override;
  void finish(Search& search, double r) override;
  BestPoint best() const override { return {global_x_.data(), global_f_, global_cv_}; }

  const Matrix& positions() const { return x_; }

 private:
  double next_chaos(Search& search, double& z);
  void consider_global(const Search& search, const double* x, double f, double cv, double r);

  CipsoOptions options_;
  Eigen::VectorXd lower_, range_, vmax_;
  Matrix x_, v_, best_x_, chaos_;
  Eigen::VectorXd f_, cv_, best_f_, best_cv_, global_x_, leader_;
  double global_f_ = 0, global_cv_ = 0;
};

}  // namespace hhpso
