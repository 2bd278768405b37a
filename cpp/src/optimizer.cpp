#include "hhpso/optimizer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <thread>

#include "hhpso/error.hpp"
#include "hhpso/random.hpp"

namespace hhpso {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] void bad(const std::string& field, const std::string& rule, const std::string& got) {
  throw InvalidInput(field + " must be " + rule + ", got " + got);
}

void require_finite(const char* field, double v) {
  if (!std::isfinite(v)) bad(field, "finite", num(v));
}

void require_at_least(const char* field, double v, double lo, bool strict = false) {
  require_finite(field, v);
  if (strict ? !(v > lo) : !(v >= lo)) bad(field, (strict ? "> " : ">= ") + num(lo), num(v));
}

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Offset a convex counter-clockwise polygon outward by d (edges moved along their normals,
// new vertices where neighbouring offset edges meet).
Eigen::MatrixX2d offset_polygon(const Eigen::MatrixX2d& v, double d) {
  const Eigen::Index k = v.rows();
  Eigen::MatrixX2d out(k, 2);
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector2d prev = v.row((i + k - 1) % k), cur = v.row(i), next = v.row((i + 1) % k);
    Eigen::Vector2d e1 = (cur - prev).normalized(), e2 = (next - cur).normalized();
    Eigen::Vector2d n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());  // outward for CCW
    Eigen::Vector2d bis = n1 + n2;
    const double c = bis.norm();
    if (c < 1e-12) {
      out.row(i) = cur + d * n1;
      continue;
    }
    bis /= c;
    const double cos_half = std::max(bis.dot(n1), 1e-6);
    out.row(i) = cur + bis * (d / cos_half);
  }
  return out;
}

}  // namespace

std::string to_string(BoundsHandling handling) {
  switch (handling) {
    case BoundsHandling::Clamp: return "clamp";
    case BoundsHandling::Reflect: return "reflect";
    case BoundsHandling::Random: return "random";
  }
  return "clamp";
}

BoundsHandling bounds_handling_from_string(const std::string& name) {
  if (name == "clamp") return BoundsHandling::Clamp;
  if (name == "reflect") return BoundsHandling::Reflect;
  if (name == "random") return BoundsHandling::Random;
  bad("bounds", "one of clamp, reflect, random", "'" + name + "'");
}

void enforce_bounds(double* x, double* v, const double* lower, const double* upper, int dim,
                    BoundsHandling handling, std::mt19937_64& rng) {
  for (int d = 0; d < dim; ++d) {
    const double lo = lower[d], hi = upper[d];
    double xd = x[d];
    if (xd >= lo && xd <= hi) continue;
    switch (handling) {
      case BoundsHandling::Clamp:
        xd = xd > hi ? hi : lo;  // NaN goes to the lower bound
        if (v) v[d] = 0.0;
        break;
      case BoundsHandling::Reflect:
        xd = xd > hi ? hi - (xd - hi) : lo + (lo - xd);
        xd = std::min(std::max(xd, lo), hi);
        if (v) v[d] = -v[d];
        break;
      case BoundsHandling::Random:
        xd = hi > lo ? uniform(rng, lo, hi) : lo;
        if (v) v[d] = 0.0;
        break;
    }
    // NaN positions (an unbounded velocity) end on the lower bound rather than propagate.
    if (!(xd >= lo && xd <= hi)) xd = lo;
    x[d] = xd;
  }
}

Scenario tightened_scenario(const Scenario& scenario, const ConstraintMargins& m) {
  Scenario s = scenario;
  s.limits.h_safe += m.altitude;
  s.limits.theta_max = std::max(s.limits.theta_max - m.turn, 1e-3);
  s.limits.climb[2] -= m.slope;
  s.limits.glide[2] += m.slope;
  if (m.nfz != 0.0) {
    const double d = m.nfz;
    for (NoFlyZone& z : s.no_fly_zones) {
      const double z0 = z.z_min() - d, z1 = z.z_max() + d;
      switch (z.shape()) {
        case NoFlyZone::Shape::Box:
          z = NoFlyZone::box(z.center().x(), z.center().y(), z.length() + 2 * d,
                             z.width() + 2 * d, z.yaw(), z0, z1);
          break;
        case NoFlyZone::Shape::Cylinder:
          z = NoFlyZone::cylinder(z.center().x(), z.center().y(), z.radius() + d, z0, z1);
          break;
        case NoFlyZone::Shape::Polygon:
          z = NoFlyZone::polygon(offset_polygon(z.vertices(), d), z0, z1);
          break;
      }
    }
  }
  return s;
}

PlannerOptions PlannerOptions::paper(const std::string& algorithm) {
  PlannerOptions o;
  o.algorithm = algorithm;
  o.margins = ConstraintMargins{};
  o.feasibility_first = false;
  o.segment_checks = false;
  o.strict_archive = false;
  o.feasible_archive = false;
  o.repair = false;
  o.init_clearance_floor = false;
  return o;
}

PlannerOptions::Pieces PlannerOptions::pieces() const {
  Pieces p{true, true, true, true};
  if (algorithm == "heuristic-pso") {
    p = {true, false, false, false};
  } else if (algorithm == "hybrid-pso") {
    p = {false, true, true, true};
  }
  if (heuristic_init) p.heuristic_init = *heuristic_init;
  if (penalty_schedule) p.penalty_schedule = *penalty_schedule;
  if (mutation) p.mutation = *mutation;
  if (injection) p.injection = *injection;
  return p;
}

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = {"hhpso", "heuristic-pso", "hybrid-pso"};
  return names;
}

void PlannerOptions::validate() const {
  const auto& names = algorithm_names();
  if (std::find(names.begin(), names.end(), algorithm) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    bad("algorithm", "one of " + list, "'" + algorithm + "'");
  }
  if (particles < 1) bad("particles", ">= 1", std::to_string(particles));
  if (iterations < 1) bad("iterations", ">= 1", std::to_string(iterations));
  if (waypoints < 4) bad("waypoints", ">= 4", std::to_string(waypoints));
  if (control_points < 2) bad("control_points", ">= 2", std::to_string(control_points));
  require_at_least("time_budget_ms", time_budget_ms, 0.0);
  if (restarts < 1) bad("restarts", ">= 1", std::to_string(restarts));
  if (threads < 1) bad("threads", ">= 1", std::to_string(threads));
  require_finite("w", w);
  require_at_least("c1", c1, 0.0);
  require_at_least("c2", c2, 0.0);
  require_at_least("velocity_clamp", velocity_clamp, 0.0);
  require_at_least("cauchy_scale", cauchy_scale, 0.0, true);
  require_at_least("injection_decay", injection_decay, 0.0);
  if (injection_decay > 1.0) bad("injection_decay", "<= 1", num(injection_decay));
  if (first_injection) {
    require_at_least("first_injection", *first_injection, 0.0);
    if (*first_injection > particles)
      bad("first_injection", "<= particles (" + std::to_string(particles) + ")",
          num(*first_injection));
  }
  require_at_least("mission_margin", mission_margin, 0.0);
  require_at_least("margins.altitude", margins.altitude, 0.0);
  require_at_least("margins.slope", margins.slope, 0.0);
  require_at_least("margins.turn", margins.turn, 0.0);
  require_at_least("margins.nfz", margins.nfz, 0.0);
}

std::uint64_t restart_seed(std::uint64_t seed, int restart) {
  return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(restart) + 1));
}

bool better_result(const Result& a, const Result& b) {
  if (a.evaluation.strict_success != b.evaluation.strict_success)
    return a.evaluation.strict_success;
  if (a.evaluation.success != b.evaluation.success) return a.evaluation.success;
  const double fa = a.fitness(), fb = b.fitness();
  if (fa != fb) return fa < fb;
  return a.restart < b.restart;
}

Result run_restarts(int restarts, int threads, const std::function<Result(int)>& run) {
  if (restarts < 1) bad("restarts", ">= 1", std::to_string(restarts));
  if (threads < 1) bad("threads", ">= 1", std::to_string(threads));
  std::vector<Result> results(restarts);
  std::vector<std::exception_ptr> errors(restarts);
  auto work = [&](int k) {
    try {
      results[k] = run(k);
      results[k].restart = k;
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
  int best = 0;
  long evaluations = 0;
  for (int k = 0; k < restarts; ++k) {
    evaluations += results[k].evaluations;
    if (k > 0 && better_result(results[k], results[best])) best = k;
  }
  Result out = std::move(results[best]);
  out.evaluations = evaluations;
  return out;
}

}  // namespace hhpso
