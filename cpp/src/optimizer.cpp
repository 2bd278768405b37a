#include "hhpso/optimizer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <thread>

#include "hhpso/error.hpp"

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
      case BoundsHandling::Random: {
        std::uniform_real_distribution<double> u(lo, hi);
        xd = hi > lo ? u(rng) : lo;
        if (v) v[d] = 0.0;
        break;
      }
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

SegmentZoneTest::SegmentZoneTest(const std::vector<NoFlyZone>& zones) {
  if (zones.empty()) return;
  gx0_ = gy0_ = std::numeric_limits<double>::infinity();
  gx1_ = gy1_ = -std::numeric_limits<double>::infinity();
  for (const NoFlyZone& nz : zones) {
    Zone z{};
    z.x0 = nz.lower().x();
    z.y0 = nz.lower().y();
    z.x1 = nz.upper().x();
    z.y1 = nz.upper().y();
    z.z0 = nz.z_min();
    z.z1 = nz.z_max();
    z.cx = nz.center().x();
    z.cy = nz.center().y();
    z.r2 = nz.radius() * nz.radius();
    z.first = static_cast<int>(vertices_.size() / 2);
    z.count = nz.shape() == NoFlyZone::Shape::Cylinder ? 0 : static_cast<int>(nz.vertices().rows());
    for (int i = 0; i < z.count; ++i) {
      vertices_.push_back(nz.vertices()(i, 0));
      vertices_.push_back(nz.vertices()(i, 1));
    }
    zones_.push_back(z);
    gx0_ = std::min(gx0_, z.x0);
    gy0_ = std::min(gy0_, z.y0);
    gx1_ = std::max(gx1_, z.x1);
    gy1_ = std::max(gy1_, z.y1);
  }
  // Cells of about the size of a zone: a waypoint segment then meets a handful of zones.
  const double extent = std::max({gx1_ - gx0_, gy1_ - gy0_, 1e-6});
  cell_ = std::max(extent / 32.0, 1e-3);
  gnx_ = std::max(1, static_cast<int>(std::ceil((gx1_ - gx0_) / cell_)));
  gny_ = std::max(1, static_cast<int>(std::ceil((gy1_ - gy0_) / cell_)));
  std::vector<std::vector<int>> lists(static_cast<std::size_t>(gnx_) * gny_);
  auto cx = [&](double x) { return std::min(gnx_ - 1, std::max(0, static_cast<int>((x - gx0_) / cell_))); };
  auto cy = [&](double y) { return std::min(gny_ - 1, std::max(0, static_cast<int>((y - gy0_) / cell_))); };
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    const Zone& z = zones_[k];
    for (int j = cy(z.y0); j <= cy(z.y1); ++j)
      for (int i = cx(z.x0); i <= cx(z.x1); ++i) lists[j * gnx_ + i].push_back(static_cast<int>(k));
  }
  cells_.assign(1, 0);
  for (const auto& l : lists) {
    items_.insert(items_.end(), l.begin(), l.end());
    cells_.push_back(static_cast<int>(items_.size()));
  }
}

bool SegmentZoneTest::hits(int zone, const Vector3& a, const Vector3& b) const {
  return hits(zones_.at(static_cast<std::size_t>(zone)), a.data(), b.data());
}

bool SegmentZoneTest::hits(const Zone& z, const double* a, const double* b) const {
  // Footprint bounding boxes first.
  if (std::max(a[0], b[0]) < z.x0 || std::min(a[0], b[0]) > z.x1 ||
      std::max(a[1], b[1]) < z.y0 || std::min(a[1], b[1]) > z.y1)
    return false;
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  double t0 = 0.0, t1 = 1.0;
  // Clip to z_min <= z <= z_max.
  if (dz != 0.0) {
    double ta = (z.z0 - a[2]) / dz, tb = (z.z1 - a[2]) / dz;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  } else if (a[2] < z.z0 || a[2] > z.z1) {
    return false;
  }
  if (z.count == 0) {
    // Cylinder: closest point of the clipped 2-D segment to the centre.
    const double ux = z.cx - a[0], uy = z.cy - a[1];
    const double dd = dx * dx + dy * dy;
    double t = dd > 0.0 ? (ux * dx + uy * dy) / dd : t0;
    t = std::min(std::max(t, t0), t1);
    const double ex = a[0] + t * dx - z.cx, ey = a[1] + t * dy - z.cy;
    return ex * ex + ey * ey <= z.r2;
  }
  // Convex footprint, counter-clockwise: inside is left of every edge (Cyrus–Beck).
  const double* v = vertices_.data() + 2 * z.first;
  for (int i = 0; i < z.count; ++i) {
    const int j = i + 1 == z.count ? 0 : i + 1;
    const double vx = v[2 * i], vy = v[2 * i + 1];
    const double ex = v[2 * j] - vx, ey = v[2 * j + 1] - vy;
    // f(t) = e × (p(t) − v) >= 0 is inside this edge's half-plane.
    const double f0 = ex * (a[1] - vy) - ey * (a[0] - vx);
    const double df = ex * dy - ey * dx;
    if (df == 0.0) {
      if (f0 < 0.0) return false;
      continue;
    }
    const double t = -f0 / df;
    if (df > 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

int SegmentZoneTest::segments_hit(const double* w, int n) const {
  if (zones_.empty()) return 0;
  int count = 0;
  for (int s = 0; s + 1 < n; ++s) {
    const double* a = w + 3 * s;
    const double* b = a + 3;
    const double lx = std::min(a[0], b[0]), hx = std::max(a[0], b[0]);
    const double ly = std::min(a[1], b[1]), hy = std::max(a[1], b[1]);
    if (hx < gx0_ || lx > gx1_ || hy < gy0_ || ly > gy1_) continue;
    const int i0 = std::max(0, static_cast<int>((lx - gx0_) / cell_));
    const int i1 = std::min(gnx_ - 1, static_cast<int>((hx - gx0_) / cell_));
    const int j0 = std::max(0, static_cast<int>((ly - gy0_) / cell_));
    const int j1 = std::min(gny_ - 1, static_cast<int>((hy - gy0_) / cell_));
    bool hit = false;
    for (int j = j0; j <= j1 && !hit; ++j)
      for (int i = i0; i <= i1 && !hit; ++i) {
        const int c = j * gnx_ + i;
        for (int k = cells_[c]; k < cells_[c + 1]; ++k)
          if (hits(zones_[items_[k]], a, b)) {
            hit = true;
            break;
          }
      }
    count += hit;
  }
  return count;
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
