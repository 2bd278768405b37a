#include "hhpso/optimizers/adaptive_de.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

AdaptiveDe::AdaptiveDe(const OptimizerContext& context, int dimension, const Settings& settings)
    : settings_(settings), mu_cr_(settings.mu_cr), mu_f_(settings.mu_f) {
  context.validate();
  const int n = context.particles;
  x_.setZero(n, dimension);
  trial_x_.setZero(n, dimension);
  f_.setZero(n);
  cv_.setZero(n);
  trial_f_.setZero(n);
  trial_cv_.setZero(n);
  cr_.setZero(n);
  fw_.setZero(n);
  archive_capacity_ = static_cast<int>(std::lround(settings.archive_factor * n));
  archive_.setZero(archive_capacity_ + n, dimension);
  order_.resize(n);
  success_cr_.reserve(n);
  success_f_.reserve(n);
}

void AdaptiveDe::initialize(Search& search, double r) {
  mu_cr_ = settings_.mu_cr;
  mu_f_ = settings_.mu_f;
  archive_count_ = 0;
  success_cr_.clear();
  success_f_.clear();
  for (int k = 0; k < size(); ++k) search.sample_uniform(x_.row(k).data());
  search.evaluate_batch(x_.data(), size(), f_.data(), cv_.data());
  select_best(search, r);
}

void AdaptiveDe::select_best(const Search& search, double r) {
  best_ = 0;
  for (int k = 1; k < size(); ++k)
    if (search.better(f_[k], cv_[k], f_[best_], cv_[best_], r)) best_ = k;
}

void AdaptiveDe::add_to_archive(int parent) {
  if (archive_capacity_ == 0) return;
  archive_.row(archive_count_++) = x_.row(parent);
}

void AdaptiveDe::step(Search& search, double /*progress*/, double r) {
  const int n = size(), dim = dimension();
  std::mt19937_64& rng = search.rng();
  for (int k = 0; k < n; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return search.better(f_[a], cv_[a], f_[b], cv_[b], r); });
  prepare(search);
  const int pool = n + archive_count_;  // P ∪ A for x̃_r2
  for (int i = 0; i < n; ++i) {
    const double cr = std::min(std::max(mu_cr_ + 0.1 * standard_normal(rng), 0.0), 1.0);
    double fi;
    do fi = mu_f_ + cauchy(rng, 0.1);
    while (!(fi > 0.0));
    fi = std::min(fi, 1.0);
    cr_[i] = cr;
    fw_[i] = fi;
    const double* g = guide(search, i);
    int r1 = i;
    if (n > 1)
      while (r1 == i) r1 = uniform_index(rng, n);
    int r2 = i;
    if (pool > 2)
      while (r2 == i || r2 == r1) r2 = uniform_index(rng, pool);
    const double* xi = x_.row(i).data();
    const double* x1 = x_.row(r1).data();
    const double* x2 = r2 < n ? x_.row(r2).data() : archive_.row(r2 - n).data();
    double* u = trial_x_.row(i).data();
    const int j_rand = uniform_index(rng, dim);
    for (int d = 0; d < dim; ++d) {
      const bool from_mutant = uniform01(rng) < cr || d == j_rand;
      u[d] = from_mutant ? xi[d] + fi * (g[d] - xi[d]) + fi * (x1[d] - x2[d]) : xi[d];
    }
    search.enforce_bounds(u, nullptr);
  }
  // The trials read only the current population: one batch evaluation.
  search.evaluate_batch(trial_x_.data(), n, trial_f_.data(), trial_cv_.data());
  success_cr_.clear();
  success_f_.clear();
  for (int i = 0; i < n; ++i) {
    if (!search.better(trial_f_[i], trial_cv_[i], f_[i], cv_[i], r)) continue;
    add_to_archive(i);
    x_.row(i) = trial_x_.row(i);
    f_[i] = trial_f_[i];
    cv_[i] = trial_cv_[i];
    success_cr_.push_back(cr_[i]);
    success_f_.push_back(fw_[i]);
  }
  while (archive_count_ > archive_capacity_) {  // remove random members down to the size
    const int k = uniform_index(rng, archive_count_);
    archive_.row(k) = archive_.row(archive_count_ - 1);
    --archive_count_;
  }
  if (!success_cr_.empty()) {
    const double c = settings_.c;
    double sum_cr = 0, sum_f = 0, sum_f2 = 0;
    for (double v : success_cr_) sum_cr += v;
    for (double v : success_f_) {
      sum_f += v;
      sum_f2 += v * v;
    }
    mu_cr_ = (1 - c) * mu_cr_ + c * sum_cr / static_cast<double>(success_cr_.size());
    mu_f_ = (1 - c) * mu_f_ + c * sum_f2 / sum_f;
  }
  select_best(search, r);
}

}  // namespace hhpso
