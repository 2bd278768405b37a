#include "hhpso/hhpso.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "hhpso/error.hpp"
#include "hhpso/random.hpp"

namespace hhpso {

namespace {

HeuristicInitOptions init_options(const PlannerOptions& o) {
  HeuristicInitOptions h;
  h.mission_margin = o.mission_margin;
  h.clearance_floor = o.init_clearance_floor;
  return h;
}

double seconds(Hhpso::Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Hhpso::Hhpso(const Problem& search, const Problem& report, const PlannerOptions& options)
    : search_(&search),
      report_(&report),
      options_(options),
      pieces_(options.pieces()),
      init_(search, init_options(options)),
      zones_(report.scenario().no_fly_zones),
      ws_(search),
      report_ws_(report) {
  options_.validate();
  const ConstraintMargins& m = options_.margins;
  tight_ = m.altitude != 0.0 || m.slope != 0.0 || m.turn != 0.0 ||
           (options_.segment_checks && !zones_.empty());
  if (search.dimension() != report.dimension() ||
      search.spline().waypoints() != report.spline().waypoints())
    throw InvalidInput("the search and report problems must have the same sizes");
  const int n = options_.particles, dim = search.dimension();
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
  trial_.setZero(dim);
  leader_.setZero(dim);
  strict_x_.setZero(dim);
  feasible_x_.setZero(dim);
  vmax_.resize(dim);
  for (int d = 0; d < dim; ++d) {
    const double range = search.upper()[d] - search.lower()[d];
    vmax_[d] = options_.velocity_clamp > 0 ? options_.velocity_clamp * range
                                           : std::numeric_limits<double>::infinity();
  }
  const int expected = options_.time_budget_ms > 0 ? 4 * options_.iterations : options_.iterations;
  history_f_.reserve(expected);
  history_cv_.reserve(expected);
}

void Hhpso::evaluate(const double* xi, double& f, double& cv) {
  search_->evaluate(xi, ws_, eval_);
  ++evaluations_;
  f = eval_.objective;
  int cuts = 0;
  if (!tight_) {
    cv = eval_.constraint_value;
  } else {
    double g4 = eval_.g4_altitude;
    if (options_.segment_checks) {
      const Points& w = ws_.waypoints;
      const int n = static_cast<int>(w.rows());
      cuts = zones_.segments_hit(w.data(), n);
      // Clearance at the segments' midpoints too: the terrain can rise between waypoints,
      // and a flown segment must clear it (strict success). The margin covers the rest.
      const Terrain& terrain = search_->scenario().terrain;
      const double h_safe = search_->scenario().limits.h_safe;
      if (!terrain.is_flat())
        for (int i = 0; i + 1 < n; ++i) {
          const double* a = w.data() + 3 * i;
          const double x = 0.5 * (a[0] + a[3]), y = 0.5 * (a[1] + a[4]), z = 0.5 * (a[2] + a[5]);
          g4 = std::max(g4, h_safe - (z - terrain.height(x, y)));
        }
    }
    const ConstraintMargins& m = options_.margins;
    const auto sq = [](double g) { return g > 0.0 ? g * g : 0.0; };
    cv = sq(eval_.g1_climb + m.slope) + sq(eval_.g2_glide + m.slope) +
         sq(eval_.g3_turn + m.turn) + sq(g4 + m.altitude) + eval_.h1_nfz + cuts;
  }
  // The same evaluation tells whether the point is feasible on the scenario as given: the
  // search problem differs from it only by inflated zones, which hold the original ones.
  if (options_.feasible_archive && cuts == 0 && eval_.constraint_value <= 0.0 &&
      (!have_feasible_ || f < feasible_f_)) {
    feasible_x_ = Eigen::Map<const Eigen::VectorXd>(xi, feasible_x_.size());
    feasible_f_ = f;
    have_feasible_ = true;
  }
}

bool Hhpso::better(double fa, double cva, double fb, double cvb, double r) const {
  if (options_.feasibility_first) {
    const bool a_ok = cva <= 0.0, b_ok = cvb <= 0.0;
    if (a_ok != b_ok) return a_ok;
    if (a_ok) return fa < fb;
  }
  return fa + r * cva < fb + r * cvb;
}

double Hhpso::penalty(double progress) const {
  if (!pieces_.penalty_schedule) return kFinalPenalty;
  return kFinalPenalty * progress * progress;
}

double Hhpso::injection_count(double progress) const {
  if (!pieces_.injection) return 0.0;
  const double alpha = progress * options_.iterations;  // iteration index (1-based)
  return options_.first_injection_count() * std::pow(options_.injection_decay, std::max(alpha - 1.0, 0.0));
}

void Hhpso::draw(double* xi) {
  if (pieces_.heuristic_init)
    init_.sample(rng_, xi);
  else
    sample_uniform(*search_, rng_, xi);
}

void Hhpso::initialize(std::uint64_t seed) {
  rng_.seed(seed);
  evaluations_ = 0;
  have_strict_ = false;
  have_feasible_ = false;
  strict_fitness_ = 0;
  history_f_.clear();
  history_cv_.clear();
  const int n = swarm_.size();
  swarm_.v.setZero();
  for (int k = 0; k < n; ++k) {
    double* x = swarm_.x.row(k).data();
    draw(x);
    evaluate(x, swarm_.f[k], swarm_.cv[k]);
  }
  swarm_.best_x = swarm_.x;
  swarm_.best_f = swarm_.f;
  swarm_.best_cv = swarm_.cv;
  swarm_.global_x = swarm_.x.row(0);
  swarm_.global_f = swarm_.f[0];
  swarm_.global_cv = swarm_.cv[0];
  global_changed_ = true;
  report_f_ = report_cv_ = 0;
  select_global(penalty(1.0 / options_.iterations));
  history_dirty_ = true;
}

void Hhpso::consider_global(const double* xi, double f, double cv, double r) {
  if (!better(f, cv, swarm_.global_f, swarm_.global_cv, r)) return;
  swarm_.global_x = Eigen::Map<const Eigen::VectorXd>(xi, swarm_.dimension());
  swarm_.global_f = f;
  swarm_.global_cv = cv;
  global_changed_ = true;
  history_dirty_ = true;
}

void Hhpso::select_global(double r) {
  for (int k = 0; k < swarm_.size(); ++k)
    consider_global(swarm_.best_x.row(k).data(), swarm_.best_f[k], swarm_.best_cv[k], r);
}

void Hhpso::move(double r) {
  const int n = swarm_.size(), dim = swarm_.dimension();
  const double w = options_.w, c1 = options_.c1, c2 = options_.c2;
  const double* lower = search_->lower().data();
  const double* upper = search_->upper().data();
  leader_ = swarm_.global_x;  // Algorithm 1: gb is fixed during the moves
  for (int k = 0; k < n; ++k) {
    double* x = swarm_.x.row(k).data();
    double* v = swarm_.v.row(k).data();
    const double* pb = swarm_.best_x.row(k).data();
    for (int d = 0; d < dim; ++d) {
      const double r1 = uniform01(rng_);
      const double r2 = uniform01(rng_);
      double vd = w * v[d] + c1 * r1 * (pb[d] - x[d]) + c2 * r2 * (leader_[d] - x[d]);
      vd = std::min(std::max(vd, -vmax_[d]), vmax_[d]);
      v[d] = vd;
      x[d] += vd;
    }
    enforce_bounds(x, v, lower, upper, dim, options_.bounds, rng_);
    evaluate(x, swarm_.f[k], swarm_.cv[k]);
    if (better(swarm_.f[k], swarm_.cv[k], swarm_.best_f[k], swarm_.best_cv[k], r)) {
      swarm_.best_x.row(k) = swarm_.x.row(k);
      swarm_.best_f[k] = swarm_.f[k];
      swarm_.best_cv[k] = swarm_.cv[k];
    }
    consider_global(x, swarm_.f[k], swarm_.cv[k], r);
  }
}

int Hhpso::mutate(double r) {
  const int n = swarm_.size(), dim = swarm_.dimension();
  for (int k = 0; k < n; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return better(swarm_.f[a], swarm_.cv[a], swarm_.f[b], swarm_.cv[b], r);
  });
  const double scale = options_.cauchy_scale;
  const double* lower = search_->lower().data();
  const double* upper = search_->upper().data();
  int accepted = 0;
  for (int i = n - n / 2; i < n; ++i) {  // the worse half
    const int k = order_[i];
    for (int d = 0; d < dim; ++d) trial_[d] = swarm_.x(k, d) + cauchy(rng_, scale);
    enforce_bounds(trial_.data(), nullptr, lower, upper, dim, options_.bounds, rng_);
    double f, cv;
    evaluate(trial_.data(), f, cv);
    if (!better(f, cv, swarm_.f[k], swarm_.cv[k], r)) continue;
    ++accepted;
    swarm_.x.row(k) = trial_.transpose();
    swarm_.v.row(k).setZero();
    swarm_.f[k] = f;
    swarm_.cv[k] = cv;
    if (better(f, cv, swarm_.best_f[k], swarm_.best_cv[k], r)) {
      swarm_.best_x.row(k) = trial_.transpose();
      swarm_.best_f[k] = f;
      swarm_.best_cv[k] = cv;
    }
    consider_global(trial_.data(), f, cv, r);
  }
  return accepted;
}

int Hhpso::inject(int count, double r) {
  const int n = swarm_.size();
  count = std::min(std::max(count, 0), n);
  if (count == 0) return 0;
  for (int j = 0; j < count; ++j) {
    double* x = new_x_.row(j).data();
    draw(x);
    evaluate(x, new_f_[j], new_cv_[j]);
    inject_order_[j] = j;
  }
  std::sort(inject_order_.begin(), inject_order_.begin() + count, [&](int a, int b) {
    return better(new_f_[a], new_cv_[a], new_f_[b], new_cv_[b], r);
  });
  for (int k = 0; k < n; ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return better(swarm_.f[a], swarm_.cv[a], swarm_.f[b], swarm_.cv[b], r);
  });
  // Keep the best N of the swarm and the newcomers: the j-th best newcomer replaces the
  // j-th worst particle while it is better.
  int entered = 0;
  for (int j = 0; j < count; ++j) {
    const int q = inject_order_[j], k = order_[n - 1 - j];
    if (!better(new_f_[q], new_cv_[q], swarm_.f[k], swarm_.cv[k], r)) break;
    swarm_.x.row(k) = new_x_.row(q);
    swarm_.v.row(k).setZero();
    swarm_.best_x.row(k) = new_x_.row(q);
    swarm_.f[k] = swarm_.best_f[k] = new_f_[q];
    swarm_.cv[k] = swarm_.best_cv[k] = new_cv_[q];
    consider_global(new_x_.row(q).data(), new_f_[q], new_cv_[q], r);
    ++entered;
  }
  return entered;
}

void Hhpso::check_strict_candidate() {
  if (!global_changed_) return;
  global_changed_ = false;
  if (swarm_.global_cv > 0.0) return;
  const Evaluation e = report_->evaluate(swarm_.global_x);
  ++evaluations_;
  if (!e.strict_success) return;
  const double fit = e.fitness(kFinalPenalty);
  if (have_strict_ && !(fit < strict_fitness_)) return;
  have_strict_ = true;
  strict_fitness_ = fit;
  strict_x_ = swarm_.global_x;
}

void Hhpso::record_history() {
  if (search_ == report_ && !tight_) {
    report_f_ = swarm_.global_f + kFinalPenalty * swarm_.global_cv;
    report_cv_ = swarm_.global_cv;
  } else if (history_dirty_) {
    Evaluation e;
    report_->evaluate(swarm_.global_x.data(), report_ws_, e);
    report_f_ = e.fitness(kFinalPenalty);
    report_cv_ = e.constraint_value;
  }
  history_dirty_ = false;
  history_f_.push_back(report_f_);
  history_cv_.push_back(report_cv_);
}

double Hhpso::strict_violation(const double* xi) {
  // Strict success without FCL: the five conditions on the waypoints, the analytic segment
  // test against the zones and the exact terrain clearance along every segment.
  Evaluation e;
  report_->evaluate(xi, report_ws_, e);
  ++evaluations_;
  const Points& w = report_ws_.waypoints;
  const int n = static_cast<int>(w.rows());
  double v = e.constraint_value + zones_.segments_hit(w.data(), n);
  const Scenario& s = report_->scenario();
  const double lowest = s.terrain.min_clearance_along(w.data(), n);
  if (lowest < s.limits.h_safe) {
    const double gap = s.limits.h_safe - lowest;
    v += gap * gap + 1e-9;
  }
  return v;
}

bool Hhpso::repair(Eigen::VectorXd& xi) {
  const Problem& p = *report_;
  const int dim = p.dimension();
  const double* lower = p.lower().data();
  const double* upper = p.upper().data();
  const double h_safe = p.scenario().limits.h_safe;
  double v_best = strict_violation(xi.data());
  Eigen::VectorXd cand(dim);
  // Keep the candidate if it is closer to strict success.
  auto accept = [&]() {
    enforce_bounds(cand.data(), nullptr, lower, upper, dim, BoundsHandling::Clamp, rng_);
    const double v = strict_violation(cand.data());
    if (v >= v_best) return false;
    v_best = v;
    xi = cand;
    return true;
  };
  // 1. Lift the path where it dips below H_safe along its segments.
  for (double extra : {0.05, 0.3, 1.0}) {
    if (v_best == 0.0) break;
    const Points w = p.waypoints(xi);
    const double lowest = p.scenario().terrain.min_clearance_along(w.data(), static_cast<int>(w.rows()));
    if (lowest >= h_safe) break;
    cand = xi;
    for (int d = 2; d < dim; d += 3) cand[d] += h_safe - lowest + extra;
    accept();
  }
  // 2. A (1+1) evolution strategy on the violation, step size by the 1/5 success rule.
  double sigma = 0.3;
  for (int it = 0; it < 300 && v_best > 0.0; ++it) {
    for (int d = 0; d < dim; ++d) cand[d] = xi[d] + sigma * standard_normal(rng_);
    sigma = accept() ? std::min(sigma * 1.5, 5.0) : std::max(sigma * 0.9, 1e-3);
  }
  return v_best == 0.0;
}

Result Hhpso::run(std::uint64_t seed) {
  const Clock::time_point start = Clock::now();
  if (options_.time_budget_ms > 0) {
    const auto budget = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double, std::milli>(options_.time_budget_ms));
    return run(seed, start, start + budget);
  }
  return run(seed, start, Clock::time_point::max());
}

Result Hhpso::run(std::uint64_t seed, Clock::time_point start, Clock::time_point deadline) {
  const bool timed = deadline != Clock::time_point::max();
  const int i_max = options_.iterations;
  initialize(seed);
  int alpha = 0;
  for (;;) {
    double progress;
    if (timed) {
      const Clock::time_point now = Clock::now();
      if (alpha > 0 && now >= deadline) break;
      const double total = seconds(deadline - start);
      progress = total > 0 ? seconds(now - start) / total : 1.0;
      progress = std::min(std::max(progress, 1.0 / i_max), 1.0);
    } else {
      if (alpha >= i_max) break;
      progress = static_cast<double>(alpha + 1) / i_max;
    }
    ++alpha;
    const double r = penalty(progress);
    select_global(r);
    move(r);
    if (pieces_.mutation) mutate(r);
    if (pieces_.injection) {
      const int count = static_cast<int>(std::lround(injection_count(progress)));
      if (count > 0) inject(count, r);
    }
    if (options_.strict_archive) check_strict_candidate();
    record_history();
  }
  select_global(penalty(1.0));
  if (options_.strict_archive) check_strict_candidate();

  // The final choice: the global best, or an archived point that does better by
  // better_result (strict success first); then, if none is strictly successful, a repair of
  // each candidate in turn until one is.
  std::vector<Eigen::VectorXd> candidates = {swarm_.global_x};
  if (have_strict_) candidates.push_back(strict_x_);
  if (have_feasible_) candidates.push_back(feasible_x_);
  Result result = make_result(*report_, candidates[0].data(), options_.algorithm, seed);
  std::size_t chosen = 0;
  for (std::size_t k = 1; k < candidates.size() && !result.strict_success(); ++k) {
    Result r = make_result(*report_, candidates[k].data(), options_.algorithm, seed);
    ++evaluations_;
    if (better_result(r, result)) {
      result = std::move(r);
      chosen = k;
    }
  }
  if (options_.repair && !result.strict_success()) {
    std::swap(candidates[0], candidates[chosen]);
    for (Eigen::VectorXd& xi : candidates) {
      if (!repair(xi)) continue;
      Result r = make_result(*report_, xi.data(), options_.algorithm, seed);
      ++evaluations_;
      if (better_result(r, result)) result = std::move(r);
      if (result.strict_success()) break;
    }
  }
  result.history_fitness = history_f_;
  result.history_constraint_value = history_cv_;
  result.evaluations = evaluations_;
  result.iterations = alpha;
  result.time_s = seconds(Clock::now() - start);
  return result;
}

Result plan(const Scenario& scenario, const PlannerOptions& options) {
  using Clock = Hhpso::Clock;
  const Clock::time_point t0 = Clock::now();
  options.validate();
  ProblemOptions po;
  po.waypoints = options.waypoints;
  po.control_points = options.control_points;
  const Problem report(scenario, po);
  std::unique_ptr<Problem> tightened;  // only the zones: the other margins offset g1..g4
  if (options.margins.nfz > 0.0) {
    ConstraintMargins zones_only;
    zones_only.nfz = options.margins.nfz;
    tightened = std::make_unique<Problem>(tightened_scenario(scenario, zones_only), po);
  }
  const Problem& search = tightened ? *tightened : report;

  const bool timed = options.time_budget_ms > 0;
  const int workers = std::min(options.threads, options.restarts);
  const Clock::time_point t_setup = Clock::now();
  Clock::duration slot{};
  if (timed) {
    // The budget left after the setup, less a small reserve for the final evaluation, is
    // split into waves of `workers` restarts each.
    const double budget = options.time_budget_ms / 1000.0;
    const double left = budget - seconds(t_setup - t0);
    const double usable = std::max(left - std::min(0.05 * budget, 1e-3), 0.0);
    const int waves = (options.restarts + workers - 1) / workers;
    slot = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(usable / waves));
  }
  Result best = run_restarts(options.restarts, options.threads, [&](int k) {
    Hhpso optimizer(search, report, options);
    const std::uint64_t s = restart_seed(options.seed, k);
    const Clock::time_point start = Clock::now();
    const Clock::time_point deadline =
        timed ? t_setup + slot * (k / workers + 1) : Clock::time_point::max();
    return optimizer.run(s, start, deadline);
  });
  best.algorithm = options.algorithm;
  best.seed = options.seed;
  best.scenario = scenario.name;
  best.time_s = seconds(Clock::now() - t0);
  return best;
}

}  // namespace hhpso
