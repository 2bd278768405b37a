#include "hhpso/route_seed.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/QR>

#include "hhpso/auto_size.hpp"
#include "hhpso/detail/route_loop.hpp"
#include "hhpso/limits.hpp"
#include "route_grid.hpp"

namespace hhpso {

namespace {

using detail::bulge;

constexpr double kPi = 3.14159265358979323846;
/// The route's altitude is kept this far above H_safe over the terrain.
constexpr double kAltitudeMargin = 1.0;

/// A horizontal polyline given altitudes: linear in horizontal arc length from the start's
/// to the goal's, kept H_safe + kAltitudeMargin above the terrain (sampled every `step` m).
Points with_altitudes(const Scenario& s, const std::vector<Eigen::Vector2d>& xy, double step) {
  std::vector<Eigen::Vector2d> dense;
  for (std::size_t k = 0; k + 1 < xy.size(); ++k) {
    const double len = (xy[k + 1] - xy[k]).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 0; i < n; ++i) dense.push_back(xy[k] + (xy[k + 1] - xy[k]) * (double(i) / n));
  }
  dense.push_back(xy.back());
  std::vector<double> arc(dense.size(), 0.0);
  for (std::size_t k = 1; k < dense.size(); ++k) arc[k] = arc[k - 1] + (dense[k] - dense[k - 1]).norm();
  const double total = std::max(arc.back(), 1e-12);
  Points out(static_cast<Eigen::Index>(dense.size()), 3);
  for (std::size_t k = 0; k < dense.size(); ++k) {
    const double t = arc[k] / total;
    double z = s.start.z() + t * (s.goal.z() - s.start.z());
    if (k > 0 && k + 1 < dense.size())
      z = std::max(z, s.terrain.height(dense[k].x(), dense[k].y()) + s.limits.terrain_clearance() + kAltitudeMargin);
    out.row(static_cast<Eigen::Index>(k)) << dense[k].x(), dense[k].y(), z;
  }
  out.row(0) = s.start.transpose();
  out.row(out.rows() - 1) = s.goal.transpose();
  return out;
}

double horizontal_length(const Points& p) {
  double total = 0.0;
  for (Eigen::Index i = 1; i < p.rows(); ++i) total += (p.row(i).head<2>() - p.row(i - 1).head<2>()).norm();
  return total;
}

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Least-squares decision control points whose waypoints follow `route`, clamped to the
/// bounds; `waypoints` receives their waypoints.
Eigen::VectorXd fit_route(const Problem& problem, const Points& route, Points& waypoints) {
  const Eigen::MatrixXd& basis = problem.spline().basis();
  const Eigen::Index n = basis.rows(), m = basis.cols() - 1, k = problem.decision_points();
  const Scenario& s = problem.scenario();
  const Points target = RouteSeed::resample(route, static_cast<int>(n));
  Eigen::MatrixXd rhs(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    rhs.row(i) = target.row(i) - basis(i, 0) * s.start.transpose() - basis(i, m) * s.goal.transpose();
  const Eigen::MatrixXd inner = basis.middleCols(1, k);
  const Eigen::MatrixXd control = inner.colPivHouseholderQr().solve(rhs);  // k × 3
  Eigen::VectorXd xi(3 * k);
  for (Eigen::Index j = 0; j < k; ++j)
    for (int c = 0; c < 3; ++c)
      xi[3 * j + c] = std::clamp(control(j, c), problem.lower()[3 * j + c], problem.upper()[3 * j + c]);
  Points polygon(m + 1, 3);
  polygon.row(0) = s.start.transpose();
  for (Eigen::Index j = 0; j < k; ++j) polygon.row(j + 1) << xi[3 * j], xi[3 * j + 1], xi[3 * j + 2];
  polygon.row(m) = s.goal.transpose();
  waypoints = problem.spline().evaluate(polygon);
  return xi;
}

/// [S, ξ, T] as the problem's waypoints.
Points waypoints_of(const Problem& problem, const Eigen::VectorXd& xi) {
  const Scenario& s = problem.scenario();
  const Eigen::Index m = problem.spline().control_points() - 1, k = problem.decision_points();
  Points polygon(m + 1, 3);
  polygon.row(0) = s.start.transpose();
  for (Eigen::Index j = 0; j < k; ++j) polygon.row(j + 1) << xi[3 * j], xi[3 * j + 1], xi[3 * j + 2];
  polygon.row(m) = s.goal.transpose();
  return problem.spline().evaluate(polygon);
}

/// True if every segment of the waypoints climbs and descends within the limits.
bool slopes_hold(const Scenario& s, const Points& w) {
  for (Eigen::Index i = 0; i + 1 < w.rows(); ++i) {
    const double run = (w.row(i + 1).head<2>() - w.row(i).head<2>()).norm();
    const double rise = w(i + 1, 2) - w(i, 2);
    if (!(run > 1e-9)) return false;
    const double slope = rise / run, z = w(i, 2);
    if (slope > s.limits.max_climb(z) || slope < s.limits.min_glide(z)) return false;
  }
  return true;
}

/// Refit the altitudes of `xi` to the lowest profile slopes at fraction u of the limits
/// allow along its waypoints' horizontal arc length H: z(H) = max(floor, z_S − u·glide·H,
/// z_T − u·climb·(H_total − H)), floor being H_safe + kAltitudeMargin above the terrain:
/// down from the start, low over the ground, up to the goal. The objective's f2 pays for
/// every metre above the ground, so the seed flies as low as the slopes let it. With u = 0
/// the profile is the even one instead: linear in H from the start's altitude to the goal's.
void fit_profile(const Problem& problem, double u, Eigen::VectorXd& xi) {
  const Eigen::MatrixXd& basis = problem.spline().basis();
  const Eigen::Index n = basis.rows(), m = basis.cols() - 1, k = problem.decision_points();
  const Scenario& s = problem.scenario();
  const VehicleLimits& lim = s.limits;
  // The limits read at the ends of the altitude range (as AutoSize::scale does).
  const double z_low = std::min({s.start.z(), s.goal.z(), s.terrain.min_height() + lim.terrain_clearance()});
  const double z_high = std::max(s.start.z(), s.goal.z());
  const double climb = u * std::min(lim.max_climb(z_low), lim.max_climb(z_high));
  const double glide = u * std::min(-lim.min_glide(z_low), -lim.min_glide(z_high));
  for (int pass = 0; pass < 2; ++pass) {
    const Points w = waypoints_of(problem, xi);
    Eigen::VectorXd arc = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 1; i < n; ++i) arc[i] = arc[i - 1] + (w.row(i).head<2>() - w.row(i - 1).head<2>()).norm();
    if (!(arc[n - 1] > 0)) return;
    Eigen::VectorXd rhs(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double floor = s.terrain.height(w(i, 0), w(i, 1)) + lim.terrain_clearance() + kAltitudeMargin;
      const double z = u > 0
                           ? std::max({floor, s.start.z() - glide * arc[i], s.goal.z() - climb * (arc[n - 1] - arc[i])})
                           : s.start.z() + (s.goal.z() - s.start.z()) * arc[i] / arc[n - 1];
      rhs[i] = z - basis(i, 0) * s.start.z() - basis(i, m) * s.goal.z();
    }
    const Eigen::VectorXd z = basis.middleCols(1, k).colPivHouseholderQr().solve(rhs);
    for (Eigen::Index j = 0; j < k; ++j)
      xi[3 * j + 2] = std::clamp(z[j], problem.lower()[3 * j + 2], problem.upper()[3 * j + 2]);
  }
}

/// The lowest of the profiles of kProfileUses whose fitted waypoints keep the slope limits
/// (the spline smooths a profile's corners, which can steepen its slopes), else the even one.
void low_profile(const Problem& problem, Eigen::VectorXd& xi) {
  Eigen::VectorXd trial = xi;
  for (double u : RouteSeed::kProfileUses) {
    trial = xi;
    fit_profile(problem, u, trial);
    if (slopes_hold(problem.scenario(), waypoints_of(problem, trial))) {
      xi = trial;
      return;
    }
  }
  fit_profile(problem, 0.0, xi);
}

}  // namespace

RouteSeed::RouteSeed(const Scenario& scenario) : scenario_(scenario) {
  const Scenario& s = scenario_;
  const Eigen::Vector2d a = s.start.head<2>(), b = s.goal.head<2>();
  const double straight = (b - a).norm();
  if (!(straight > 0)) return;

  // Slope: the straight line breaks β(z) or α(z). Per side, one route per slope use,
  // shortest first (the swarm keeps the shortest that is strict): sine bulges where the map
  // has room for the first use's (descents only: climbs are left to the heuristic there, see
  // the header), else loops, for climbs and descents alike.
  const AutoSize::Scale scale = AutoSize::scale(s);
  if (scale.required_horizontal > straight) {
    required_horizontal_ = scale.required_horizontal;
    const bool descent = s.goal.z() < s.start.z();
    const double sides[2] = {1.0, -1.0};
    bool bulges[2];
    double max_radius[2];
    for (int k = 0; k < 2; ++k) {
      const double room = detail::bulge_room(s, sides[k], kLoopMargin);
      bulges[k] = detail::bulge_length(s, room, sides[k]) >= required_horizontal_ / kSlopeUses[0];
      max_radius[k] = detail::loop_room(s, sides[k], kLoopMargin);
    }
    for (double use : kSlopeUses)
      for (int k = 0; k < 2; ++k) {
        const double target = required_horizontal_ / use;
        if (bulges[k]) {
          if (!descent) continue;
          // The sine bulge's height for the target length as a first route (fit() adjusts
          // it to the fitted spline): L ≈ |ST|·sqrt(1 + (πh/|ST|)²/2) is close enough here.
          const double ratio = target / straight;
          const double h = straight / kPi * std::sqrt(std::max(2.0 * (ratio * ratio - 1.0), 0.0));
          routes_.push_back(with_altitudes(s, bulge(s, h, sides[k], 200), 2.0));
          turns_.push_back(0);
        } else {
          if (use < kLoopUseMin || !(max_radius[k] > 0)) continue;
          const double extra = target - straight;
          const int turns = std::max(1, static_cast<int>(std::ceil(extra / (2 * kPi * max_radius[k]))));
          routes_.push_back(with_altitudes(s, detail::loop(s, extra, sides[k], turns, max_radius[k], 2.0), 2.0));
          turns_.push_back(turns);
        }
        sides_.push_back(sides[k]);
        uses_.push_back(use);
        radii_.push_back(max_radius[k]);
      }
    if (!routes_.empty()) {
      need_ = Need::Slope;
      return;
    }
  }

  // Blocked: a grid route round the zones, when going round them may need a wide detour.
  const detail::GridRoute blocked = detail::blocked_route(s, kDetourTrigger * straight);
  if (blocked.vertices.empty()) return;
  const std::vector<Eigen::Vector2d>& route = blocked.vertices;
  const Eigen::Vector2d u = (b - a) / straight;
  for (const Eigen::Vector2d& p : route)
    detour_ = std::max(detour_, std::abs(u.x() * (p - a).y() - u.y() * (p - a).x()));
  bends_ = detail::count_bends(route);
  if (detour_ > kDetourTrigger * straight) {
    need_ = Need::Blocked;
    routes_.push_back(with_altitudes(s, route, blocked.cell));
  }
}

int RouteSeed::turns() const { return turns_.empty() ? 0 : *std::max_element(turns_.begin(), turns_.end()); }

int RouteSeed::control_points(int given) const {
  const int cap = std::max(given, Limits::kMaxControlPoints);
  if (need_ == Need::Slope && turns() > 0) return std::clamp(kControlBase + kControlPerTurn * turns(), given, cap);
  if (need_ != Need::Blocked) return given;
  return std::clamp(kControlPerBend * bends_, given, cap);
}

int RouteSeed::waypoints(int given) const {
  double length = 0.0, spacing = kRouteSpacing;
  if (need_ == Need::Slope && turns() > 0) {
    // Segments short enough that a loop turns by at most half of θ_max a waypoint.
    double radius = 1e300;
    for (std::size_t r = 0; r < routes_.size(); ++r) {
      if (turns_[r] == 0) continue;
      const double extra = required_horizontal_ / uses_[r] - (scenario_.goal - scenario_.start).head<2>().norm();
      radius = std::min(radius, std::min(extra / (2 * kPi * turns_[r]), radii_[r]));
      length = std::max(length, required_horizontal_ / uses_[r]);
    }
    spacing = std::min(kRouteSpacing * 2, 0.5 * scenario_.limits.theta_max * radius);
  } else if (need_ == Need::Blocked) {
    const Points& r = routes_[0];
    for (Eigen::Index i = 1; i < r.rows(); ++i) length += (r.row(i) - r.row(i - 1)).norm();
  } else {
    return given;
  }
  const double needed = std::ceil(length / spacing) + 1.0;
  const int cap = std::max(given, kMaxRouteWaypoints);
  return needed >= cap ? cap : std::max(given, static_cast<int>(needed));
}

Points RouteSeed::resample(const Points& route, int n) {
  Points out(n, 3);
  const Eigen::Index k = route.rows();
  std::vector<double> arc(static_cast<std::size_t>(k), 0.0);
  for (Eigen::Index i = 1; i < k; ++i) arc[i] = arc[i - 1] + (route.row(i) - route.row(i - 1)).norm();
  const double total = arc.back();
  Eigen::Index seg = 0;
  for (int i = 0; i < n; ++i) {
    const double s = total * i / (n - 1);
    while (seg + 2 < k && arc[seg + 1] < s) ++seg;
    const double len = arc[seg + 1] - arc[seg];
    const double t = len > 0 ? std::clamp((s - arc[seg]) / len, 0.0, 1.0) : 0.0;
    out.row(i) = route.row(seg) + t * (route.row(seg + 1) - route.row(seg));
  }
  out.row(0) = route.row(0);
  out.row(n - 1) = route.row(k - 1);
  return out;
}

Matrix RouteSeed::fit(const Problem& problem) const {
  Matrix out(static_cast<Eigen::Index>(routes_.size()), problem.dimension());
  Points waypoints;
  for (std::size_t r = 0; r < routes_.size(); ++r) {
    Eigen::VectorXd xi = fit_route(problem, routes_[r], waypoints);
    if (need_ == Need::Slope) {
      // Bisect the bulge's height (the loop's extra length) until the fitted waypoints are
      // long enough horizontally (the spline smooths the route, and the bounds may clip it).
      const double target = required_horizontal_ / uses_[r];
      const double straight = (scenario_.goal - scenario_.start).head<2>().norm();
      const MapBounds& bd = scenario_.bounds;
      const auto route = [&](double h) {
        return with_altitudes(scenario_,
                              turns_[r] == 0 ? bulge(scenario_, h, sides_[r], 200)
                                             : detail::loop(scenario_, h, sides_[r], turns_[r], radii_[r], 2.0),
                              2.0);
      };
      double lo = 0.0,
             hi = turns_[r] == 0 ? std::max(bd.x_max - bd.x_min, bd.y_max - bd.y_min) : 2.0 * (target - straight);
      for (int it = 0; it < 40; ++it) {
        const double h = 0.5 * (lo + hi);
        fit_route(problem, route(h), waypoints);
        if (horizontal_length(waypoints) < target) lo = h;
        else hi = h;
      }
      xi = fit_route(problem, route(hi), waypoints);
      low_profile(problem, xi);
    }
    out.row(static_cast<Eigen::Index>(r)) = xi.transpose();
  }
  return out;
}

}  // namespace hhpso
