// The smooth timing profile of hhpso::Trajectory (hhpso/trajectory.hpp): the time-optimal
// profile averaged over a window, with limit budgets shrunk until the limits hold on a fine
// grid (docs/trajectories-lcm-and-the-crazyflie.md, "Timing profiles").

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/motion_peaks.hpp"
#include "hhpso/trajectory.hpp"

namespace hhpso {

// The second window, a fraction of the first: the jerk ramps over it instead of jumping, so
// that the Crazyflie's polynomials follow it (docs/trajectories-lcm-and-the-crazyflie.md).
constexpr double kSecondWindow = 0.5;

namespace {

// Peaks are held this far below the limits on the check grid, so that a finer grid between
// its samples still finds them within (the peaks move by less than this between samples).
constexpr double kMargin = 2e-3;
// Budgets exceeded are shrunk to (1 − 2·kMargin) / ratio of what they were.
constexpr int kMaxRounds = 40;
// Check grid: samples per timing-grid interval and per smoothing window.
constexpr int kSamplesPerInterval = 4;
constexpr int kSamplesPerWindow = 64;
// At most this many check samples (a trajectory thousands of windows long: a path scaled far
// beyond its vehicle, refused with a message rather than a bad_alloc).
constexpr double kMaxCheckSamples = 2e6;

// The smallest x[j] over the nodes j within `reach` of node k in arc length, for every k
// (a sliding-window minimum, monotone deque).
Eigen::VectorXd erode(const Eigen::VectorXd& x, const Eigen::VectorXd& arc, double reach) {
  const Eigen::Index n = x.size();
  Eigen::VectorXd out(n);
  std::deque<Eigen::Index> window;  // indices, their x increasing
  Eigen::Index next = 0;            // the next node to enter the window
  Eigen::Index first = 0;           // nodes before it have left
  for (Eigen::Index k = 0; k < n; ++k) {
    while (next < n && arc[next] <= arc[k] + reach) {
      while (!window.empty() && x[window.back()] >= x[next]) window.pop_back();
      window.push_back(next++);
    }
    while (arc[first] < arc[k] - reach) ++first;
    while (window.front() < first) window.pop_front();
    out[k] = x[window.front()];
  }
  return out;
}

}  // namespace

Trajectory::Target Trajectory::target(double t) const {
  const int n = static_cast<int>(times_.size()) - 1;
  const double end = times_[n];
  if (t <= 0.0) return {0.0, 0.0, 0.0, 0.0, 0.0};
  if (t >= end) {
    const double after = t - end;
    return {arc_[n], 0.0, 0.0, integral_[n] + arc_[n] * after,
            integral2_[n] + integral_[n] * after + 0.5 * arc_[n] * after * after};
  }
  const auto [k, w, accel, tau] = interval_at(t);
  Target out;
  out.s = arc_[k] + w * tau + 0.5 * accel * tau * tau;
  out.s_dot = std::max(0.0, w + accel * tau);
  out.s_ddot = accel;
  out.integral = integral_[k] + arc_[k] * tau + 0.5 * w * tau * tau + accel * tau * tau * tau / 6.0;
  out.integral2 = integral2_[k] + integral_[k] * tau + 0.5 * arc_[k] * tau * tau + w * tau * tau * tau / 6.0 +
                  accel * tau * tau * tau * tau / 24.0;
  return out;
}

Trajectory::Local Trajectory::locate_smooth(double t) const {
  const int n = static_cast<int>(arc_.size()) - 1;
  t = std::clamp(t, 0.0, duration());
  // The time-optimal profile (at rest before it starts) averaged over [t − T1, t], then over
  // [t − T2, t]: f(t) − f(t − T1) − f(t − T2) + f(t − T1 − T2) of its integrals, / (T1 T2).
  const double t1 = window_, t2 = kSecondWindow * window_, area = t1 * t2;
  const Target a = target(t), b = target(t - t1), c = target(t - t2), d = target(t - t1 - t2);
  Local l;
  l.s = std::clamp((a.integral2 - b.integral2 - c.integral2 + d.integral2) / area, 0.0, arc_[n]);
  l.s_dot = std::max(0.0, (a.integral - b.integral - c.integral + d.integral) / area);
  l.s_ddot = (a.s - b.s - c.s + d.s) / area;
  l.s_dddot = (a.s_dot - b.s_dot - c.s_dot + d.s_dot) / area;
  if (t >= duration()) l.s = arc_[n], l.s_dot = 0.0, l.s_ddot = 0.0, l.s_dddot = 0.0;
  const double* begin = arc_.data();
  int k = static_cast<int>(std::upper_bound(begin, begin + n + 1, l.s) - begin) - 1;
  l.node = std::clamp(k, 0, n - 1);
  l.u = parameter_at_arc(l.node, l.s);
  return l;
}

void Trajectory::time_smooth() {
  const int n = static_cast<int>(arc_.size()) - 1;
  const LimitFactors f = limit_factors();
  const VehicleProfile& v = vehicle_;
  const bool cap = timing_.total_acceleration_cap;
  // Budgets, shrunk where the check finds a limit exceeded: speed, tangential and normal
  // acceleration, yaw rate, the tangential jerk (it sets the window) and the path's own jerk.
  // They start just below the limits, so that the peaks reached on the check grid pass it.
  const double start = 1.0 - 2.0 * kMargin;
  double v_b = start * v.v_max, at_b = start * v.a_max, an_b = start * v.a_max, w_b = start * v.yaw_rate_max,
         jt_b = start * v.j_max, jg_b = start * v.j_max;
  integral_.resize(n + 1);
  integral2_.resize(n + 1);
  for (int round = 0;; ++round) {
    window_ = at_b / jt_b;
    Eigen::VectorXd x(n + 1);
    const double jg_23 = std::cbrt(jg_b) * std::cbrt(jg_b);
    for (int k = 0; k <= n; ++k)
      x[k] = std::min(
          {v_b * v_b, an_b * f.inv_curvature[k], w_b * w_b * f.inv_yaw_per_metre_sq[k], jg_23 * f.inv_path_jerk_23[k]});
    // The average over a window of T holds positions within v·T of each other: the limit at a
    // node must hold that far around it.
    speed_sq_ = erode(x, arc_, v_b * (1.0 + kSecondWindow) * window_);
    // Forward and backward passes, the tangential budget left by the normal acceleration when
    // the total is capped.
    auto tangential = [&](int k, double x_k) {
      if (!cap) return at_b;
      const double normal = x_k / f.inv_curvature[k];  // κ ṡ² (0 on a straight line)
      return std::min(at_b, std::sqrt(std::max(0.0, an_b * an_b - normal * normal)));
    };
    speed_sq_[0] = 0.0;
    speed_sq_[n] = 0.0;
    for (int k = 0; k < n; ++k)
      speed_sq_[k + 1] =
          std::min(speed_sq_[k + 1], speed_sq_[k] + 2.0 * tangential(k, speed_sq_[k]) * (arc_[k + 1] - arc_[k]));
    for (int k = n; k > 0; --k)
      speed_sq_[k - 1] =
          std::min(speed_sq_[k - 1], speed_sq_[k] + 2.0 * tangential(k, speed_sq_[k]) * (arc_[k] - arc_[k - 1]));
    set_times();
    integral_[0] = integral2_[0] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double h = times_[k + 1] - times_[k], w = std::sqrt(speed_sq_[k]);
      const double accel = (speed_sq_[k + 1] - speed_sq_[k]) / (2.0 * (arc_[k + 1] - arc_[k]));
      integral_[k + 1] = integral_[k] + arc_[k] * h + 0.5 * w * h * h + accel * h * h * h / 6.0;
      integral2_[k + 1] =
          integral2_[k] + integral_[k] * h + 0.5 * arc_[k] * h * h + w * h * h * h / 6.0 + accel * h * h * h * h / 24.0;
    }
    duration_ = times_[n] + (1.0 + kSecondWindow) * window_;

    // The check: peaks on a grid finer than both the timing grid and the window.
    const double samples = double(kSamplesPerInterval) * n + std::ceil(kSamplesPerWindow * duration_ / window_) + 1;
    if (!(samples <= kMaxCheckSamples))
      throw InvalidInput("the smooth profile: checking " + detail::num(duration_) + " s of flight with a " +
                         detail::num(window_) + " s window takes more than " + detail::num(kMaxCheckSamples) +
                         " samples (a smaller scale, or the time-optimal profile?)");
    const auto m = static_cast<Eigen::Index>(samples);
    const TrajectorySamples s = sample(Eigen::VectorXd::LinSpaced(m, 0.0, duration_));
    const MotionPeaks p = motion_peaks(s.velocity, s.acceleration, s.jerk, s.yaw_rate);
    const double keep = 1.0 - kMargin;
    const double r_v = p.speed / v.v_max, r_at = p.tangential_acceleration / v.a_max,
                 r_an = p.normal_acceleration / v.a_max, r_a = cap ? p.acceleration / v.a_max : 0.0,
                 r_j = p.jerk / v.j_max, r_w = p.yaw_rate / v.yaw_rate_max;
    if (std::max({r_v, r_at, r_an, r_a, r_j, r_w}) <= keep) return;
    if (round + 1 >= kMaxRounds)
      throw InvalidInput("the smooth profile did not meet the vehicle's limits in " + std::to_string(kMaxRounds) +
                         " rounds (worst peak / limit " + detail::num(std::max({r_v, r_at, r_an, r_a, r_j, r_w})) +
                         "); the time-optimal profile times this path");
    auto shrink = [&](double& budget, double ratio) {
      if (ratio > keep) budget *= (1.0 - 2.0 * kMargin) / ratio;
    };
    shrink(v_b, r_v);
    shrink(at_b, std::max(r_at, r_a));
    shrink(an_b, std::max(r_an, r_a));
    shrink(w_b, r_w);
    shrink(jt_b, r_j);
    shrink(jg_b, r_j);
  }
}

}  // namespace hhpso
