#include "hhpso/heuristic_init.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"

namespace hhpso {

HeuristicInitializer::HeuristicInitializer(const Problem& problem, const HeuristicInitOptions& options)
    : problem_(&problem), options_(options) {
  const Scenario& s = problem.scenario();
  origin_ = s.start.head<2>();
  const Eigen::Vector2d d = s.goal.head<2>() - origin_;
  length_ = d.norm();
  u_ = length_ > 1e-12 ? Eigen::Vector2d(d / length_) : Eigen::Vector2d(1.0, 0.0);
  n_ = Eigen::Vector2d(-u_.y(), u_.x());
  heading_ = std::atan2(u_.y(), u_.x());
  const int k = problem.decision_points();
  delta_l_ = length_ / (k + 1);

  // Eq. 24–25: the threats' extents across the S–T line, the line itself, and the margin.
  double lo = 0.0, hi = 0.0;
  auto extend = [&](const Eigen::Vector2d& c, double r) {
    const double y = n_.dot(c - origin_);
    lo = std::min(lo, y - r);
    hi = std::max(hi, y + r);
  };
  for (const Radar& r : s.radars) extend(r.position.head<2>(), r.range);
  for (const Missile& m : s.missiles) extend(m.position.head<2>(), m.range);
  for (const NoFlyZone& z : s.no_fly_zones) extend(z.center(), z.circumradius());
  y_min_ = lo - options_.mission_margin;
  y_max_ = hi + options_.mission_margin;
}

Eigen::Vector2d HeuristicInitializer::to_rotated(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d q = p - origin_;
  return {u_.dot(q), n_.dot(q)};
}

Eigen::Vector2d HeuristicInitializer::from_rotated(const Eigen::Vector2d& q) const {
  return origin_ + q.x() * u_ + q.y() * n_;
}

void HeuristicInitializer::lateral_range(double xr, double& lo, double& hi) const {
  lo = y_min_;
  hi = y_max_;
  const Eigen::VectorXd& lower = problem_->lower();
  const Eigen::VectorXd& upper = problem_->upper();
  for (int a = 0; a < 2; ++a) {
    const double c = origin_[a] + xr * u_[a];
    const double na = n_[a];
    if (std::abs(na) < 1e-12) continue;
    const double y1 = (lower[a] - c) / na, y2 = (upper[a] - c) / na;
    lo = std::max(lo, std::min(y1, y2));
    hi = std::min(hi, std::max(y1, y2));
  }
  if (lo > hi) lo = hi = 0.5 * (lo + hi);
}

void HeuristicInitializer::sample(std::mt19937_64& rng, double* xi) const {
  const int k = problem_->decision_points();
  const Scenario& s = problem_->scenario();
  const Terrain& terrain = s.terrain;
  const double dl = delta_l_;
  const double spread = std::max(dl, 1e-6);

  // x^R_j ~ N(jΔl, Δl/3) truncated to the open interval between the expected positions of
  // its neighbours (a 3σ interval: redrawn about once in 370), then sorted.
  for (int j = 1; j <= k; ++j) {
    double x = j * dl;
    for (int attempt = 0; attempt < 32; ++attempt) {
      const double t = j * dl + spread / 3.0 * standard_normal(rng);
      if (t > (j - 1) * dl && t < (j + 1) * dl) {
        x = t;
        break;
      }
    }
    xi[3 * (j - 1)] = x;
  }
  for (int j = 1; j < k; ++j) {  // insertion sort on the stride-3 entries
    const double x = xi[3 * j];
    int i = j - 1;
    while (i >= 0 && xi[3 * i] > x) {
      xi[3 * (i + 1)] = xi[3 * i];
      --i;
    }
    xi[3 * (i + 1)] = x;
  }
  for (int j = 1; j < k; ++j)  // strictly increasing even after clamping ties
    if (!(xi[3 * j] > xi[3 * (j - 1)])) xi[3 * j] = std::min(xi[3 * (j - 1)] + 1e-6 * spread, length_);

  const double dD = options_.lateral_spread * spread;
  const double dh = options_.vertical_spread * spread;
  const Eigen::VectorXd& lower = problem_->lower();
  const Eigen::VectorXd& upper = problem_->upper();
  double xm2 = 0.0, ym2 = 0.0, xm1 = 0.0, ym1 = 0.0;  // p_{j−2}, p_{j−1} in O_R (p_0 = S)
  double z_prev = s.start.z();
  double h_prev = terrain.height(s.start.x(), s.start.y());
  for (int j = 1; j <= k; ++j) {
    const double xr = xi[3 * (j - 1)];
    // Eq. 26: extrapolate the direction of the two previous points.
    double yp = 0.0;
    if (j >= 2) {
      const double dx = xm1 - xm2;
      const double slope = std::abs(dx) > 1e-9 ? (ym1 - ym2) / dx : 0.0;
      yp = slope * (xr - xm1) + ym1;
    }
    double lo, hi;
    lateral_range(xr, lo, hi);
    double yr;
    if (options_.lateral_band == LateralBand::Clamp) {
      yr = yp + dD * uniform(rng, -1.0, 1.0);
      yr = std::min(std::max(yr, lo), hi);
    } else {
      // Uniform on the window ∩ band: no point mass on the band's edges.
      double a = std::max(yp - dD, lo), b = std::min(yp + dD, hi);
      if (a > b) {  // the window misses the band: centre it on the nearest edge
        const double edge = yp > hi ? hi : lo;
        a = std::max(edge - dD, lo);
        b = std::min(edge + dD, hi);
      }
      yr = uniform(rng, a, b);
    }
    Eigen::Vector2d p = from_rotated({xr, yr});
    p.x() = std::min(std::max(p.x(), lower[3 * (j - 1)]), upper[3 * (j - 1)]);
    p.y() = std::min(std::max(p.y(), lower[3 * (j - 1) + 1]), upper[3 * (j - 1) + 1]);
    // Eq. 27: follow the terrain's ups and downs from the previous point.
    const double h = terrain.height(p.x(), p.y());
    double z = z_prev + (h - h_prev) + dh * standard_normal(rng);
    double zlo = lower[3 * (j - 1) + 2];
    const double zhi = upper[3 * (j - 1) + 2];
    if (options_.clearance_floor) zlo = std::max(zlo, h + s.limits.terrain_clearance());
    if (zlo > zhi) zlo = zhi;
    z = std::min(std::max(z, zlo), zhi);

    xi[3 * (j - 1)] = p.x();
    xi[3 * (j - 1) + 1] = p.y();
    xi[3 * (j - 1) + 2] = z;
    xm2 = xm1;
    ym2 = ym1;
    xm1 = xr;
    ym1 = yr;
    z_prev = z;
    h_prev = h;
  }
}

void sample_uniform(const Problem& problem, std::mt19937_64& rng, double* xi) {
  const Eigen::VectorXd& lower = problem.lower();
  const Eigen::VectorXd& upper = problem.upper();
  for (int d = 0; d < problem.dimension(); ++d) xi[d] = uniform(rng, lower[d], upper[d]);
}

}  // namespace hhpso
