// Which local method should refine a plan: hhpso's CMA-ES (refine.hpp, one batch evaluation
// a generation) against NLopt's derivative-free local methods (one point at a time), from
// the same starts (each world's unrefined plans) with the same evaluations, strict success
// kept as a wall (a point the search sees as infeasible scores a constant above every
// feasible one; COBYLA gets the constraint value as its constraint instead) and the result
// checked for strict success as the planner checks it. Prints, per method and evaluation
// count, the median gap of F to the best any method found from that start, how often the
// method found that best (within 0.1 %), and the median time of a refinement.
//
// Built with -DHHPSO_BUILD_BENCHMARKS=ON when NLopt is installed (Debian: libnlopt-cxx-dev):
//   build/benchmarks/refine_methods [--seeds N] [--evaluations 2000,20000] SCENARIO...
// A scenario is 1..4 (the paper's) or a scenario JSON file (hhpso scenario generate ...).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "hhpso/hhpso.hpp"
#include "hhpso/refine.hpp"
#include "hhpso/scenario_generator.hpp"
#include "hhpso/search.hpp"

using namespace hhpso;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

Scenario load(const std::string& name) {
  if (name.size() == 1 && name[0] >= '1' && name[0] <= '4')
    return generate_scenario(paper_scenario_options(name[0] - '0'));
  return Scenario::load(name);
}

struct Wall {
  Search* search;
  long evaluations = 0;
  double best_f = 0;
  bool have = false;
  Eigen::VectorXd best_x;
};

double wall_objective(unsigned n, const double* x, double*, void* data) {
  Wall& w = *static_cast<Wall*>(data);
  double f, cv;
  w.search->evaluate(x, f, cv);
  ++w.evaluations;
  if (cv > 0.0) return 1e3 + 10.0 * cv;
  if (!w.have || f < w.best_f) {
    w.best_f = f;
    w.best_x = Eigen::Map<const Eigen::VectorXd>(x, n);
    w.have = true;
  }
  return f;
}

double cv_constraint(unsigned, const double* x, double*, void* data) {
  Wall& w = *static_cast<Wall*>(data);
  double f, cv;
  w.search->evaluate(x, f, cv);
  return cv;
}

// F of the best strict point an NLopt method reaches from x0 (strict), in `evaluations`.
double nlopt_refine(nlopt::algorithm algorithm, Search& search, const Eigen::VectorXd& x0, double f0,
                    long evaluations) {
  const int n = search.dimension();
  nlopt::opt opt(algorithm, static_cast<unsigned>(n));
  std::vector<double> lo(search.lower(), search.lower() + n), hi(search.upper(), search.upper() + n), step(n);
  for (int d = 0; d < n; ++d) step[d] = 0.02 * (hi[d] - lo[d]);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_initial_step(step);
  opt.set_maxeval(static_cast<int>(evaluations));
  opt.set_xtol_rel(1e-9);
  Wall w{&search};
  opt.set_min_objective(wall_objective, &w);
  if (algorithm == nlopt::LN_COBYLA) opt.add_inequality_constraint(cv_constraint, &w, 0.0);
  std::vector<double> x(x0.data(), x0.data() + n);
  double fx = 0;
  try {
    opt.optimize(x, fx);
  } catch (const std::exception&) {
    // NLopt's roundoff-limited and forced stops: the best point met still counts.
  }
  if (w.have && w.best_f < f0 && search.strict_violation(w.best_x.data()) == 0.0) return w.best_f;
  return f0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 4;
  std::vector<long> budgets = {2000, 20000};
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (a == "--evaluations" && i + 1 < argc) {
      budgets.clear();
      for (const std::string& b : split(argv[++i])) budgets.push_back(std::atol(b.c_str()));
    } else {
      names.push_back(a);
    }
  }
  if (names.empty()) names = {"1", "2", "3", "4"};
  const std::vector<std::pair<std::string, nlopt::algorithm>> methods = {{"cma-es (hhpso)", nlopt::NUM_ALGORITHMS},
                                                                         {"nlopt bobyqa", nlopt::LN_BOBYQA},
                                                                         {"nlopt sbplx", nlopt::LN_SBPLX},
                                                                         {"nlopt neldermead", nlopt::LN_NELDERMEAD},
                                                                         {"nlopt cobyla", nlopt::LN_COBYLA}};
  using Clock = std::chrono::steady_clock;
  for (long budget : budgets) {
    // results[method][start] = F, times[method][start] = ms
    std::vector<std::vector<double>> results(methods.size()), times(methods.size());
    for (const std::string& name : names) {
      const Scenario scenario = load(name);
      for (int seed = 0; seed < seeds; ++seed) {
        PlannerOptions o;
        o.seed = static_cast<std::uint64_t>(seed);
        o.refine.enabled = false;
        const Result start = plan(scenario, o);
        if (!start.strict_success()) continue;
        o.problem = o.sized_problem(scenario);
        o.problem.control_points = static_cast<int>(start.control_points.rows()) - 2;
        o.problem.waypoints = static_cast<int>(start.waypoints.rows());
        const SearchProblems problems(scenario, o);
        Eigen::VectorXd x0(3 * o.problem.control_points);
        for (int j = 0; j < o.problem.control_points; ++j)
          x0.segment<3>(3 * j) = start.control_points.row(j + 1).transpose();
        for (std::size_t m = 0; m < methods.size(); ++m) {
          Search search(problems.search(), problems.report(), o);
          search.reset(static_cast<std::uint64_t>(seed) + 1);
          const Clock::time_point t0 = Clock::now();
          double f;
          if (methods[m].second == nlopt::NUM_ALGORITHMS) {
            Refiner refiner(search.dimension(), o.refine.under_budget());
            f = refine_result(search, refiner, start, budget, Clock::time_point::max(), true).fitness();
          } else {
            f = nlopt_refine(methods[m].second, search, x0, start.fitness(), budget);
          }
          times[m].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
          results[m].push_back(f);
        }
      }
    }
    const std::size_t starts = results[0].size();
    std::printf("%ld evaluations, %zu strict starts\n%-18s %10s %8s %8s\n", budget, starts, "method", "gap %", "best %",
                "ms");
    for (std::size_t m = 0; m < methods.size(); ++m) {
      std::vector<double> gaps;
      int best = 0;
      for (std::size_t k = 0; k < starts; ++k) {
        double lo = results[0][k];
        for (const auto& r : results) lo = std::min(lo, r[k]);
        gaps.push_back(100.0 * (results[m][k] - lo) / lo);
        best += results[m][k] <= lo * 1.001;
      }
      std::printf("%-18s %10.2f %8.0f %8.2f\n", methods[m].first.c_str(), median(gaps),
                  100.0 * best / std::max<std::size_t>(starts, 1), median(times[m]));
    }
  }
  return 0;
}
