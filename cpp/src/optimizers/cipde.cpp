#include "hhpso/optimizers/cipde.hpp"

#include <algorithm>

#include "hhpso/search.hpp"

namespace hhpso {

const OptionFields<CipdeOptions>& CipdeOptions::fields() {
  using O = CipdeOptions;
  static const OptionFields<O> table = {
      {"mu_f", &O::mu_f, "initial mu_F", FieldRange::above_up_to(0, 1)},
      {"mu_cr", &O::mu_cr, "initial mu_CR", FieldRange::between(0, 1)},
      {"c", &O::c, "adaptation rate of mu_CR and mu_F", FieldRange::between(0, 1)},
      {"collective", &O::collective, "m: the best m individuals form the collective vector (at most N)",
       FieldRange::at_least(1)},
      {"archive_factor", &O::archive_factor, "archive size as a multiple of the population (0 = no archive)",
       FieldRange::between(0, 100)},
  };
  return table;
}

void CipdeOptions::validate() const { validate_fields(*this, fields(), "cipde"); }

namespace {
AdaptiveDe::Settings cipde_settings(const CipdeOptions& o) {
  o.validate();
  return {o.mu_cr, o.mu_f, o.c, o.archive_factor};
}
}  // namespace

Cipde::Cipde(const Problem& problem, const CipdeOptions& options, const OptimizerContext& context)
    : AdaptiveDe(context, problem.dimension(), cipde_settings(options)),
      m_(std::min(options.collective, context.particles)),
      collective_(Eigen::VectorXd::Zero(problem.dimension())) {}

void Cipde::prepare(Search& /*search*/) {
  const double total = 0.5 * m_ * (m_ + 1);
  collective_.setZero();
  for (int k = 0; k < m_; ++k) collective_ += ((m_ - k) / total) * population().row(ranking()[k]).transpose();
}

}  // namespace hhpso
