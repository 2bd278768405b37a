// Planner benchmark: SR (paper success), strict SR, fitness and CV mean ± std, median and
// 90th-percentile plan time over seeds, per scenario and algorithm, single thread; then
// the strict SR of HHPSO on scenario 4 under a wall-clock budget (default 50 ms).
//
// Build and run (from the repository root):
//   cmake -S . -B build -G Ninja -DHHPSO_BUILD_BENCHMARKS=ON && cmake --build build --target bench_planner
//   build/benchmarks/bench_planner                 # the tables (seeds 0–99, 1–4)
//   build/benchmarks/bench_planner --paper         # the paper-exact configuration
//   build/benchmarks/bench_planner --scenarios 4 --algorithms hhpso --set control_points=6
// Options: --scenarios LIST, --algorithms LIST, --seeds N (0..N-1), --first-seed S,
//          --paper, --set KEY=VALUE (repeatable; keys listed in apply()), --quiet,
//          --budget-ms B (the budget row; 0 = skip it), --why (count why plans are not
//          strictly successful), --cpu-time (plan times as the process's CPU time, steadier
//          on a shared machine; budgets stay wall-clock), --plans (one line a plan: its F, CV,
//          evaluations and the sum of its waypoints in full precision, to diff two builds),
//          --markdown (the tables as Markdown, for benchmarks/results_page.py).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hhpso/hhpso.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;

namespace {

std::vector<std::string> split(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Milliseconds on the wall clock, or of the process's CPU time.
double now_ms(bool cpu_time) {
  if (cpu_time) {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool as_bool(const std::string& v) { return v == "1" || v == "true" || v == "on" || v == "yes"; }

// The route seeds' keys, where the library has them (this file builds against older
// versions too, for benchmarks/speed.py).
template <class P, class = void>
struct HasRouteSeed : std::false_type {};
template <class P>
struct HasRouteSeed<P, std::void_t<decltype(std::declval<P&>().route_seed)>> : std::true_type {};
template <class P>
bool apply_route_seed(P& pso, const std::string& key, const std::string& v) {
  if constexpr (HasRouteSeed<P>::value) {
    if (key == "route_seed") return pso.route_seed = as_bool(v), true;
    if (key == "route_share") return pso.route_share = std::atof(v.c_str()), true;
  }
  return false;
}

// The refinement's and the auto-sizing's keys, where the library has them.
template <class O, class = void>
struct HasRefine : std::false_type {};
template <class O>
struct HasRefine<O, std::void_t<decltype(std::declval<O&>().refine.enabled)>> : std::true_type {};
template <class O, class = void>
struct HasAutoSize : std::false_type {};
template <class O>
struct HasAutoSize<O, std::void_t<decltype(std::declval<O&>().auto_size)>> : std::true_type {};
template <class O>
bool apply_refine(O& o, const std::string& key, const std::string& v) {
  if constexpr (HasRefine<O>::value)
    if (key == "refine") return o.refine.enabled = as_bool(v), true;
  if constexpr (HasAutoSize<O>::value)
    if (key == "auto_size") return o.auto_size = as_bool(v), true;
  return false;
}

// The algorithm as PlannerOptions holds it: its registry name, or in older versions an enum
// (the call is dependent on S, so it is looked up only where this branch is taken).
template <class S>
auto to_algorithm(const S& name) {
  if constexpr (std::is_same_v<decltype(PlannerOptions::algorithm), S>) return name;
  else return algorithm_from_string(name);
}

void apply(PlannerOptions& o, const std::string& key, const std::string& v) {
  const double d = std::atof(v.c_str());
  if (key == "particles") o.particles = std::atoi(v.c_str());
  else if (key == "iterations") o.iterations = std::atoi(v.c_str());
  else if (key == "waypoints") o.problem.waypoints = std::atoi(v.c_str());
  else if (key == "control_points") o.problem.control_points = std::atoi(v.c_str());
  else if (key == "time_budget_ms") o.time_budget_ms = d;
  else if (key == "restarts") o.restarts = std::atoi(v.c_str());
  else if (key == "threads") o.threads = std::atoi(v.c_str());
  else if (key == "w") o.pso.w = d;
  else if (key == "c1") o.pso.c1 = d;
  else if (key == "c2") o.pso.c2 = d;
  else if (key == "velocity_clamp") o.pso.velocity_clamp = d;
  else if (key == "bounds") o.bounds = bounds_handling_from_string(v);
  else if (key == "cauchy_scale") o.pso.cauchy_scale = d;
  else if (key == "injection_decay") o.pso.injection_decay = d;
  else if (key == "first_injection") o.pso.first_injection = d;
  else if (key == "mission_margin") o.pso.mission_margin = d;
  else if (key == "init_clearance_floor") o.pso.init_clearance_floor = as_bool(v);
  else if (apply_route_seed(o.pso, key, v)) {
  } else if (key == "init_lateral_band")
    o.pso.init_lateral_band = v == "truncate" ? LateralBand::Truncate : LateralBand::Clamp;
  else if (key == "heuristic_init") o.pso.heuristic_init = as_bool(v);
  else if (key == "penalty_schedule") o.pso.penalty_schedule = as_bool(v);
  else if (key == "mutation") o.pso.mutation = as_bool(v);
  else if (key == "injection") o.pso.injection = as_bool(v);
  else if (key == "margin_altitude") o.margins.altitude = d;
  else if (key == "margin_slope") o.margins.slope = d;
  else if (key == "margin_turn") o.margins.turn = d;
  else if (key == "margin_nfz") o.margins.nfz = d;
  else if (key == "feasibility_first") o.feasibility_first = as_bool(v);
  else if (key == "segment_checks") o.segment_checks = as_bool(v);
  else if (key == "repair") o.repair = as_bool(v);
  else if (apply_refine(o, key, v)) {
  } else if (key == "strict_archive") o.strict_archive = as_bool(v);
  else if (key == "feasible_archive") o.feasible_archive = as_bool(v);
  else {
    std::fprintf(stderr, "unknown key %s\n", key.c_str());
    std::exit(2);
  }
}

struct Stats {
  double mean = 0, sd = 0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(s.sd / (v.size() - 1)) : 0;
  return s;
}
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> scenarios = {1, 2, 3, 4};
  std::vector<std::string> algorithms = algorithm_names();  // HHPSO, its ablations, the baselines
  int seeds = 100, first_seed = 0;
  bool paper = false, quiet = false, why = false, cpu_time = false, plans = false, markdown = false;
  double budget_ms = 50.0;
  std::vector<std::pair<std::string, std::string>> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scenarios") {
      scenarios.clear();
      for (auto& s : split(next())) scenarios.push_back(std::atoi(s.c_str()));
    } else if (a == "--algorithms") {
      algorithms = split(next());
    } else if (a == "--seeds") {
      seeds = std::atoi(next().c_str());
    } else if (a == "--first-seed") {
      first_seed = std::atoi(next().c_str());
    } else if (a == "--paper") {
      paper = true;
    } else if (a == "--budget-ms") {
      budget_ms = std::atof(next().c_str());
    } else if (a == "--why") {
      why = true;
    } else if (a == "--cpu-time") {
      cpu_time = true;
    } else if (a == "--plans") {
      plans = true;
    } else if (a == "--markdown") {
      markdown = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--set") {
      const std::string kv = next();
      const auto eq = kv.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "--set needs KEY=VALUE\n");
        return 2;
      }
      sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  // The columns' header (a Markdown table's header and rule with --markdown).
  const auto header = [&] {
    if (markdown)
      std::printf(
          "| scenario | algorithm | SR %% | strict %% | fitness | CV | median ms | p90 ms | evals |\n"
          "|---|---|---|---|---|---|---|---|---|\n");
    else
      std::printf("%-4s %-14s %6s %7s %16s %16s %9s %9s %7s\n", "scn", "algorithm", "SR%", "strict%", "fitness", "CV",
                  "med ms", "p90 ms", "evals");
  };
  if (!quiet) {
    std::printf("config: %s", paper ? "paper-exact" : "defaults");
    for (auto& [k, v] : sets) std::printf(" %s=%s", k.c_str(), v.c_str());
    std::printf(", seeds %d..%d%s\n", first_seed, first_seed + seeds - 1, markdown ? "\n" : "");
    header();
  }
  auto run = [&](int sc, const std::string& alg, double budget) {
    const Scenario scenario = generate_scenario(paper_scenario_options(sc));
    {
      PlannerOptions o = paper ? PlannerOptions::paper(to_algorithm(alg)) : PlannerOptions{};
      o.algorithm = to_algorithm(alg);
      for (auto& [k, v] : sets) apply(o, k, v);
      if (budget > 0) o.time_budget_ms = budget;
      std::vector<double> fit, cv, ms;
      int ok = 0, strict = 0, why_cv = 0, why_seg = 0, why_clear = 0;
      int why_g[5] = {0, 0, 0, 0, 0};
      long evals = 0;
      for (int s = first_seed; s < first_seed + seeds; ++s) {
        o.seed = static_cast<std::uint64_t>(s);
        const double t0 = now_ms(cpu_time);
        const Result r = plan(scenario, o);
        ms.push_back(now_ms(cpu_time) - t0);
        fit.push_back(r.fitness());
        cv.push_back(r.evaluation.constraint_value);
        ok += r.success();
        strict += r.strict_success();
        if (plans)
          std::printf("plan %d %s seed %d: F %.17g CV %.17g evaluations %ld strict %d waypoints %.17g\n", sc,
                      alg.c_str(), s, r.fitness(), r.evaluation.constraint_value, r.evaluations,
                      static_cast<int>(r.strict_success()), r.waypoints.sum());
        if (!r.strict_success()) {
          why_cv += r.evaluation.constraint_value > 0;
          why_g[0] += r.evaluation.g1_climb > 0;
          why_g[1] += r.evaluation.g2_glide > 0;
          why_g[2] += r.evaluation.g3_turn > 0;
          why_g[3] += r.evaluation.g4_altitude > 0;
          why_g[4] += r.evaluation.h1_nfz > 0;
          why_seg += r.evaluation.first_segment_in_nfz >= 0;
          why_clear += r.evaluation.min_polyline_clearance < scenario.limits.h_safe;
        }
        evals += r.evaluations;
      }
      const Stats f = stats(fit), c = stats(cv);
      std::printf(markdown ? "| %d | %s | %.1f | %.1f | %.3f ± %.3f | %.3f ± %.3f | %.2f | %.2f | %ld |"
                           : "%-4d %-14s %6.1f %7.1f %7.3f ± %-6.3f %7.3f ± %-6.3f %9.2f %9.2f %7ld",
                  sc, alg.c_str(), 100.0 * ok / seeds, 100.0 * strict / seeds, f.mean, f.sd, c.mean, c.sd,
                  quantile(ms, 0.5), quantile(ms, 0.9), evals / seeds);
      if (why)
        std::printf(
            "   not strict: cv>0 %d (g1 %d g2 %d g3 %d g4 %d h1 %d), segment in nfz %d, "
            "polyline clearance %d",
            why_cv, why_g[0], why_g[1], why_g[2], why_g[3], why_g[4], why_seg, why_clear);
      std::printf("\n");
      std::fflush(stdout);
    }
  };
  for (int sc : scenarios)
    for (const std::string& alg : algorithms) run(sc, alg, 0.0);
  if (budget_ms > 0 && sets.empty() && !paper) {
    if (!quiet) {
      std::printf(markdown ? "\nWith a time budget of %g ms:\n\n" : "with a time budget of %g ms:\n", budget_ms);
      if (markdown) header();
    }
    run(4, "hhpso", budget_ms);
  }
  return 0;
}
