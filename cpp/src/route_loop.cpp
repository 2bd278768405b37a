#include "hhpso/detail/route_loop.hpp"

#include <algorithm>
#include <cmath>

namespace hhpso::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector2d left_normal(const Scenario& s) {
  const Eigen::Vector2d d = s.goal.head<2>() - s.start.head<2>();
  const double len = d.norm();
  return len > 0 ? Eigen::Vector2d(-d.y() / len, d.x() / len) : Eigen::Vector2d(0.0, 1.0);
}

bool inside(const Scenario& s, const Eigen::Vector2d& p, double margin) {
  const MapBounds& b = s.bounds;
  return p.x() >= b.x_min + margin && p.x() <= b.x_max - margin && p.y() >= b.y_min + margin &&
         p.y() <= b.y_max - margin;
}

}  // namespace

std::vector<Eigen::Vector2d> bulge(const Scenario& s, double h, double side, int samples) {
  const Eigen::Vector2d a = s.start.head<2>(), d = s.goal.head<2>() - a;
  const Eigen::Vector2d normal = left_normal(s);
  std::vector<Eigen::Vector2d> out(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / (samples - 1);
    out[static_cast<std::size_t>(i)] = a + t * d + side * h * std::sin(kPi * t) * normal;
  }
  return out;
}

double bulge_length(const Scenario& s, double h, double side) {
  const std::vector<Eigen::Vector2d> p = bulge(s, h, side, 200);
  double total = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) total += (p[k] - p[k - 1]).norm();
  return total;
}

double bulge_room(const Scenario& s, double side, double margin) {
  const MapBounds& b = s.bounds;
  double lo = 0.0, hi = std::max(b.x_max - b.x_min, b.y_max - b.y_min);
  for (int it = 0; it < 40; ++it) {
    const double h = 0.5 * (lo + hi);
    const std::vector<Eigen::Vector2d> p = bulge(s, h, side, 64);
    const bool fits =
        std::all_of(p.begin() + 1, p.end() - 1, [&](const Eigen::Vector2d& q) { return inside(s, q, margin); });
    (fits ? lo : hi) = h;
  }
  return lo;
}

double loop_room(const Scenario& s, double side, double margin) {
  const Eigen::Vector2d mid = 0.5 * (s.start.head<2>() + s.goal.head<2>());
  const Eigen::Vector2d n = side * left_normal(s);
  // The circle's centre is mid + r n; it must keep margin from every edge: per axis,
  // r (1 + |n_i|) <= room on the side n_i points to (or the other, for the circle's far side).
  const MapBounds& b = s.bounds;
  double r = 1e300;
  const double lo[2] = {b.x_min, b.y_min}, hi[2] = {b.x_max, b.y_max};
  for (int i = 0; i < 2; ++i) {
    const double toward = n[i] >= 0 ? hi[i] - margin - mid[i] : mid[i] - lo[i] - margin;
    const double away = n[i] >= 0 ? mid[i] - lo[i] - margin : hi[i] - margin - mid[i];
    // centre + r along the axis on the toward side: r |n_i| + r <= toward; on the away side
    // the circle reaches r − r |n_i| past mid: r (1 − |n_i|) <= away.
    r = std::min(r, toward / (1.0 + std::abs(n[i])));
    if (std::abs(n[i]) < 1.0) r = std::min(r, away / (1.0 - std::abs(n[i])));
  }
  return std::max(r, 0.0);
}

std::vector<Eigen::Vector2d> loop(const Scenario& s, double extra, double side, int turns, double max_radius,
                                  double step) {
  const Eigen::Vector2d a = s.start.head<2>(), b = s.goal.head<2>();
  const Eigen::Vector2d mid = 0.5 * (a + b);
  const Eigen::Vector2d n = side * left_normal(s);
  const double radius = std::min(std::max(extra, 0.0) / (2 * kPi * std::max(turns, 1)), max_radius);
  const Eigen::Vector2d center = mid + radius * n;
  std::vector<Eigen::Vector2d> out;
  const int n_half = std::max(2, static_cast<int>(std::ceil(0.5 * (b - a).norm() / step)));
  for (int i = 0; i < n_half; ++i) out.push_back(a + (mid - a) * (double(i) / n_half));
  // From mid, heading along S→T and turning toward n: mid sits at the angle of −n about the
  // centre, and the heading S→T is reached turning by +side.
  const double a0 = std::atan2(-n.y(), -n.x());
  const double sweep = 2 * kPi * std::max(turns, 1);
  const int n_loop = std::max(8, static_cast<int>(std::ceil(sweep * radius / step)));
  for (int i = 0; i < n_loop; ++i) {
    const double angle = a0 + side * sweep * (double(i) / n_loop);
    out.push_back(center + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
  }
  for (int i = 0; i <= n_half; ++i) out.push_back(mid + (b - mid) * (double(i) / n_half));
  return out;
}

}  // namespace hhpso::detail
