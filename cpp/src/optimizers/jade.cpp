#include "hhpso/optimizers/jade.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

const OptionFields<JadeOptions>& JadeOptions::fields() {
  using O = JadeOptions;
  static const OptionFields<O> table = {
      {"mu_cr", &O::mu_cr, "initial mu_CR", FieldRange::between(0, 1)},
      {"mu_f", &O::mu_f, "initial mu_F", FieldRange::above_up_to(0, 1)},
      {"c", &O::c, "adaptation rate of mu_CR and mu_F", FieldRange::between(0, 1)},
      {"p", &O::p, "the guide is one of the best 100p % (at least one)", FieldRange::above_up_to(0, 1)},
      {"archive_factor", &O::archive_factor, "archive size as a multiple of the population (0 = no archive)",
       FieldRange::between(0, 100)},
  };
  return table;
}

void JadeOptions::validate() const { validate_fields(*this, fields(), "jade"); }

namespace {
AdaptiveDe::Settings jade_settings(const JadeOptions& o) {
  o.validate();
  return {o.mu_cr, o.mu_f, o.c, o.archive_factor};
}
}  // namespace

Jade::Jade(const Problem& problem, const JadeOptions& options, const OptimizerContext& context)
    : AdaptiveDe(context, problem.dimension(), jade_settings(options)),
      pbest_(std::min(context.particles, std::max(1, static_cast<int>(std::ceil(options.p * context.particles))))) {}

const double* Jade::guide(Search& search, int /*i*/) {
  return population().row(ranking()[uniform_index(search.rng(), pbest_)]).data();
}

}  // namespace hhpso
