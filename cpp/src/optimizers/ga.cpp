#include "hhpso/optimizers/ga.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

const OptionFields<GaOptions>& GaOptions::fields() {
  using O = GaOptions;
  static const OptionFields<O> table = {
      {"crossover", &O::crossover, "alpha of the BLX-alpha blend crossover", FieldRange::at_least(0)},
      {"mutation", &O::mutation, "beta: probability that a child is mutated", FieldRange::between(0, 1)},
      {"elite_percent", &O::elite_percent, "fr: share of the population kept as elites (percent)",
       FieldRange::between(0, 100)},
      {"mutation_scale", &O::mutation_scale, "Gaussian mutation sigma as a fraction of each coordinate's range",
       FieldRange::at_least(0)},
  };
  return table;
}

void GaOptions::validate() const { validate_fields(*this, fields(), "ga"); }

Ga::Ga(const Problem& problem, const GaOptions& options, const OptimizerContext& context) : options_(options) {
  context.validate();
  options_.validate();
  const int n = context.particles, dimension = problem.dimension();
  const double* lower = problem.lower().data();
  const double* upper = problem.upper().data();
  elites_ = std::min(n, static_cast<int>(std::ceil(options_.elite_percent * n / 100.0 - 1e-9)));
  x_.setZero(n, dimension);
  next_x_.setZero(n, dimension);
  f_.setZero(n);
  cv_.setZero(n);
  next_f_.setZero(n);
  next_cv_.setZero(n);
  sigma_.resize(dimension);
  for (int d = 0; d < dimension; ++d) sigma_[d] = options_.mutation_scale * (upper[d] - lower[d]);
  order_.resize(n);
}

void Ga::initialize(Search& search, double r) {
  const int n = static_cast<int>(x_.rows());
  for (int k = 0; k < n; ++k) search.sample_uniform(x_.row(k).data());
  search.evaluate_batch(x_.data(), n, f_.data(), cv_.data());
  select_best(search, r);
}

void Ga::select_best(const Search& search, double r) {
  best_ = 0;
  for (int k = 1; k < x_.rows(); ++k)
    if (search.better(f_[k], cv_[k], f_[best_], cv_[best_], r)) best_ = k;
}

int Ga::tournament(Search& search, double r) const {
  const int n = static_cast<int>(x_.rows());
  const int a = uniform_index(search.rng(), n), b = uniform_index(search.rng(), n);
  return search.better(f_[b], cv_[b], f_[a], cv_[a], r) ? b : a;
}

void Ga::step(Search& search, double /*progress*/, double r) {
  const int n = static_cast<int>(x_.rows()), dim = static_cast<int>(x_.cols());
  std::mt19937_64& rng = search.rng();
  for (int k = 0; k < n; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return search.better(f_[a], cv_[a], f_[b], cv_[b], r); });
  for (int e = 0; e < elites_; ++e) {
    next_x_.row(e) = x_.row(order_[e]);
    next_f_[e] = f_[order_[e]];
    next_cv_[e] = cv_[order_[e]];
  }
  const double alpha = options_.crossover;
  for (int k = elites_; k < n; ++k) {
    const double* a = x_.row(tournament(search, r)).data();
    const double* b = x_.row(tournament(search, r)).data();
    double* child = next_x_.row(k).data();
    for (int d = 0; d < dim; ++d) {
      const double lo = std::min(a[d], b[d]), hi = std::max(a[d], b[d]), span = hi - lo;
      child[d] = uniform(rng, lo - alpha * span, hi + alpha * span);
    }
    if (uniform01(rng) < options_.mutation)
      for (int d = 0; d < dim; ++d) child[d] += sigma_[d] * standard_normal(rng);
    search.enforce_bounds(child, nullptr);
  }
  // The children read only the current generation: one batch evaluation.
  if (n > elites_)
    search.evaluate_batch(next_x_.row(elites_).data(), n - elites_, next_f_.data() + elites_,
                          next_cv_.data() + elites_);
  x_.swap(next_x_);
  f_.swap(next_f_);
  cv_.swap(next_cv_);
  select_best(search, r);
}

}  // namespace hhpso
