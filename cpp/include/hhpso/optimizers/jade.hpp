#pragma once

#include "hhpso/optimizers/adaptive_de.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

/// JADE [12] (Zhang & Sanderson 2009; Table 1: μ_CR = 0.5, μ_F = 0.5, a = 2); the choices:
/// Jade below.
struct JadeOptions {
  double mu_cr = 0.5;           ///< initial μ_CR
  double mu_f = 0.5;            ///< initial μ_F
  double c = 0.1;               ///< adaptation rate of μ_CR and μ_F
  double p = 0.05;              ///< the guide is one of the best 100p % (at least one)
  double archive_factor = 2.0;  ///< archive size = archive_factor × population (0 = no archive)

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<JadeOptions>& fields();
  /// Throws InvalidInput naming the first bad field ("jade.p") and its value.
  void validate() const;
};

/// JADE [12]: J. Zhang and A. C. Sanderson, "JADE: Adaptive differential evolution with
/// optional external archive", IEEE Trans. Evol. Comput. 13(5), 945–958, 2009.
///
/// DE/current-to-pbest/1 with the optional archive and the adaptation of μ_CR and μ_F
/// (AdaptiveDe holds the loop; this class adds the guide): g_i is drawn uniformly from the
/// best max(1, ceil(100p % of N)) individuals, anew for each i.
///
/// Choices, with their source:
/// - μ_CR = 0.5 and μ_F = 0.5 initially: Table 1 of the HHPSO paper (and JADE's own values).
/// - c = 0.1 and p = 0.05: JADE's recommended values (section IV of [12]); Table 1's column
///   "μ" carries no legible value.
/// - Archive size a × N with a = 2: Table 1 reads "a 2", taken as the archive's size factor
///   ([12] uses |A| <= N, i.e. a = 1; jade.archive_factor = 1 gives that).
/// - Bounds: the search layer's rule (options.bounds), not [12]'s midpoint repair, so that
///   every algorithm handles the bounds alike (issue 6).
/// - A trial replaces its parent only if strictly better (Search::better), as in [12]'s
///   selection "x_i if f(x_i) <= f(u_i)".
/// Budget: N evaluations a generation (population 30, 25 generations, 780 in all).
class Jade final : public AdaptiveDe {
 public:
  using Options = JadeOptions;

  Jade(const Problem& problem, const JadeOptions& options, const OptimizerContext& context);
  /// How many of the best individuals the guide is drawn from.
  int pbest_count() const { return pbest_; }

 protected:
  const double* guide(Search& search, int i) override;

 private:
  int pbest_;
};

}  // namespace hhpso
