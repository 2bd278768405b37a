#include "hhpso/search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "hhpso/error.hpp"
#include "hhpso/heuristic_init.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/random.hpp"

namespace hhpso {

namespace {

double seconds(Search::Clock::duration d) { return std::chrono::duration<double>(d).count(); }

bool same_point(const Eigen::VectorXd& a, const double* b) {
  return std::memcmp(a.data(), b, sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

double scheduled_penalty(double progress, bool schedule) {
  return schedule ? kFinalPenalty * progress * progress : kFinalPenalty;
}

namespace {
std::unique_ptr<Problem> tightened_problem(const Scenario& scenario, const PlannerOptions& o) {
  // The vehicle's collision radius inflates the zones the search sees as a margin does (the
  // offset footprint holds every point within the radius: the search keeps the clearance,
  // and the strict check on the scenario as given measures it exactly).
  const double inflation = o.margins.nfz + scenario.limits.collision_radius;
  if (!(inflation > 0.0)) return nullptr;  // the other margins offset g1..g4
  ConstraintMargins zones_only;
  zones_only.nfz = inflation;
  return std::make_unique<Problem>(tightened_scenario(scenario, zones_only), o.problem);
}
}  // namespace

SearchProblems::SearchProblems(const Scenario& scenario, const PlannerOptions& options)
    : report_(scenario, options.problem), tightened_(tightened_problem(scenario, options)) {}

Search::Search(const Problem& search, const Problem& report, const PlannerOptions& options)
    : search_(&search),
      report_(&report),
      options_(options),
      ws_(search),
      report_ws_(report),
      batch_(search, std::min(std::max(1, options.particles), kMaxChunk)) {
  options_.validate();
  const ConstraintMargins& m = options_.margins;
  tight_ = m.altitude != 0.0 || m.slope != 0.0 || m.turn != 0.0 ||
           (options_.segment_checks && !report.cost().segment_test().empty());
  if (search.dimension() != report.dimension() || search.spline().waypoints() != report.spline().waypoints())
    throw InvalidInput("the search and report problems must have the same sizes");
  const int dim = search.dimension();
  const std::size_t lanes = static_cast<std::size_t>(batch_.capacity);
  cuts_.assign(lanes, 0);
  g4_.assign(static_cast<std::size_t>(batch_.stride), 0.0);
  checked_x_.setZero(dim);
  recorded_x_.setZero(dim);
  strict_x_.setZero(dim);
  feasible_x_.setZero(dim);
  const int expected = options_.time_budget_ms > 0 ? 4 * options_.iterations : options_.iterations;
  history_f_.reserve(expected);
  history_cv_.reserve(expected);
}

void Search::evaluate(const double* xi, double& f, double& cv) {
  search_->evaluate(xi, ws_, eval_);
  int cuts = 0;
  double g4 = eval_.g4_altitude;
  // One path is a batch of one: with stride 1 the structure of arrays is the n × 3 array.
  if (tight_ && options_.segment_checks) segment_checks(ws_.waypoints.data(), 1, 1, &cuts, &g4);
  finish_evaluation(xi, eval_, cuts, g4, f, cv);
}

void Search::evaluate_batch(const double* xs, int count, double* f, double* cv) {
  const int dim = dimension();
  const bool checks = tight_ && options_.segment_checks;
  for (int p0 = 0; p0 < count; p0 += batch_.capacity) {
    const int chunk = std::min(batch_.capacity, count - p0);
    const double* chunk_xs = xs + static_cast<std::size_t>(p0) * dim;
    search_->evaluate_batch(chunk_xs, chunk, batch_);
    if (checks) {
      for (int p = 0; p < chunk; ++p) g4_[p] = batch_.evaluations[p].g4_altitude;
      // From the batch's structure of arrays: no copy of each path's waypoints.
      segment_checks(batch_.waypoints.data(), batch_.stride, chunk, cuts_.data(), g4_.data());
    }
    for (int p = 0; p < chunk; ++p) {
      const Evaluation& e = batch_.evaluations[p];
      finish_evaluation(chunk_xs + static_cast<std::size_t>(p) * dim, e, checks ? cuts_[p] : 0,
                        checks ? g4_[p] : e.g4_altitude, f[p0 + p], cv[p0 + p]);
    }
  }
}

namespace {

// g4[p] raised by the clearance at the midpoints of path p's segments (structure of arrays,
// as Problem::BatchWorkspace::waypoints), once per instruction set as the cost kernels are:
// with AVX2 the terrain lookups are gathers.
struct MidpointKernels {
  static constexpr int kLanes = Search::kMaxChunk;  // a batch's stride at most
  HHPSO_ALWAYS_INLINE static inline void run(const Terrain& terrain, double h_safe, const double* w, int n, int stride,
                                             int count, double* g4_out) {
    // On the stack, so that the compiler sees they overlap nothing (and the loops vectorize).
    double g4[kLanes], mx[kLanes], my[kLanes], h[kLanes];
    for (int p = 0; p < count; ++p) g4[p] = g4_out[p];
    for (int i = 0; i + 1 < n; ++i) {
      const double* ax = w + static_cast<std::size_t>(3 * i) * stride;
      const double *ay = ax + stride, *az = ax + 2 * stride, *bx = ax + 3 * stride, *by = ax + 4 * stride,
                   *bz = ax + 5 * stride;
      for (int p = 0; p < count; ++p) mx[p] = 0.5 * (ax[p] + bx[p]), my[p] = 0.5 * (ay[p] + by[p]);
      terrain.heights(mx, my, count, h);
      for (int p = 0; p < count; ++p) g4[p] = std::max(g4[p], h_safe - (0.5 * (az[p] + bz[p]) - h[p]));
    }
    for (int p = 0; p < count; ++p) g4_out[p] = g4[p];
  }
  static void baseline(const Terrain& t, double h_safe, const double* w, int n, int stride, int count, double* g4) {
    run(t, h_safe, w, n, stride, count, g4);
  }
#if defined(HHPSO_X86_DISPATCH)
  __attribute__((target("avx2"))) static void avx2(const Terrain& t, double h_safe, const double* w, int n, int stride,
                                                   int count, double* g4) {
    run(t, h_safe, w, n, stride, count, g4);
  }
#endif
};

}  // namespace

void Search::segment_checks(const double* w, int stride, int count, int* cuts, double* g4) const {
  const int n = search_->spline().waypoints();
  // Against the zones as the search sees them: inflated by margins.nfz, so that the segments
  // between the waypoints keep the margin too, not only the waypoints. (The problems' own
  // segment tests: built once a plan, shared by its runs and threads.)
  search_->cost().segment_test().segments_hit(w, n, stride, count, cuts);
  // Clearance at the segments' midpoints too: the terrain can rise between waypoints, and a
  // flown segment must clear it (strict success). The margin covers the rest.
  const Terrain& terrain = search_->scenario().terrain;
  const double h_safe = search_->scenario().limits.terrain_clearance();
  if (terrain.is_flat()) return;
  // Whole vectors where the stride has room (the lanes after `count` hold finite values and
  // are dropped), as in the cost kernel.
  count = std::min(stride, (count + CostModel::kBatchBlock - 1) / CostModel::kBatchBlock * CostModel::kBatchBlock);
#if defined(HHPSO_X86_DISPATCH)
  if (active_isa() == Isa::Avx2) return MidpointKernels::avx2(terrain, h_safe, w, n, stride, count, g4);
#endif
  MidpointKernels::baseline(terrain, h_safe, w, n, stride, count, g4);
}

void Search::finish_evaluation(const double* xi, const Evaluation& e, int cuts, double g4, double& f, double& cv) {
  ++evaluations_;
  f = e.objective;
  if (!tight_) {
    cv = e.constraint_value;
  } else {
    const ConstraintMargins& m = options_.margins;
    const auto sq = [](double g) { return g > 0.0 ? g * g : 0.0; };
    cv = sq(e.g1_climb + m.slope) + sq(e.g2_glide + m.slope) + sq(e.g3_turn + m.turn) + sq(g4 + m.altitude) + e.h1_nfz +
         cuts;
  }
  // The same evaluation tells whether the point is feasible on the scenario as given: the
  // search problem differs from it only by inflated zones, which hold the original ones.
  if (options_.feasible_archive && cuts == 0 && e.constraint_value <= 0.0 && (!have_feasible_ || f < feasible_f_)) {
    feasible_x_ = Eigen::Map<const Eigen::VectorXd>(xi, feasible_x_.size());
    feasible_f_ = f;
    have_feasible_ = true;
  }
}

bool Search::better(double fa, double cva, double fb, double cvb, double r) const {
  if (options_.feasibility_first) {
    const bool a_ok = cva <= 0.0, b_ok = cvb <= 0.0;
    if (a_ok != b_ok) return a_ok;
    if (a_ok) return fa < fb;
  }
  return fa + r * cva < fb + r * cvb;
}

void Search::enforce_bounds(double* x, double* v) {
  hhpso::enforce_bounds(x, v, lower(), upper(), dimension(), options_.bounds, rng_);
}

void Search::sample_uniform(double* xi) { hhpso::sample_uniform(*search_, rng_, xi); }

void Search::reset(std::uint64_t seed) {
  rng_.seed(seed);
  evaluations_ = 0;
  have_strict_ = have_feasible_ = have_checked_ = have_recorded_ = false;
  strict_fitness_ = 0;
  report_f_ = report_cv_ = 0;
  history_f_.clear();
  history_cv_.clear();
}

void Search::check_strict_candidate(const BestPoint& best) {
  if (have_checked_ && same_point(checked_x_, best.x)) return;
  checked_x_ = Eigen::Map<const Eigen::VectorXd>(best.x, checked_x_.size());
  have_checked_ = true;
  if (best.cv > 0.0) return;
  const Evaluation e = report_->evaluate(checked_x_);
  ++evaluations_;
  if (!e.strict_success) return;
  const double fit = e.fitness(kFinalPenalty);
  if (have_strict_ && !(fit < strict_fitness_)) return;
  have_strict_ = true;
  strict_fitness_ = fit;
  strict_x_ = checked_x_;
}

void Search::record_history(const BestPoint& best) {
  if (search_ == report_ && !tight_) {
    report_f_ = best.f + kFinalPenalty * best.cv;
    report_cv_ = best.cv;
  } else if (!have_recorded_ || !same_point(recorded_x_, best.x)) {
    recorded_x_ = Eigen::Map<const Eigen::VectorXd>(best.x, recorded_x_.size());
    have_recorded_ = true;
    Evaluation e;
    report_->evaluate(best.x, report_ws_, e);
    report_f_ = e.fitness(kFinalPenalty);
    report_cv_ = e.constraint_value;
  }
  history_f_.push_back(report_f_);
  history_cv_.push_back(report_cv_);
}

double Search::strict_violation(const double* xi) {
  // Strict success without FCL: the five conditions on the waypoints, the analytic segment
  // test against the zones and the exact terrain clearance along every segment.
  Evaluation e;
  report_->evaluate(xi, report_ws_, e);
  ++evaluations_;
  const Points& w = report_ws_.waypoints;
  const int n = static_cast<int>(w.rows());
  double v = e.constraint_value + report_->cost().segments_in_zones(w.data(), n);
  const Scenario& s = report_->scenario();
  const double lowest = s.terrain.min_clearance_along(w.data(), n);
  if (lowest < s.limits.terrain_clearance()) {
    const double gap = s.limits.terrain_clearance() - lowest;
    v += gap * gap + 1e-9;
  }
  return v;
}

bool Search::repair(Eigen::VectorXd& xi) {
  const Problem& p = *report_;
  const int dim = p.dimension();
  const double* lower = p.lower().data();
  const double* upper = p.upper().data();
  const double h_safe = p.scenario().limits.terrain_clearance();
  double v_best = strict_violation(xi.data());
  Eigen::VectorXd cand(dim);
  // Keep the candidate if it is closer to strict success.
  auto accept = [&]() {
    hhpso::enforce_bounds(cand.data(), nullptr, lower, upper, dim, BoundsHandling::Clamp, rng_);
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
    if (options_.cancelled()) throw Cancelled();
    for (int d = 0; d < dim; ++d) cand[d] = xi[d] + sigma * standard_normal(rng_);
    sigma = accept() ? std::min(sigma * 1.5, 5.0) : std::max(sigma * 0.9, 1e-3);
  }
  return v_best == 0.0;
}

Result Search::choose(const double* best_x, std::uint64_t seed) {
  const std::string& algorithm = options_.algorithm;
  std::vector<Eigen::VectorXd> candidates = {Eigen::Map<const Eigen::VectorXd>(best_x, dimension())};
  if (have_strict_) candidates.push_back(strict_x_);
  if (have_feasible_) candidates.push_back(feasible_x_);
  Result result = make_result(*report_, candidates[0].data(), algorithm, seed);
  std::size_t chosen = 0;
  for (std::size_t k = 1; k < candidates.size() && !result.strict_success(); ++k) {
    Result r = make_result(*report_, candidates[k].data(), algorithm, seed);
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
      Result r = make_result(*report_, xi.data(), algorithm, seed);
      ++evaluations_;
      if (better_result(r, result)) result = std::move(r);
      if (result.strict_success()) break;
    }
  }
  result.history_fitness = history_f_;
  result.history_constraint_value = history_cv_;
  result.evaluations = evaluations_;
  return result;
}

Result Search::run(Optimizer& optimizer, std::uint64_t seed) {
  const Clock::time_point start = Clock::now();
  if (options_.time_budget_ms > 0) {
    const auto budget =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(options_.time_budget_ms));
    return run(optimizer, seed, start, start + budget);
  }
  return run(optimizer, seed, start, Clock::time_point::max());
}

Result Search::run(Optimizer& optimizer, std::uint64_t seed, Clock::time_point start, Clock::time_point deadline) {
  return run_loop(optimizer, seed, start, deadline, deadline != Clock::time_point::max(), 0);
}

Result Search::run_iterations(Optimizer& optimizer, std::uint64_t seed, Clock::time_point deadline,
                              long max_evaluations) {
  return run_loop(optimizer, seed, Clock::now(), deadline, false, max_evaluations);
}

Result Search::run_loop(Optimizer& optimizer, std::uint64_t seed, Clock::time_point start, Clock::time_point deadline,
                        bool by_clock, long max_evaluations) {
  const bool cut = !by_clock && deadline != Clock::time_point::max();
  const int i_max = options_.iterations;
  const bool schedule = optimizer.penalty_schedule();
  reset(seed);
  optimizer.initialize(*this, scheduled_penalty(1.0 / i_max, schedule));
  // An iteration costs about what the initialization did: the cap stops before passing it.
  const long per_iteration = std::max(evaluations_, 1L);
  // A budget too short for the iterations (predicted from the initialization: an iteration
  // evaluates about 1.5 populations) stretches the schedules over it instead, as a by-clock
  // run does: a run cut at a third of its schedule still has a low penalty and rarely a
  // feasible best.
  constexpr double kIterationCost = 1.5;
  const double fraction_left = kIterationCost * i_max;
  const double init_s = seconds(Clock::now() - start);
  const bool stretch_time = cut && Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(fraction_left * init_s)) >
                                       deadline;
  const bool stretch_cap =
      max_evaluations > 0 && evaluations_ + fraction_left * per_iteration > static_cast<double>(max_evaluations);
  const bool stretched = stretch_time || stretch_cap;
  int alpha = 0;
  for (;;) {
    double progress;
    if (by_clock) {
      const Clock::time_point now = Clock::now();
      if (alpha > 0 && now >= deadline) break;
      const double total = seconds(deadline - start);
      progress = total > 0 ? seconds(now - start) / total : 1.0;
      progress = std::min(std::max(progress, 1.0 / i_max), 1.0);
    } else {
      if (!stretched && alpha >= i_max) break;
      const Clock::time_point now = Clock::now();
      if (alpha > 0 && cut && now >= deadline) break;
      if (alpha > 0 && max_evaluations > 0 && evaluations_ + 2 * per_iteration > max_evaluations) break;
      progress = static_cast<double>(alpha + 1) / i_max;
      if (stretched) {
        progress = 0.0;
        if (stretch_time) progress = seconds(now - start) / std::max(seconds(deadline - start), 1e-12);
        if (stretch_cap) progress = std::max(progress, static_cast<double>(evaluations_) / max_evaluations);
        progress = std::min(std::max(progress, 1.0 / i_max), 1.0);
      }
    }
    if (options_.cancelled()) throw Cancelled();
    ++alpha;
    optimizer.step(*this, progress, scheduled_penalty(progress, schedule));
    if (options_.strict_archive) check_strict_candidate(optimizer.best());
    record_history(optimizer.best());
  }
  optimizer.finish(*this, scheduled_penalty(1.0, schedule));
  if (options_.strict_archive) check_strict_candidate(optimizer.best());
  Result result = choose(optimizer.best().x, seed);
  result.iterations = alpha;
  result.time_s = seconds(Clock::now() - start);
  return result;
}

}  // namespace hhpso
