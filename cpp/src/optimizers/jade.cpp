#include "hhpso/optimizers/jade.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

namespace {
AdaptiveDe::Settings jade_settings(const PlannerOptions& o) {
  return {o.jade.mu_cr, o.jade.mu_f, o.jade.c, o.jade.archive_factor};
}
}  // namespace

Jade::Jade(const PlannerOptions& options, int dimension)
    : AdaptiveDe(options, dimension, jade_settings(options)),
      pbest_(std::min(options.particles,
                      std::max(1, static_cast<int>(std::ceil(options.jade.p * options.particles))))) {}

const double* Jade::guide(Search& search, int /*i*/) {
  return population().row(ranking()[uniform_index(search.rng(), pbest_)]).data();
}

}  // namespace hhpso
