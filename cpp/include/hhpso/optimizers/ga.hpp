#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/option_fields.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

class Search;

/// GA [10] (Table 1: α = 0.5, β = 0.5, fr = 10): real-coded, generational, elitist. How each
/// Table 1 value is read is documented with Ga below.
struct GaOptions {
  double crossover = 0.5;        ///< α of the BLX-α blend crossover
  double mutation = 0.5;         ///< β: probability that a child is mutated
  double elite_percent = 10.0;   ///< fr: share of the population kept as elites (percent)
  double mutation_scale = 0.05;  ///< Gaussian mutation σ as a fraction of each bound's range

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<GaOptions>& fields();
  /// Throws InvalidInput naming the first bad field ("ga.mutation") and its value.
  void validate() const;
};

/// GA [10]: a real-coded generational genetic algorithm with elitism, on the same encoding
/// and fitness as HHPSO. [10] is cited by the HHPSO paper for its initial-population
/// enhancement; as a baseline the HHPSO paper starts every baseline from uniform
/// initialization in the bounds, so that enhancement is not used.
///
/// Each generation: the best ceil(fr % of N) individuals are kept unchanged (elites, not
/// re-evaluated); every other child comes from two parents chosen by binary tournament
/// (Search::better under the generation's r), by BLX-α blend crossover (each gene uniform in
/// [lo − α I, hi + α I], I = hi − lo of the parents' genes), and is mutated with probability
/// β by Gaussian noise of σ = mutation_scale × range on every gene; the search layer brings it
/// into the bounds and evaluates it.
///
/// Table 1 gives α = 0.5, β = 0.5, fr = 10 without their definitions (the supplementary
/// tables are not available); they are read as BLX-α's α, the per-child mutation
/// probability and the elite share in percent. mutation_scale = 0.05 is our choice.
/// Budget: at most N evaluations a generation (N − elites; 705 in all at the defaults).
class Ga final : public Optimizer {
 public:
  using Matrix = DecisionMatrix;
  using Options = GaOptions;

  /// On `problem`'s box (the searched problem).
  Ga(const Problem& problem, const GaOptions& options, const OptimizerContext& context);

  void initialize(Search& search, double r) override;
  void step(Search& search, double progress, double r) override;
  void finish(Search& search, double r) override { select_best(search, r); }
  BestPoint best() const override { return {x_.row(best_).data(), f_[best_], cv_[best_]}; }

  int elites() const { return elites_; }
  const Matrix& population() const { return x_; }

 private:
  int tournament(Search& search, double r) const;
  void select_best(const Search& search, double r);

  GaOptions options_;
  int elites_;
  Matrix x_, next_x_;
  Eigen::VectorXd f_, cv_, next_f_, next_cv_, sigma_;
  int best_ = 0;
  std::vector<int> order_;
};

}  // namespace hhpso
