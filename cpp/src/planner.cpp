#include "hhpso/planner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "hhpso/bspline.hpp"
#include "hhpso/certification.hpp"
#include "hhpso/error.hpp"
#include "hhpso/refine.hpp"
#include "hhpso/route_seed.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

namespace {

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double seconds(Search::Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

std::uint64_t restart_seed(std::uint64_t seed, int restart) {
  return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(restart) + 1));
}

Result run_restarts(int restarts, int threads, const std::function<std::optional<Result>(int)>& run) {
  if (restarts < 1) throw InvalidInput("restarts must be >= 1, got " + std::to_string(restarts));
  if (threads < 1) throw InvalidInput("threads must be >= 1, got " + std::to_string(threads));
  std::vector<std::optional<Result>> results(restarts);
  std::vector<std::exception_ptr> errors(restarts);
  auto work = [&](int k) {
    try {
      results[k] = run(k);
      if (results[k]) results[k]->restart = k;
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  const int workers = std::min(threads, restarts);
  if (workers <= 1) {
    for (int k = 0; k < restarts; ++k) work(k);
  } else {
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (int t = 0; t < workers; ++t)
      pool.emplace_back([&] {
        for (int k = next++; k < restarts; k = next++) work(k);
      });
    for (auto& t : pool) t.join();
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  int best = -1;
  long evaluations = 0;
  for (int k = 0; k < restarts; ++k) {
    if (!results[k]) continue;
    evaluations += results[k]->evaluations;
    if (best < 0 || better_result(*results[k], *results[best])) best = k;
  }
  if (best < 0) throw std::logic_error("run_restarts: every run declined");
  Result out = std::move(*results[best]);
  out.evaluations = evaluations;
  return out;
}

namespace {

using Clock = Search::Clock;

/// The options of the doubled resolutions of `options`' encoding (ResolutionOptions): the
/// decision control points k → 2k − 1, at most resolution.doublings times and up to
/// resolution.max_control_points; none without the refinement.
std::vector<PlannerOptions> finer_options(const PlannerOptions& options) {
  std::vector<PlannerOptions> out;
  if (!options.refine.enabled) return out;
  PlannerOptions o = options;
  for (int level = 0; level < options.resolution.doublings; ++level) {
    const int k = 2 * o.problem.control_points - 1;
    if (k > Limits::kMaxControlPoints || k > options.resolution.max_control_points) break;
    o.problem.control_points = k;
    out.push_back(o);
  }
  return out;
}

/// The problems of a plan and the route seeds fitted to the searched one (none when the
/// world does not need them), built once and shared by its runs; with the problems of the
/// finer resolutions its refinements go on to.
struct PlanProblems {
  PlanProblems(const Scenario& scenario, const PlannerOptions& options, const RouteSeed* route)
      : problems(scenario, options), finer(finer_options(options)) {
    if (route && route->active()) seeds = route->fit(problems.search());
    loops = route && route->turns() > 0;
    for (const PlannerOptions& o : finer) fine.push_back(std::make_unique<SearchProblems>(scenario, o));
  }
  SearchProblems problems;
  DecisionMatrix seeds;
  bool loops = false;  // the seeds are loop routes (RouteSeed::turns)
  std::vector<PlannerOptions> finer;
  std::vector<std::unique_ptr<SearchProblems>> fine;
  const DecisionMatrix* route_seeds() const { return seeds.rows() > 0 ? &seeds : nullptr; }
};

/// The options a refinement searches with: the altitude margin is refine.altitude_margin.
/// margins.altitude keeps a swarm's plans strict along their segments; the refinement checks
/// strictness itself, and the default 0.1 m of height cost its plans about 1 % of F
/// (docs/refinement-and-budgets.md). The other margins are the caller's intent and stay.
PlannerOptions refine_options(const PlannerOptions& options) {
  PlannerOptions o = options;
  o.margins.altitude = options.refine.altitude_margin;
  return o;
}

/// The refinements of a plan at its finer resolutions (PlanProblems::fine): a search and a
/// CMA-ES each, for one thread. run() doubles a refined plan's polygon (the same curve) and
/// refines it in the finer encoding, level after level.
class FinerStages {
 public:
  FinerStages(const PlanProblems& plan, const RefineOptions& refine) {
    for (std::size_t l = 0; l < plan.fine.size(); ++l) {
      const SearchProblems& p = *plan.fine[l];
      searches_.push_back(std::make_unique<Search>(p.search(), p.report(), refine_options(plan.finer[l])));
      refiners_.push_back(std::make_unique<Refiner>(searches_.back()->dimension(), refine));
    }
  }

  /// The best (better_result) of `start` and its refinements at each finer resolution, each
  /// from the previous one's plan; each of at most `per_stage` evaluations (0: until it
  /// converges) and all within `cap` (0: none) and `deadline`. Its evaluations add theirs.
  Result run(Result start, std::uint64_t seed, long per_stage, long cap, Search::Clock::time_point deadline,
             bool check_at_cut, std::size_t levels) {
    Result best = std::move(start);
    const Result* from = &best;
    Result current;
    long spent = 0;
    for (std::size_t l = 0; l < std::min(levels, searches_.size()); ++l) {
      if (cap > 0 && spent >= cap) break;
      if (deadline != Search::Clock::time_point::max() && Search::Clock::now() >= deadline) break;
      Search& search = *searches_[l];
      const Points polygon = BSpline::doubled(from->control_points);
      Eigen::VectorXd x(search.dimension());
      for (Eigen::Index j = 1; j + 1 < polygon.rows(); ++j) x.segment<3>(3 * (j - 1)) = polygon.row(j).transpose();
      Result doubled = make_result(search.report(), x.data(), from->algorithm, from->seed);
      doubled.evaluations = 0;
      doubled.history_fitness = from->history_fitness;
      doubled.history_constraint_value = from->history_constraint_value;
      doubled.iterations = from->iterations;
      doubled.restart = from->restart;
      doubled.time_s = from->time_s;
      search.reset(splitmix64(seed ^ splitmix64(l + 1)));
      long stage = per_stage;
      if (cap > 0) stage = stage > 0 ? std::min(stage, std::max(cap - spent, 1L)) : std::max(cap - spent, 1L);
      current = refine_result(search, *refiners_[l], std::move(doubled), stage, deadline, check_at_cut);
      spent += current.evaluations;
      if (better_result(current, best)) {
        const long before = best.evaluations;
        best = current;
        best.evaluations = before;
        from = &best;
      } else {
        from = &current;
      }
    }
    best.evaluations += spent;
    return best;
  }

 private:
  std::vector<std::unique_ptr<Search>> searches_;
  std::vector<std::unique_ptr<Refiner>> refiners_;
};

/// The rows of the plan's route seeds (PlanProblems::seeds) refined as plans of their own
/// (RefineOptions::route_starts): the distinct ones, at most refine.route_starts. The swarm
/// keeps the seeds whose start is best (the shortest routes) and ends in their basin, with
/// jittered copies; a seed as fitted, refined, reaches its own basin's bottom, and a longer
/// route that flies low for longer often has the lowest (docs/refinement-and-budgets.md).
std::vector<Eigen::Index> route_starts(const PlanProblems& plan, const RefineOptions& refine) {
  std::vector<Eigen::Index> out;
  const DecisionMatrix& s = plan.seeds;
  for (Eigen::Index i = 0; i < s.rows() && static_cast<int>(out.size()) < refine.route_starts; ++i) {
    bool seen = false;
    for (const Eigen::Index j : out) seen = seen || s.row(j) == s.row(i);
    if (!seen) out.push_back(i);
  }
  return out;
}

/// The settings of the route starts' refinements: `refine`, ranking by violation first for
/// loop routes with route_violation_first (a loop flies at the turn limit all along, where
/// the feasible set is thin; the bulges of `descent` refined worse so).
RefineOptions route_refine_options(const RefineOptions& refine, bool loops) {
  RefineOptions o = refine;
  o.violation_first = refine.violation_first || (loops && refine.route_violation_first);
  return o;
}

/// Route seed `row` of `plan` refined by `refiner` in `polish` for at most `length`
/// evaluations, a plan with `like`'s history; its evaluations are the refinement's.
Result refine_route_start(const PlanProblems& plan, Eigen::Index row, Search& polish, Refiner& refiner,
                          const Result& like, std::uint64_t seed, long length, Search::Clock::time_point deadline,
                          bool check_at_cut) {
  const Eigen::VectorXd x = plan.seeds.row(row).transpose();
  Result start = make_result(polish.report(), x.data(), like.algorithm, like.seed);
  start.evaluations = 0;
  start.history_fitness = like.history_fitness;
  start.history_constraint_value = like.history_constraint_value;
  start.iterations = like.iterations;
  start.restart = like.restart;
  start.time_s = like.time_s;
  polish.reset(splitmix64(seed ^ splitmix64(0x524F555445ull + static_cast<std::uint64_t>(row))));
  return refine_result(polish, refiner, std::move(start), length, deadline, check_at_cut);
}

/// The seed of swarm run j > 0 of a run seeded `seed` (RefineOptions::swarm_runs): a stream
/// of its own, apart from the restarts' (restart_seed).
std::uint64_t swarm_run_seed(std::uint64_t seed, int j) {
  return splitmix64(seed ^ splitmix64(0x5357524Dull + static_cast<std::uint64_t>(j)));
}

/// One run of `options.algorithm` on `plan` from `seed`, until `deadline`
/// (Clock::time_point::max(): the iteration count), then, when the refinement is on, the best
/// of it and options.refine.swarm_runs − 1 more swarm runs (without a budget; more while none
/// is strict, up to options.refine.strict_swarm_runs in all) refined by
/// options.refine.evaluations evaluations, and that of the first
/// options.resolution.unbudgeted_doublings finer resolutions, options.resolution.evaluations
/// each.
Result single_run(const PlanProblems& plan, const PlannerOptions& options, std::uint64_t seed,
                  Clock::time_point deadline) {
  if (options.cancelled()) throw Cancelled();
  const SearchProblems& problems = plan.problems;
  Search search(problems.search(), problems.report(), options);
  const std::unique_ptr<Optimizer> optimizer =
      make_optimizer(problems.search(), options, options.context(plan.route_seeds()));
  Result r = search.run(*optimizer, seed, Clock::now(), deadline);
  if (!options.refine.enabled || options.refine.evaluations == 0) return r;
  if (deadline == Clock::time_point::max()) {
    const int most = std::max(options.refine.swarm_runs, options.refine.strict_swarm_runs);
    for (int j = 1; j < most; ++j) {
      if (j >= options.refine.swarm_runs && r.strict_success()) break;
      if (options.cancelled()) throw Cancelled();
      const std::unique_ptr<Optimizer> other =
          make_optimizer(problems.search(), options, options.context(plan.route_seeds()));
      Result o = search.run(*other, swarm_run_seed(seed, j), Clock::now(), deadline);
      const long both = r.evaluations + o.evaluations;
      if (better_result(o, r)) r = std::move(o);
      r.evaluations = both;
    }
  }
  Search polish(problems.search(), problems.report(), refine_options(options));
  polish.reset(splitmix64(seed));  // its own stream, not the run's again
  Refiner refiner(search.dimension(), options.refine);
  // The evaluation count is the refinement's own length, not a budget: check where it ends.
  r = refine_result(polish, refiner, std::move(r), options.refine.evaluations, deadline, true);
  std::optional<Refiner> route_refiner;  // built only for a world with route seeds
  for (const Eigen::Index i : route_starts(plan, options.refine)) {
    if (!route_refiner) route_refiner.emplace(search.dimension(), route_refine_options(options.refine, plan.loops));
    if (options.cancelled()) throw Cancelled();
    Result o = refine_route_start(plan, i, polish, *route_refiner, r, seed, options.refine.evaluations, deadline, true);
    const long both = r.evaluations + o.evaluations;
    if (better_result(o, r)) r = std::move(o);
    r.evaluations = both;
  }
  if (plan.fine.empty() || options.resolution.evaluations == 0) return r;
  FinerStages finer(plan, options.refine);
  return finer.run(std::move(r), seed, options.resolution.evaluations, 0, deadline, true,
                   static_cast<std::size_t>(options.resolution.unbudgeted_doublings));
}

/// The budget left after `setup`, less a small reserve for the final evaluation.
Clock::time_point end_of(const PlannerOptions& options, Clock::time_point t0) {
  const double budget = options.time_budget_ms / 1000.0;
  const double usable = std::max(budget - std::min(0.05 * budget, 1e-3), 0.0);
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(usable));
}

/// restarts split the budget (or run their iterations) as given.
Result plan_restarts(const Scenario& scenario, const PlannerOptions& options, const RouteSeed* route,
                     Clock::time_point t0) {
  const PlanProblems problems(scenario, options, route);
  const bool timed = options.time_budget_ms > 0;
  const int workers = std::min(options.threads, options.restarts);
  const Clock::time_point t_setup = Clock::now();
  const int waves = (options.restarts + workers - 1) / workers;
  Clock::duration slot{};
  if (timed) {
    // The budget left after the setup is split into waves of `workers` restarts each.
    slot = std::max(end_of(options, t0) - t_setup, Clock::duration::zero()) / waves;
  }
  const Clock::time_point end_of_budget = timed ? t_setup + slot * waves : Clock::time_point::max();
  return run_restarts(options.restarts, options.threads, [&](int k) -> std::optional<Result> {
    if (options.cancelled()) throw Cancelled();
    // A restart whose share of the budget is already spent is not run (restart 0 always is).
    if (timed && k > 0 && Clock::now() >= end_of_budget) return std::nullopt;
    const Clock::time_point deadline = timed ? t_setup + slot * (k / workers + 1) : Clock::time_point::max();
    return single_run(problems, options, restart_seed(options.seed, k), deadline);
  });
}

/// A budget (time, evaluations or both) spent on a portfolio: runs of options.iterations
/// iterations seeded restart_seed(seed, k) for k = 0, 1, … (run 0 is the plan without a
/// budget), each refined until it converges, while the budget lasts; the best plan of all
/// wins. The first run is started whatever the budget. Every stage depends on the budget
/// only through where it is cut, and what a cut stage yields is what a longer one would
/// have met too (a later run cut short is dropped, a cut refinement keeps only its
/// scheduled strictness checks), so once the first run is complete a larger budget replays
/// a smaller one's stages and goes on: never less strict, never a higher F (with an
/// evaluation budget exactly; with a time budget up to where the clock cuts).
Result plan_portfolio(const Scenario& scenario, const PlannerOptions& options, const RouteSeed* route,
                      Clock::time_point t0) {
  const PlanProblems plan(scenario, options, route);
  const SearchProblems& problems = plan.problems;
  const Clock::time_point end = options.time_budget_ms > 0 ? end_of(options, t0) : Clock::time_point::max();
  const long cap = options.evaluation_budget;
  Search search(problems.search(), problems.report(), options);
  Search polish(problems.search(), problems.report(), refine_options(options));
  Refiner refiner(search.dimension(), options.refine.under_budget());
  std::optional<Refiner> route_refiner;  // built only for a world with route seeds
  if (plan.seeds.rows() > 0)
    route_refiner.emplace(search.dimension(), route_refine_options(options.refine.under_budget(), plan.loops));
  // The finer resolutions start from a refined plan: a local step (the defaults'), not the
  // budget's wider one (docs/refinement-and-budgets.md).
  FinerStages finer(plan, options.refine);
  std::optional<Result> best;
  long evaluations = 0;
  const auto left = [&] { return cap > 0 ? std::max(cap - evaluations, 1L) : 0L; };
  const auto spent = [&] { return Clock::now() >= end || (cap > 0 && evaluations >= cap); };
  for (int k = 0; k == 0 || !spent(); ++k) {
    if (options.cancelled()) throw Cancelled();
    const std::unique_ptr<Optimizer> optimizer =
        make_optimizer(problems.search(), options, options.context(plan.route_seeds()));
    const std::uint64_t seed = restart_seed(options.seed, k);
    Result r = search.run_iterations(*optimizer, seed, end, left());
    r.restart = k;
    evaluations += r.evaluations;
    // A later run cut by the budget is dropped: a larger budget would have run it further,
    // to a plan that need not be as good.
    if (k > 0 && r.iterations < options.iterations) break;
    // Refine a strict plan, or any plan while none is strict (the refinement then seeks
    // strictness first); a run whose plan is not strict cannot beat a strict incumbent.
    const bool refine = options.refine.enabled && (r.strict_success() || !best || !best->strict_success());
    if (refine && (k == 0 || !spent())) {
      const long before = r.evaluations;
      // A plan that is not strict gets the defaults' refinement length, not a convergence:
      // seeking strictness from outside the strict set rarely ends in it, and another run
      // usually does (RefineOptions::strict_swarm_runs). A fixed length keeps the stages
      // independent of the budget but for where it cuts.
      const bool strict = r.strict_success();
      long length = left();
      if (!strict) length = cap > 0 ? std::min(length, options.refine.evaluations) : options.refine.evaluations;
      polish.reset(splitmix64(seed));
      r = refine_result(polish, refiner, std::move(r), length, end, false);
      evaluations += r.evaluations - before;
      if (!spent() && r.strict_success()) {
        const long coarse = r.evaluations;
        r = finer.run(std::move(r), seed, 0, left(), end, false, plan.fine.size());
        evaluations += r.evaluations - coarse;
      }
      // Then the refinement restarts from the route seeds (RefineOptions::route_starts), each
      // of the defaults' fixed length, a better one going on at the finer resolutions.
      if (k == 0)
        for (const Eigen::Index i : route_starts(plan, options.refine)) {
          if (spent()) break;
          const long most = cap > 0 ? std::min(left(), options.refine.evaluations) : options.refine.evaluations;
          Result o = refine_route_start(plan, i, polish, *route_refiner, r, seed, most, end, false);
          evaluations += o.evaluations;
          if (!spent() && o.strict_success() && better_result(o, r)) {
            const long coarse = o.evaluations;
            o = finer.run(std::move(o), seed, 0, left(), end, false, plan.fine.size());
            evaluations += o.evaluations - coarse;
          }
          if (better_result(o, r)) {
            const long counted = r.evaluations;
            r = std::move(o);
            r.evaluations = counted;
          }
        }
    }
    if (!best || better_result(r, *best)) best = std::move(r);
  }
  best->evaluations = evaluations;
  return std::move(*best);
}

}  // namespace

Result plan(const Scenario& scenario, const PlannerOptions& given) {
  const Clock::time_point t0 = Clock::now();
  given.validate();
  PlannerOptions options = given;
  options.problem = given.sized_problem(scenario);
  // Route seeds for the PSO's heuristic initialization where the world needs them; with
  // auto-sizing, a bent detour also gets the control points to follow it.
  std::optional<RouteSeed> route;
  const OptimizerInfo& algorithm = find_optimizer(options.algorithm);
  if (algorithm.route_seeds && algorithm.route_seeds(options)) {
    route.emplace(scenario);
    if (options.auto_size) {
      options.problem.control_points = route->control_points(options.problem.control_points);
      options.problem.waypoints = route->waypoints(options.problem.waypoints);
    }
  }
  const RouteSeed* seeds = route ? &*route : nullptr;
  // Under a budget the portfolio, unless the caller asked for the paper's way of spending
  // it (refinement off: one long run whose schedules stretch over the budget, or restarts
  // that split it).
  const bool portfolio =
      options.budgeted() && (options.until_strict || options.refine.enabled || options.evaluation_budget > 0);
  Result best = portfolio ? plan_portfolio(scenario, options, seeds, t0) : plan_restarts(scenario, options, seeds, t0);
  best.algorithm = options.algorithm;
  best.seed = options.seed;
  best.scenario = scenario.name;
  // FCL checks the returned plan (docs/model.md, "Certification"); part of its time.
  best.certification = certify(scenario, best.waypoints);
  best.time_s = seconds(Clock::now() - t0);
  return best;
}

}  // namespace hhpso
