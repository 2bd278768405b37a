// Fitness throughput: Problem::fitness evaluations per second on one thread.
//
// Builds the Problem for a scenario (default: the paper's scenario 4, generated with
// hhpso::generate_scenario(hhpso::paper_scenario_options(4)): rugged terrain, 20 radars,
// 20 missiles, 20 no-fly zones, 35 waypoints), draws a fixed set of random decision vectors ξ
// in the bounds, and times Problem::fitness over the set, several repeats; prints the median,
// min and max evaluations per second.
//
//   bench_fitness [--scenario FILE | --paper K] [--samples N] [--passes P] [--repeats R]
//                 [--waypoints N] [--control-points M] [--distribution uniform|near-line]
//                 [--seed S] [--breakdown] [--batch N] [--strict] [--cpu-time] [--json]
//
// --distribution near-line draws ξ about the start–goal line (±15 m across, ±5 m up), the
// region an optimizer spends its time in, where the threats and zones are; uniform (default)
// draws over the whole box bounds. --breakdown also times the spline and the cost model alone.
// --batch N also times Problem::fitness_batch on populations of N (where the library has it:
// this file builds against older versions too, for benchmarks/speed.py). --strict also times
// the full evaluation with the strict segment checks (Problem::evaluate of a vector) on the
// first 1,000 samples. --cpu-time times with the process's CPU time instead of the wall clock.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "hhpso/error.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/scenario_generator.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Seconds on the wall clock, or of CPU time of this process with --cpu-time (steadier on a
// shared machine, where the wall clock also counts the time other jobs hold the core).
bool g_cpu_time = false;
double now_seconds() {
  if (g_cpu_time) {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

struct Options {
  std::string scenario_file;
  int paper = 4;
  int samples = 10000;
  int passes = 10;
  int repeats = 7;
  int waypoints = -1;
  int control_points = -1;
  std::string distribution = "uniform";
  unsigned long long seed = 1;
  bool breakdown = false;
  int batch = 0;
  bool strict = false;
  bool json = false;
};

[[noreturn]] void usage(const char* prog, const std::string& why) {
  std::fprintf(stderr,
               "%s\nusage: %s [--scenario FILE | --paper K] [--samples N] [--passes P] [--repeats R]\n"
               "       [--waypoints N] [--control-points M] [--distribution uniform|near-line]\n"
               "       [--seed S] [--breakdown] [--batch N] [--strict] [--cpu-time] [--json]\n",
               why.c_str(), prog);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(argv[0], "missing value for " + a);
      return argv[++i];
    };
    auto integer = [&](int lo) {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (*end != '\0' || n < lo) usage(argv[0], a + " needs an integer >= " + std::to_string(lo) + ", got " + v);
      return static_cast<int>(n);
    };
    if (a == "--scenario") o.scenario_file = value();
    else if (a == "--paper") o.paper = integer(1);
    else if (a == "--samples") o.samples = integer(1);
    else if (a == "--passes") o.passes = integer(1);
    else if (a == "--repeats") o.repeats = integer(1);
    else if (a == "--waypoints") o.waypoints = integer(4);
    else if (a == "--control-points") o.control_points = integer(1);
    else if (a == "--distribution") o.distribution = value();
    else if (a == "--seed") o.seed = static_cast<unsigned long long>(integer(0));
    else if (a == "--breakdown") o.breakdown = true;
    else if (a == "--batch") o.batch = integer(1);
    else if (a == "--strict") o.strict = true;
    else if (a == "--cpu-time") g_cpu_time = true;
    else if (a == "--json") o.json = true;
    else if (a == "-h" || a == "--help") usage(argv[0], "Times hhpso::Problem::fitness on one thread.");
    else usage(argv[0], "unknown option " + a);
  }
  if (o.distribution != "uniform" && o.distribution != "near-line")
    usage(argv[0], "--distribution must be uniform or near-line, got " + o.distribution);
  return o;
}

std::vector<double> draw(const hhpso::Problem& p, const Options& o) {
  std::mt19937_64 rng(o.seed);
  const int dim = p.dimension();
  std::vector<double> xs(static_cast<std::size_t>(o.samples) * dim);
  const hhpso::Scenario& s = p.scenario();
  const hhpso::Vector3 d = s.goal - s.start;
  const hhpso::Vector3 across = hhpso::Vector3(-d.y(), d.x(), 0).normalized();
  std::uniform_real_distribution<double> u01(0.0, 1.0), side(-15.0, 15.0), up(-5.0, 5.0);
  for (int k = 0; k < o.samples; ++k) {
    double* xi = xs.data() + static_cast<std::size_t>(k) * dim;
    for (int j = 0; j < p.decision_points(); ++j) {
      if (o.distribution == "uniform") {
        for (int c = 0; c < 3; ++c) {
          const int i = 3 * j + c;
          xi[i] = p.lower()(i) + (p.upper()(i) - p.lower()(i)) * u01(rng);
        }
      } else {
        const double t = (j + 1.0) / (p.decision_points() + 1.0);
        hhpso::Vector3 q = s.start + d * t + across * side(rng);
        q.z() = s.terrain.height(q.x(), q.y()) + 10.0 + up(rng);
        for (int c = 0; c < 3; ++c) {
          const int i = 3 * j + c;
          xi[i] = std::min(std::max(q(c), p.lower()(i)), p.upper()(i));
        }
      }
    }
  }
  return xs;
}

struct Stats {
  double median = 0, min = 0, max = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Stats s;
  s.min = v.front();
  s.max = v.back();
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return s;
}

// Runs `body` (one pass over all samples) `passes` times per repeat; returns evaluations/s
// of each repeat.
template <typename Body>
std::vector<double> time_repeats(const Options& o, Body&& body) {
  body();  // warm-up: caches, page faults
  std::vector<double> rates;
  for (int r = 0; r < o.repeats; ++r) {
    const double t0 = now_seconds();
    for (int pass = 0; pass < o.passes; ++pass) body();
    const double seconds = now_seconds() - t0;
    rates.push_back(static_cast<double>(o.samples) * o.passes / seconds);
  }
  return rates;
}

// Problem::fitness_batch where the library has it (detected, so that this file builds
// against versions without it): evaluations/s over populations of o.batch, else 0.
template <typename P, typename = void>
struct HasBatch : std::false_type {};
template <typename P>
struct HasBatch<P, std::void_t<decltype(&P::fitness_batch)>> : std::true_type {};

template <typename P>
Stats time_batch(const P& problem, const std::vector<double>& xs, const Options& o, double& checksum) {
  if constexpr (HasBatch<P>::value) {
    typename P::BatchWorkspace ws(problem, o.batch);
    std::vector<double> out(static_cast<std::size_t>(o.samples));
    const int dim = problem.dimension();
    return stats(time_repeats(o, [&] {
      for (int k = 0; k < o.samples; k += o.batch)
        problem.fitness_batch(xs.data() + static_cast<std::size_t>(k) * dim, std::min(o.batch, o.samples - k),
                              hhpso::kFinalPenalty, ws, out.data() + k);
      checksum += out[o.samples / 2];
    }));
  } else {
    (void)problem, (void)xs, (void)o, (void)checksum;
    return Stats{};
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    const hhpso::Scenario scenario = o.scenario_file.empty()
                                         ? hhpso::generate_scenario(hhpso::paper_scenario_options(o.paper))
                                         : hhpso::Scenario::load(o.scenario_file);
    hhpso::ProblemOptions po;
    if (o.waypoints > 0) po.waypoints = o.waypoints;
    if (o.control_points > 0) po.control_points = o.control_points;
    const hhpso::Problem problem(scenario, po);
    const std::vector<double> xs = draw(problem, o);
    const int dim = problem.dimension();
    hhpso::Problem::Workspace ws(problem);

    double checksum = 0;  // keeps the loop from being optimized away
    int feasible = 0;
    for (int k = 0; k < o.samples; ++k) {
      hhpso::Evaluation e;
      problem.evaluate(xs.data() + static_cast<std::size_t>(k) * dim, ws, e);
      feasible += e.constraint_value == 0.0;
    }
    const Stats fitness = stats(time_repeats(o, [&] {
      double sum = 0;
      for (int k = 0; k < o.samples; ++k)
        sum += problem.fitness(xs.data() + static_cast<std::size_t>(k) * dim, hhpso::kFinalPenalty, ws);
      checksum += sum;
    }));

    Stats batch, strict;
    if (o.batch > 0) batch = time_batch(problem, xs, o, checksum);
    if (o.strict) {
      // The full evaluation as the planner's strict archive and final choice run it.
      Options so = o;
      so.samples = std::min(o.samples, 1000);
      so.passes = 1;
      std::vector<Eigen::VectorXd> vs;
      for (int k = 0; k < so.samples; ++k)
        vs.push_back(Eigen::Map<const Eigen::VectorXd>(xs.data() + static_cast<std::size_t>(k) * dim, dim));
      strict = stats(time_repeats(so, [&] {
        for (const Eigen::VectorXd& v : vs) checksum += problem.evaluate(v).strict_success;
      }));
    }

    Stats spline, cost;
    if (o.breakdown) {
      // The two halves of fitness(): control polygon → waypoints, waypoints → evaluation.
      const int n = problem.spline().waypoints();
      std::vector<hhpso::Points> paths;
      std::vector<double> polygons;
      for (int k = 0; k < o.samples; ++k) {
        Eigen::VectorXd xi = Eigen::Map<const Eigen::VectorXd>(xs.data() + static_cast<std::size_t>(k) * dim, dim);
        const hhpso::Points c = problem.control_polygon(xi);
        polygons.insert(polygons.end(), c.data(), c.data() + c.size());
        paths.push_back(problem.spline().evaluate(c));
      }
      const std::size_t stride = static_cast<std::size_t>(problem.decision_points() + 2) * 3;
      hhpso::Points out(n, 3);
      spline = stats(time_repeats(o, [&] {
        for (int k = 0; k < o.samples; ++k) {
          problem.spline().evaluate(polygons.data() + k * stride, out.data());
          checksum += out(n / 2, 0);
        }
      }));
      cost = stats(time_repeats(o, [&] {
        hhpso::Evaluation e;
        for (int k = 0; k < o.samples; ++k) {
          problem.cost().evaluate(paths[k].data(), n, e);
          checksum += e.objective;
        }
      }));
    }

    const int waypoints = problem.spline().waypoints();
    if (o.json) {
      std::printf(
          "{\"benchmark\": \"fitness\", \"scenario\": \"%s\", \"radars\": %zu, \"missiles\": %zu, "
          "\"no_fly_zones\": %zu, \"waypoints\": %d, \"decision_points\": %d, \"distribution\": \"%s\", "
          "\"samples\": %d, \"passes\": %d, \"repeats\": %d, \"threads\": 1, "
          "\"evals_per_second\": {\"median\": %.0f, \"min\": %.0f, \"max\": %.0f}",
          scenario.name.c_str(), scenario.radars.size(), scenario.missiles.size(), scenario.no_fly_zones.size(),
          waypoints, problem.decision_points(), o.distribution.c_str(), o.samples, o.passes, o.repeats, fitness.median,
          fitness.min, fitness.max);
      if (o.batch > 0)
        std::printf(", \"batch\": %d, \"batch_evals_per_second\": {\"median\": %.0f}", o.batch, batch.median);
      if (o.strict) std::printf(", \"strict_evals_per_second\": {\"median\": %.0f}", strict.median);
      if (o.breakdown)
        std::printf(", \"spline_per_second\": {\"median\": %.0f}, \"cost_per_second\": {\"median\": %.0f}",
                    spline.median, cost.median);
      std::printf(", \"feasible_fraction\": %.4f, \"checksum\": %.17g}\n", double(feasible) / o.samples, checksum);
    } else {
      std::printf("scenario %s: %zu radars, %zu missiles, %zu no-fly zones; %d waypoints, %d decision points\n",
                  scenario.name.c_str(), scenario.radars.size(), scenario.missiles.size(), scenario.no_fly_zones.size(),
                  waypoints, problem.decision_points());
      std::printf("%d %s samples x %d passes, %d repeats, 1 thread (%.1f %% of samples feasible)\n", o.samples,
                  o.distribution.c_str(), o.passes, o.repeats, 100.0 * feasible / o.samples);
      std::printf("Problem::fitness: %.0f evals/s median (min %.0f, max %.0f), %.2f us/eval\n", fitness.median,
                  fitness.min, fitness.max, 1e6 / fitness.median);
      if (o.batch > 0 && batch.median > 0)
        std::printf("Problem::fitness_batch (populations of %d): %.0f evals/s median, %.2f us/eval\n", o.batch,
                    batch.median, 1e6 / batch.median);
      else if (o.batch > 0) std::printf("Problem::fitness_batch: not in this version\n");
      if (o.strict)
        std::printf("full strict evaluation (Problem::evaluate): %.0f evals/s median, %.2f us/eval\n", strict.median,
                    1e6 / strict.median);
      if (o.breakdown)
        std::printf("  spline alone %.0f /s (%.2f us), cost model alone %.0f /s (%.2f us)\n", spline.median,
                    1e6 / spline.median, cost.median, 1e6 / cost.median);
      std::printf("(checksum %.6g)\n", checksum);
    }
    return 0;
  } catch (const hhpso::InvalidInput& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
