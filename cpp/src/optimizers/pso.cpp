#include "hhpso/optimizers/pso.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

namespace {

HeuristicInitOptions init_options(const PsoOptions& o) {
  HeuristicInitOptions h;
  h.mission_margin = o.mission_margin;
  h.clearance_floor = o.init_clearance_floor;
  h.lateral_band = o.init_lateral_band;
  return h;
}

}  // namespace

const OptionFields<PsoOptions>& PsoOptions::fields() {
  using O = PsoOptions;
  static const OptionFields<O> table = {
      {"w", &O::w, "inertia (Table 1)", FieldRange::any()},
      {"c1", &O::c1, "cognitive factor (Table 1)", FieldRange::at_least(0)},
      {"c2", &O::c2, "social factor (Table 1)", FieldRange::at_least(0)},
      {"velocity_clamp", &O::velocity_clamp,
       "|v_d| <= velocity_clamp x the coordinate's range a step; 0 = no clamp (the paper's)", FieldRange::at_least(0)},
      {"cauchy_scale", &O::cauchy_scale, "gamma of the Cauchy mutation, eq. 32 (metres)", FieldRange::above(0)},
      {"injection_decay", &O::injection_decay, "zeta of the injection count, eq. 33", FieldRange::between(0, 1)},
      {"first_injection", &O::first_injection, "lambda_1, the first injection in particles (None: half the swarm)",
       FieldRange::at_least(0)},
      {"mission_margin", &O::mission_margin, "Delta d of the mission band, eq. 24-25 (metres)",
       FieldRange::at_least(0)},
      {"init_clearance_floor", &O::init_clearance_floor,
       "keep initial control points at least H_safe above the terrain"},
      {"init_lateral_band",
       choice_field<O, LateralBand>(&O::init_lateral_band,
                                    {{"clamp", LateralBand::Clamp}, {"truncate", LateralBand::Truncate}}),
       "how y^R is kept in the mission band: 'clamp' onto its edges or 'truncate' the window"},
      {"route_seed", &O::route_seed, "seed part of the swarm with RouteSeed routes where the world needs them"},
      {"route_share", &O::route_share, "fraction of the initial swarm drawn from the route seeds",
       FieldRange::between(0, 1)},
      {"heuristic_init", &O::heuristic_init,
       "the heuristic initialization of section 3.2 (None: as the algorithm has it)"},
      {"penalty_schedule", &O::penalty_schedule,
       "the penalty schedule r = 10 alpha^2 / I_max^2 (None: as the algorithm has it)"},
      {"mutation", &O::mutation, "Cauchy mutation of the worse half (None: as the algorithm has it)"},
      {"injection", &O::injection, "injection of new particles (None: as the algorithm has it)"},
  };
  return table;
}

void PsoOptions::validate() const { validate_fields(*this, fields(), "pso"); }

PsoOptions PsoOptions::with_pieces(const Pieces& variant) const {
  PsoOptions o = *this;
  if (!o.heuristic_init) o.heuristic_init = variant.heuristic_init;
  if (!o.penalty_schedule) o.penalty_schedule = variant.penalty_schedule;
  if (!o.mutation) o.mutation = variant.mutation;
  if (!o.injection) o.injection = variant.injection;
  return o;
}

PsoOptions::Pieces PsoOptions::pieces() const {
  return {heuristic_init.value_or(true), penalty_schedule.value_or(true), mutation.value_or(true),
          injection.value_or(true)};
}

Pso::Pso(const Problem& problem, const PsoOptions& options, const OptimizerContext& context)
    : options_(options), pieces_(options.pieces()), context_(context), init_(problem, init_options(options)) {
  context_.validate();
  options_.validate();
  const int n = context_.particles, dim = problem.dimension();
  const DecisionMatrix* route_seeds = context_.route_seeds;
  if (route_seeds && route_seeds->rows() > 0 && route_seeds->cols() == dim && pieces_.heuristic_init &&
      options_.route_seed) {
    route_seeds_ = route_seeds;
    routed_ = std::min(n, static_cast<int>(std::lround(options_.route_share * n)));
  }
  swarm_.x.setZero(n, dim);
  swarm_.v.setZero(n, dim);
  swarm_.best_x.setZero(n, dim);
  swarm_.f.setZero(n);
  swarm_.cv.setZero(n);
  swarm_.best_f.setZero(n);
  swarm_.best_cv.setZero(n);
  swarm_.global_x.setZero(dim);
  order_.resize(n);
  inject_order_.resize(n);
  new_x_.setZero(n, dim);
  new_f_.setZero(n);
  new_cv_.setZero(n);
  trials_.setZero(n / 2, dim);
  trial_f_.setZero(n / 2);
  trial_cv_.setZero(n / 2);
  leader_.setZero(dim);
  vmax_.resize(dim);
  for (int d = 0; d < dim; ++d) {
    const double range = problem.upper()[d] - problem.lower()[d];
    vmax_[d] = options_.velocity_clamp > 0 ? options_.velocity_clamp * range : std::numeric_limits<double>::infinity();
  }
}

double Pso::injection_count(double progress) const {
  if (!pieces_.injection) return 0.0;
  const double alpha = progress * context_.iterations;  // iteration index (1-based)
  return options_.first_injection_count(context_.particles) *
         std::pow(options_.injection_decay, std::max(alpha - 1.0, 0.0));
}

void Pso::draw(Search& search, double* xi) {
  if (pieces_.heuristic_init) init_.sample(search.rng(), xi);
  else search.sample_uniform(xi);
}

void Pso::draw_routed(Search& search, int k, double* xi) {
  const int count = static_cast<int>(route_seeds_->rows());
  const int dim = swarm_.dimension();
  const double* seed = route_seeds_->row(k % count).data();
  // Jitter of up to kRouteJitter metres: enough to spread the copies, small against a gap.
  constexpr double kRouteJitter = 1.0;
  const double sigma = kRouteJitter * static_cast<double>(k / count) / std::max(1, (routed_ - 1) / count);
  for (int d = 0; d < dim; ++d) xi[d] = seed[d] + (k < count ? 0.0 : sigma * standard_normal(search.rng()));
  search.enforce_bounds(xi, nullptr);
}

void Pso::initialize(Search& search, double r) {
  const int n = swarm_.size();
  swarm_.v.setZero();
  for (int k = 0; k < n; ++k) {
    if (k < routed_) draw_routed(search, k, swarm_.x.row(k).data());
    else draw(search, swarm_.x.row(k).data());
  }
  search.evaluate_batch(swarm_.x.data(), n, swarm_.f.data(), swarm_.cv.data());
  swarm_.best_x = swarm_.x;
  swarm_.best_f = swarm_.f;
  swarm_.best_cv = swarm_.cv;
  swarm_.global_x = swarm_.x.row(0);
  swarm_.global_f = swarm_.f[0];
  swarm_.global_cv = swarm_.cv[0];
  select_global(search, r);
}

void Pso::step(Search& search, double progress, double r) {
  select_global(search, r);
  move(search, r);
  if (pieces_.mutation) mutate(search, r);
  if (pieces_.injection) {
    const int count = static_cast<int>(std::lround(injection_count(progress)));
    if (count > 0) inject(search, count, r);
  }
}

void Pso::consider_global(const Search& search, const double* xi, double f, double cv, double r) {
  if (!search.better(f, cv, swarm_.global_f, swarm_.global_cv, r)) return;
  swarm_.global_x = Eigen::Map<const Eigen::VectorXd>(xi, swarm_.dimension());
  swarm_.global_f = f;
  swarm_.global_cv = cv;
}

void Pso::select_global(const Search& search, double r) {
  for (int k = 0; k < swarm_.size(); ++k)
    consider_global(search, swarm_.best_x.row(k).data(), swarm_.best_f[k], swarm_.best_cv[k], r);
}

void Pso::move(Search& search, double r) {
  const int n = swarm_.size(), dim = swarm_.dimension();
  const double w = options_.w, c1 = options_.c1, c2 = options_.c2;
  std::mt19937_64& rng = search.rng();
  leader_ = swarm_.global_x;  // Algorithm 1: gb is fixed during the moves
  // All moves first, then one batch evaluation: the moves read only the fixed leader, so
  // this is the same as evaluating each particle after its move.
  for (int k = 0; k < n; ++k) {
    double* x = swarm_.x.row(k).data();
    double* v = swarm_.v.row(k).data();
    const double* pb = swarm_.best_x.row(k).data();
    for (int d = 0; d < dim; ++d) {
      const double r1 = uniform01(rng);
      const double r2 = uniform01(rng);
      double vd = w * v[d] + c1 * r1 * (pb[d] - x[d]) + c2 * r2 * (leader_[d] - x[d]);
      vd = std::min(std::max(vd, -vmax_[d]), vmax_[d]);
      v[d] = vd;
      x[d] += vd;
    }
    search.enforce_bounds(x, v);
  }
  search.evaluate_batch(swarm_.x.data(), n, swarm_.f.data(), swarm_.cv.data());
  for (int k = 0; k < n; ++k) {
    if (search.better(swarm_.f[k], swarm_.cv[k], swarm_.best_f[k], swarm_.best_cv[k], r)) {
      swarm_.best_x.row(k) = swarm_.x.row(k);
      swarm_.best_f[k] = swarm_.f[k];
      swarm_.best_cv[k] = swarm_.cv[k];
    }
    consider_global(search, swarm_.x.row(k).data(), swarm_.f[k], swarm_.cv[k], r);
  }
}

int Pso::mutate(Search& search, double r) {
  const int n = swarm_.size(), dim = swarm_.dimension();
  for (int k = 0; k < n; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(),
            [&](int a, int b) { return search.better(swarm_.f[a], swarm_.cv[a], swarm_.f[b], swarm_.cv[b], r); });
  const double scale = options_.cauchy_scale;
  // Trials of the worse half, drawn in order, evaluated as one batch (a trial reads only
  // its own particle, which no earlier acceptance changes).
  const int first = n - n / 2;
  for (int i = first; i < n; ++i) {
    double* trial = trials_.row(i - first).data();
    for (int d = 0; d < dim; ++d) trial[d] = swarm_.x(order_[i], d) + cauchy(search.rng(), scale);
    search.enforce_bounds(trial, nullptr);
  }
  search.evaluate_batch(trials_.data(), n / 2, trial_f_.data(), trial_cv_.data());
  int accepted = 0;
  for (int i = first; i < n; ++i) {
    const int k = order_[i];
    const double* trial = trials_.row(i - first).data();
    const double f = trial_f_[i - first], cv = trial_cv_[i - first];
    if (!search.better(f, cv, swarm_.f[k], swarm_.cv[k], r)) continue;
    ++accepted;
    swarm_.x.row(k) = trials_.row(i - first);
    swarm_.v.row(k).setZero();
    swarm_.f[k] = f;
    swarm_.cv[k] = cv;
    if (search.better(f, cv, swarm_.best_f[k], swarm_.best_cv[k], r)) {
      swarm_.best_x.row(k) = trials_.row(i - first);
      swarm_.best_f[k] = f;
      swarm_.best_cv[k] = cv;
    }
    consider_global(search, trial, f, cv, r);
  }
  return accepted;
}

int Pso::inject(Search& search, int count, double r) {
  const int n = swarm_.size();
  count = std::min(std::max(count, 0), n);
  if (count == 0) return 0;
  for (int j = 0; j < count; ++j) {
    draw(search, new_x_.row(j).data());
    inject_order_[j] = j;
  }
  search.evaluate_batch(new_x_.data(), count, new_f_.data(), new_cv_.data());
  std::sort(inject_order_.begin(), inject_order_.begin() + count,
            [&](int a, int b) { return search.better(new_f_[a], new_cv_[a], new_f_[b], new_cv_[b], r); });
  for (int k = 0; k < n; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(),
            [&](int a, int b) { return search.better(swarm_.f[a], swarm_.cv[a], swarm_.f[b], swarm_.cv[b], r); });
  // Keep the best N of the swarm and the newcomers: the j-th best newcomer replaces the
  // j-th worst particle while it is better.
  int entered = 0;
  for (int j = 0; j < count; ++j) {
    const int q = inject_order_[j], k = order_[n - 1 - j];
    if (!search.better(new_f_[q], new_cv_[q], swarm_.f[k], swarm_.cv[k], r)) break;
    swarm_.x.row(k) = new_x_.row(q);
    swarm_.v.row(k).setZero();
    swarm_.best_x.row(k) = new_x_.row(q);
    swarm_.f[k] = swarm_.best_f[k] = new_f_[q];
    swarm_.cv[k] = swarm_.best_cv[k] = new_cv_[q];
    consider_global(search, new_x_.row(q).data(), new_f_[q], new_cv_[q], r);
    ++entered;
  }
  return entered;
}

}  // namespace hhpso
