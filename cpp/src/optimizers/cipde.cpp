#include "hhpso/optimizers/cipde.hpp"

#include <algorithm>

#include "hhpso/search.hpp"

namespace hhpso {

namespace {
AdaptiveDe::Settings cipde_settings(const PlannerOptions& o) {
  return {o.cipde.mu_cr, o.cipde.mu_f, o.cipde.c, o.cipde.archive_factor};
}
}  // namespace

Cipde::Cipde(const PlannerOptions& options, int dimension)
    : AdaptiveDe(options, dimension, cipde_settings(options)),
      m_(std::min(options.cipde.collective, options.particles)),
      collective_(Eigen::VectorXd::Zero(dimension)) {}

void Cipde::prepare(Search& /*search*/) {
  const double total = 0.5 * m_ * (m_ + 1);
  collective_.setZero();
  for (int k = 0; k < m_; ++k)
    collective_ += ((m_ - k) / total) * population().row(ranking()[k]).transpose();
}

}  // namespace hhpso
