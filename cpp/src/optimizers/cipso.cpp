#include "hhpso/optimizers/cipso.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

const OptionFields<CipsoOptions>& CipsoOptions::fields() {
  using O = CipsoOptions;
  static const OptionFields<O> table = {
      {"w_max", &O::w_max, "inertia at the start (it falls linearly to w_min)", FieldRange::any()},
      {"w_min", &O::w_min, "inertia at the end", FieldRange::any()},
      {"c_max", &O::c_max, "c1 at the start and c2 at the end", FieldRange::at_least(0)},
      {"c_min", &O::c_min, "c1 at the end and c2 at the start", FieldRange::at_least(0)},
      {"mutation_rate", &O::mutation_rate, "probability that a moved particle is chaotically mutated",
       FieldRange::between(0, 1)},
      {"mutation_scale", &O::mutation_scale, "chaotic mutation amplitude, fraction of each range",
       FieldRange::at_least(0)},
      {"velocity_clamp", &O::velocity_clamp, "|v_d| <= velocity_clamp x the coordinate's range", FieldRange::above(0)},
  };
  return table;
}

void CipsoOptions::validate() const { validate_fields(*this, fields(), "cipso"); }

Cipso::Cipso(const Problem& problem, const CipsoOptions& options, const OptimizerContext& context) : options_(options) {
  context.validate();
  options_.validate();
  const int n = context.particles, dimension = problem.dimension();
  const double* lower = problem.lower().data();
  const double* upper = problem.upper().data();
  lower_ = Eigen::Map<const Eigen::VectorXd>(lower, dimension);
  range_ = Eigen::Map<const Eigen::VectorXd>(upper, dimension) - lower_;
  vmax_ = options_.velocity_clamp * range_;
  x_.setZero(n, dimension);
  v_.setZero(n, dimension);
  best_x_.setZero(n, dimension);
  chaos_.setZero(n, dimension);
  f_.setZero(n);
  cv_.setZero(n);
  best_f_.setZero(n);
  best_cv_.setZero(n);
  global_x_.setZero(dimension);
  leader_.setZero(dimension);
}

// One logistic-map iteration of z; a state that has fallen onto (or next to) a fixed or
// absorbing point of the map (0, 3/4, 1) is drawn again uniformly.
double Cipso::next_chaos(Search& search, double& z) {
  z = 4.0 * z * (1.0 - z);
  while (z < 1e-9 || z > 1.0 - 1e-9 || std::abs(z - 0.75) < 1e-9) z = uniform01(search.rng());
  return z;
}

void Cipso::consider_global(const Search& search, const double* x, double f, double cv, double r) {
  if (!search.better(f, cv, global_f_, global_cv_, r)) return;
  global_x_ = Eigen::Map<const Eigen::VectorXd>(x, global_x_.size());
  global_f_ = f;
  global_cv_ = cv;
}

void Cipso::initialize(Search& search, double r) {
  const int n = static_cast<int>(x_.rows()), dim = static_cast<int>(x_.cols());
  for (int d = 0; d < dim; ++d) {
    double z = uniform01(search.rng());
    for (int k = 0; k < n; ++k) {
      next_chaos(search, z);
      x_(k, d) = lower_[d] + z * range_[d];
      chaos_(k, d) = z;
    }
  }
  v_.setZero();
  for (int k = 0; k < n; ++k) search.enforce_bounds(x_.row(k).data(), nullptr);  // z < 1 keeps it inside; no-op
  search.evaluate_batch(x_.data(), n, f_.data(), cv_.data());
  best_x_ = x_;
  best_f_ = f_;
  best_cv_ = cv_;
  global_x_ = x_.row(0);
  global_f_ = f_[0];
  global_cv_ = cv_[0];
  for (int k = 1; k < n; ++k) consider_global(search, x_.row(k).data(), f_[k], cv_[k], r);
}

void Cipso::step(Search& search, double progress, double r) {
  const int n = static_cast<int>(x_.rows()), dim = static_cast<int>(x_.cols());
  std::mt19937_64& rng = search.rng();
  const CipsoOptions& o = options_;
  const double w = o.w_max - (o.w_max - o.w_min) * progress;
  const double c1 = o.c_max - (o.c_max - o.c_min) * progress;
  const double c2 = o.c_min + (o.c_max - o.c_min) * progress;
  const double amplitude = o.mutation_scale * (1.0 - progress);
  finish(search, r);  // the global best among the personal bests under this generation's r
  leader_ = global_x_;
  for (int k = 0; k < n; ++k) {
    double* x = x_.row(k).data();
    double* v = v_.row(k).data();
    const double* pb = best_x_.row(k).data();
    for (int d = 0; d < dim; ++d) {
      const double r1 = uniform01(rng), r2 = uniform01(rng);
      double vd = w * v[d] + c1 * r1 * (pb[d] - x[d]) + c2 * r2 * (leader_[d] - x[d]);
      vd = std::min(std::max(vd, -vmax_[d]), vmax_[d]);
      v[d] = vd;
      x[d] += vd;
    }
    if (amplitude > 0 && uniform01(rng) < o.mutation_rate)
      for (int d = 0; d < dim; ++d) x[d] += (2.0 * next_chaos(search, chaos_(k, d)) - 1.0) * amplitude * range_[d];
    search.enforce_bounds(x, v);
  }
  // The moves read only the fixed leader: all of them, then one batch evaluation.
  search.evaluate_batch(x_.data(), n, f_.data(), cv_.data());
  for (int k = 0; k < n; ++k) {
    if (search.better(f_[k], cv_[k], best_f_[k], best_cv_[k], r)) {
      best_x_.row(k) = x_.row(k);
      best_f_[k] = f_[k];
      best_cv_[k] = cv_[k];
    }
    consider_global(search, x_.row(k).data(), f_[k], cv_[k], r);
  }
}

void Cipso::finish(Search& search, double r) {
  for (int k = 0; k < x_.rows(); ++k) consider_global(search, best_x_.row(k).data(), best_f_[k], best_cv_[k], r);
}

}  // namespace hhpso
