#pragma once

#include <Eigen/Core>

#include "hhpso/optimizers/adaptive_de.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

/// CIPDE [13] (Zheng et al. 2017; Table 1: μ_F = 0.7, μ_CR = 0.5, c = 0.1); the choices:
/// Cipde below.
struct CipdeOptions {
  double mu_f = 0.7;            ///< initial μ_F
  double mu_cr = 0.5;           ///< initial μ_CR
  double c = 0.1;               ///< adaptation rate of μ_CR and μ_F
  int collective = 3;           ///< m: the best m individuals form the collective vector (at most N)
  double archive_factor = 1.0;  ///< archive size = archive_factor × population (0 = no archive)

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<CipdeOptions>& fields();
  /// Throws InvalidInput naming the first bad field ("cipde.collective") and its value.
  void validate() const;
};

/// CIPDE [13]: L. M. Zheng, S. X. Zhang, K. S. Tang and S. Y. Zheng, "Differential evolution
/// powered by collective information", Information Sciences 399, 13–29, 2017.
///
/// DE/current-to-ci_mbest/1: the guide of every individual is the collective vector of the
/// m best, x_ci = Σ_k w_k x_(k) with rank weights w_k = (m − k + 1) / Σ_j j (k = 1 best),
/// instead of a single (p)best; with the archive and the JADE-style adaptation of μ_CR and
/// μ_F that [13] builds on (AdaptiveDe holds the loop).
///
/// Choices, with their source:
/// - μ_F = 0.7, μ_CR = 0.5, c = 0.1: Table 1 of the HHPSO paper.
/// - m = 3 (10 % of N = 30) and archive size N: [13]'s description could not be read in
///   full here; m = 3 is our choice, the archive size is JADE's.
/// - Crossover: binomial, as JADE; [13]'s collective-information crossover (used on
///   stagnation) is not reproduced.
/// - Bounds and selection as JADE (see jade.hpp).
/// Budget: N evaluations a generation (780 in all at the defaults).
class Cipde final : public AdaptiveDe {
 public:
  using Options = CipdeOptions;

  Cipde(const Problem& problem, const CipdeOptions& options, const OptimizerContext& context);
  /// The collective vector of the last generation.
  const Eigen::VectorXd& collective() const { return collective_; }

 protected:
  void prepare(Search& search) override;
  const double* guide(Search& /*search*/, int /*i*/) override { return collective_.data(); }

 private:
  int m_;
  Eigen::VectorXd collective_;
};

}  // namespace hhpso
