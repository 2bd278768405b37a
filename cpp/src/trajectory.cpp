#include "hhpso/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {
namespace {

// Five-point Gauss–Legendre nodes and weights on [−1, 1]: arc length per grid interval is
// exact to ~1e-12 for these smooth pieces.
constexpr double kGaussX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
constexpr double kGaussW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};
// A horizontal tangent shorter than this fraction of the tangent has no heading: yaw is held.
constexpr double kVerticalFraction = 1e-6;

struct Derivs {
  Vector3 r0, r1, r2, r3;
};

Derivs derivs(const BSpline& spline, const Points& control, double u, int order) {
  double out[12] = {};
  spline.derivatives(control.data(), u, order, out);
  Derivs d;
  d.r0 = Vector3(out[0], out[1], out[2]);
  d.r1 = Vector3(out[3], out[4], out[5]);
  d.r2 = Vector3(out[6], out[7], out[8]);
  d.r3 = order >= 3 ? Vector3(out[9], out[10], out[11]) : Vector3::Zero();
  return d;
}

using detail::num;

}  // namespace

TimingProfile TrajectoryTiming::parse_profile(const std::string& name) {
  if (name == "time-optimal") return TimingProfile::kTimeOptimal;
  if (name == "smooth") return TimingProfile::kSmooth;
  throw InvalidInput("profile must be time-optimal or smooth, got '" + name + "'");
}

std::string TrajectoryTiming::profile_name(TimingProfile profile) {
  return profile == TimingProfile::kSmooth ? "smooth" : "time-optimal";
}

const std::vector<std::string>& TrajectoryTiming::profile_names() {
  static const std::vector<std::string> names{"time-optimal", "smooth"};
  return names;
}

Trajectory::Trajectory(const Points& control_points, const VehicleProfile& vehicle)
    : Trajectory(control_points, vehicle, vehicle.scale) {}

Trajectory::Trajectory(const Points& control_points, const VehicleProfile& vehicle, double scale, int grid_intervals,
                       double initial_speed, const TrajectoryTiming& timing)
    : vehicle_(vehicle),
      scale_(scale),
      timing_(timing),
      control_(control_points * scale),
      spline_(std::max<int>(static_cast<int>(control_points.rows()), BSpline::kDegree + 1), 2) {
  vehicle_.validate();
  if (!(scale > 0) || !std::isfinite(scale)) throw InvalidInput("scale must be > 0 and finite, got " + num(scale));
  if (control_points.rows() < BSpline::kDegree + 1)
    throw InvalidInput("control_points must hold at least 4 points, got " + std::to_string(control_points.rows()));
  if (!control_points.allFinite()) throw InvalidInput("control_points must be finite");
  if (grid_intervals < 16 || grid_intervals > Limits::kMaxTrajectoryGridIntervals)
    throw InvalidInput("grid_intervals must be in [16, " + std::to_string(Limits::kMaxTrajectoryGridIntervals) +
                       "], got " + std::to_string(grid_intervals));
  if (!(initial_speed >= 0) || !std::isfinite(initial_speed))
    throw InvalidInput("initial_speed must be >= 0 and finite (m/s), got " + num(initial_speed));
  const bool smooth = timing.profile == TimingProfile::kSmooth;
  if (smooth && !vehicle_.has_j_max())
    throw InvalidInput("vehicle '" + vehicle_.name + "': the smooth profile needs limits.j_max (m/s^3) in the profile");
  if (smooth && initial_speed != 0)
    throw InvalidInput("the smooth profile starts from hover: initial_speed must be 0, got " + num(initial_speed) +
                       " (the time-optimal profile takes a leg on in flight)");
  if (timing.total_acceleration_cap && !smooth)
    throw InvalidInput("the total acceleration cap needs the smooth profile");

  tangent_ = spline_.tangent_control(control_);
  const int n = grid_intervals;
  const double du = 1.0 / n;
  params_.resize(n + 1);
  node_rate_.resize(n + 1);
  arc_.resize(n + 1);
  speed_sq_.resize(n + 1);
  times_.resize(n + 1);
  node_yaw_.resize(n + 1);

  const double size = (control_.colwise().maxCoeff() - control_.colwise().minCoeff()).norm();
  const double v_max = vehicle_.v_max, a_max = vehicle_.a_max, w_max = vehicle_.yaw_rate_max;
  // The largest ṡ² the limits allow at parameter u.
  auto limit = [&](double u) {
    const Derivs d = derivs(spline_, control_, u, 2);
    const double g = d.r1.norm();
    double x = v_max * v_max;
    const double curvature = d.r1.cross(d.r2).norm() / (g * g * g);
    if (curvature > 0) x = std::min(x, a_max / curvature);
    const double h2 = d.r1.x() * d.r1.x() + d.r1.y() * d.r1.y();
    if (h2 > kVerticalFraction * kVerticalFraction * g * g) {
      const double yaw_per_metre = std::abs(d.r1.x() * d.r2.y() - d.r1.y() * d.r2.x()) / (h2 * g);
      if (yaw_per_metre > 0) x = std::min(x, (w_max / yaw_per_metre) * (w_max / yaw_per_metre));
    }
    return x;
  };

  // Nodes: parameter, arc length (Gauss–Legendre per interval), heading, limit.
  double previous_yaw = std::numeric_limits<double>::quiet_NaN();
  arc_[0] = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double u = k * du;
    params_[k] = u;
    const Derivs d = derivs(spline_, control_, u, 1);
    const double g = d.r1.norm();
    node_rate_[k] = g;
    if (!(g > 1e-9 * std::max(size, 1e-300)))
      throw InvalidInput("control_points: the curve stops at parameter u = " + num(u) +
                         " (repeated control points?); it cannot be flown along its direction");
    if (k > 0) arc_[k] = arc_[k - 1] + arc_length(k - 1, u);
    const double h = std::hypot(d.r1.x(), d.r1.y());
    node_yaw_[k] = h > kVerticalFraction * g ? std::atan2(d.r1.y(), d.r1.x()) : previous_yaw;
    previous_yaw = node_yaw_[k];
    // The limit at the node and around it (the profile is linear in s between nodes, the
    // limit curve is not): the smallest of five probes over the node's half-intervals.
    double x = std::numeric_limits<double>::infinity();
    for (double offset : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
      const double probe = u + offset * du;
      if (probe >= 0.0 && probe <= 1.0) x = std::min(x, limit(probe));
    }
    speed_sq_[k] = x;
  }
  // A heading undefined at the start (a vertical take-off) takes the first defined one.
  double first_yaw = 0.0;
  for (int k = 0; k <= n; ++k)
    if (!std::isnan(node_yaw_[k])) {
      first_yaw = node_yaw_[k];
      break;
    }
  for (int k = 0; k <= n && std::isnan(node_yaw_[k]); ++k) node_yaw_[k] = first_yaw;

  if (smooth) {
    time_smooth();
    return;
  }
  // Forward pass (accelerate at a_max from the initial speed, at most the limit there),
  // backward pass (brake at a_max to rest; it lowers an initial speed too high to stop in time).
  speed_sq_[0] = std::min(speed_sq_[0], initial_speed * initial_speed);
  speed_sq_[n] = 0.0;
  for (int k = 0; k < n; ++k)
    speed_sq_[k + 1] = std::min(speed_sq_[k + 1], speed_sq_[k] + 2.0 * a_max * (arc_[k + 1] - arc_[k]));
  for (int k = n; k > 0; --k)
    speed_sq_[k - 1] = std::min(speed_sq_[k - 1], speed_sq_[k] + 2.0 * a_max * (arc_[k] - arc_[k - 1]));

  set_times();
  duration_ = times_[n];
}

void Trajectory::set_times() {
  const int n = static_cast<int>(times_.size()) - 1;
  times_[0] = 0.0;
  for (int k = 0; k < n; ++k) {
    const double denom = std::sqrt(speed_sq_[k]) + std::sqrt(speed_sq_[k + 1]);
    if (!(denom > 0))
      throw InvalidInput("control_points: the vehicle's limits stop it at parameter u = " + num(params_[k]));
    times_[k + 1] = times_[k] + 2.0 * (arc_[k + 1] - arc_[k]) / denom;
  }
}

Trajectory::LimitFactors Trajectory::limit_factors() const {
  const Eigen::Index n = params_.size() - 1;
  const double du = 1.0 / static_cast<double>(n), inf = std::numeric_limits<double>::infinity();
  LimitFactors f;
  f.inv_curvature.setConstant(n + 1, inf);
  f.inv_yaw_per_metre_sq.setConstant(n + 1, inf);
  f.inv_path_jerk_23.setConstant(n + 1, inf);
  for (Eigen::Index k = 0; k <= n; ++k)
    for (double offset : {-0.5, -0.25, 0.0, 0.25, 0.5}) {  // the probes of the time-optimal limit curve
      const double u = params_[k] + offset * du;
      if (u < 0.0 || u > 1.0) continue;
      const Derivs d = derivs(spline_, control_, u, 3);
      const double g = d.r1.norm();
      const double curvature = d.r1.cross(d.r2).norm() / (g * g * g);
      if (curvature > 0) f.inv_curvature[k] = std::min(f.inv_curvature[k], 1.0 / curvature);
      const double h2 = d.r1.x() * d.r1.x() + d.r1.y() * d.r1.y();
      if (h2 > kVerticalFraction * kVerticalFraction * g * g) {
        const double yaw_per_metre = std::abs(d.r1.x() * d.r2.y() - d.r1.y() * d.r2.x()) / (h2 * g);
        if (yaw_per_metre > 0)
          f.inv_yaw_per_metre_sq[k] = std::min(f.inv_yaw_per_metre_sq[k], 1.0 / (yaw_per_metre * yaw_per_metre));
      }
      // d³r/ds³: the jerk of flying the path at unit speed (the chain rule of sample() with
      // ṡ = 1, s̈ = s⃛ = 0).
      const double g1 = d.r1.dot(d.r2) / g;
      const double g2 = (d.r2.squaredNorm() + d.r1.dot(d.r3) - g1 * g1) / g;
      const double u1 = 1.0 / g, u2 = -g1 * u1 * u1 / g, u3 = (-g2 * u1 * u1 * u1 - 3.0 * g1 * u1 * u2) / g;
      const double path_jerk = (d.r3 * u1 * u1 * u1 + 3.0 * d.r2 * u1 * u2 + d.r1 * u3).norm();
      if (path_jerk > 0) f.inv_path_jerk_23[k] = std::min(f.inv_path_jerk_23[k], std::pow(path_jerk, -2.0 / 3.0));
    }
  return f;
}

double Trajectory::arc_length(int node, double u) const {
  const double a = params_[node], half = 0.5 * (u - a), mid = a + half;
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) sum += kGaussW[i] * rate(mid + half * kGaussX[i]);
  return sum * half;
}

double Trajectory::rate(double u) const {
  double r1[3];
  spline_.tangent(tangent_.data(), u, r1);
  return std::sqrt(r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]);
}

Trajectory::Interval Trajectory::interval_at(double t) const {
  const int n = static_cast<int>(times_.size()) - 1;
  const double* begin = times_.data();
  int k = static_cast<int>(std::upper_bound(begin, begin + n + 1, t) - begin) - 1;
  k = std::clamp(k, 0, n - 1);
  const double ds = arc_[k + 1] - arc_[k];
  return {k, std::sqrt(speed_sq_[k]), (speed_sq_[k + 1] - speed_sq_[k]) / (2.0 * ds), t - times_[k]};
}

Trajectory::Local Trajectory::locate(double t) const {
  if (timing_.profile == TimingProfile::kSmooth) return locate_smooth(t);
  const int n = static_cast<int>(times_.size()) - 1;
  t = std::clamp(t, 0.0, duration());
  const auto [k, w, accel, tau] = interval_at(t);
  Local l;
  l.node = k;
  l.s_ddot = accel;
  l.s_dddot = 0.0;
  l.s_dot = std::max(0.0, w + accel * tau);
  l.s = std::clamp(arc_[k] + w * tau + 0.5 * accel * tau * tau, arc_[k], arc_[k + 1]);
  if (t >= duration()) l.s = arc_[n], l.s_dot = 0.0;
  l.u = parameter_at_arc(k, l.s);
  return l;
}

double Trajectory::parameter_at_arc(int k, double s) const {
  // u from s: Newton on s(u) = target inside the interval, started from the root of s(u)
  // with |r'(u)| linear between the nodes (s − s_k = g_k δ + (g_{k+1} − g_k) δ² / 2h, a
  // start within ~1e-8 of the root). Newton converges quadratically (the next error is
  // about |g'/2g| ≈ 10 times the square of the step), so after a step below 1e-10 the
  // remaining error is below the rounding of u: the loop stops there instead of taking a
  // last step that changes nothing (the simulator samples the reference every step, and
  // each iteration costs six spline evaluations).
  const double u0 = params_[k], u1 = params_[k + 1], h = u1 - u0;
  const double x = std::max(0.0, s - arc_[k]);
  const double g0 = node_rate_[k], c = (node_rate_[k + 1] - g0) / (2.0 * h);
  const double root = std::sqrt(std::max(0.0, g0 * g0 + 4.0 * c * x));
  double u = std::clamp(u0 + 2.0 * x / (g0 + root), u0, u1);
  for (int iter = 0; iter < 6; ++iter) {
    const double f = arc_[k] + arc_length(k, u) - s;
    const double g = rate(u);
    const double next = std::clamp(u - f / g, u0, u1);
    const bool done = std::abs(next - u) < 1e-10;
    u = next;
    if (done) break;
  }
  return u;
}

double Trajectory::parameter(double t) const { return locate(t).u; }

TrajectorySample Trajectory::sample(double t) const {
  const Local l = locate(t);
  const Derivs d = derivs(spline_, control_, l.u, 3);
  const double g = d.r1.norm();
  const double g1 = d.r1.dot(d.r2) / g;
  const double g2 = (d.r2.squaredNorm() + d.r1.dot(d.r3) - g1 * g1) / g;
  // Chain rule from arc length s(t) to the parameter u(t) (time-optimal: s⃛ = 0 inside a grid
  // interval).
  const double u1 = l.s_dot / g;
  const double u2 = (l.s_ddot - g1 * u1 * u1) / g;
  const double u3 = timing_.profile == TimingProfile::kSmooth ? (l.s_dddot - g2 * u1 * u1 * u1 - 3.0 * g1 * u1 * u2) / g
                                                              : (-g2 * u1 * u1 * u1 - 3.0 * g1 * u1 * u2) / g;
  TrajectorySample out;
  out.t = std::clamp(t, 0.0, duration());
  out.position = d.r0;  // the same sum as an order-0 evaluation, to the bit
  out.velocity = d.r1 * u1;
  out.acceleration = d.r2 * u1 * u1 + d.r1 * u2;
  out.jerk = d.r3 * u1 * u1 * u1 + 3.0 * d.r2 * u1 * u2 + d.r1 * u3;
  const double h2 = d.r1.x() * d.r1.x() + d.r1.y() * d.r1.y();
  if (h2 > kVerticalFraction * kVerticalFraction * g * g) {
    out.yaw = std::atan2(d.r1.y(), d.r1.x());
    out.yaw_rate = (d.r1.x() * d.r2.y() - d.r1.y() * d.r2.x()) / h2 * u1;
  } else {
    out.yaw = node_yaw_[l.node];
    out.yaw_rate = 0.0;
  }
  return out;
}

TrajectorySamples Trajectory::sample(const Eigen::VectorXd& times) const {
  const Eigen::Index n = times.size();
  TrajectorySamples out(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(times[i])) throw InvalidInput("times[" + std::to_string(i) + "] must be finite");
    out.set(i, sample(times[i]));
  }
  return out;
}

TrajectorySamples::TrajectorySamples(Eigen::Index n)
    : t(n), position(n, 3), velocity(n, 3), acceleration(n, 3), jerk(n, 3), yaw(n), yaw_rate(n) {}

void TrajectorySamples::set(Eigen::Index k, const TrajectorySample& s) {
  t[k] = s.t;
  position.row(k) = s.position.transpose();
  velocity.row(k) = s.velocity.transpose();
  acceleration.row(k) = s.acceleration.transpose();
  jerk.row(k) = s.jerk.transpose();
  yaw[k] = s.yaw;
  yaw_rate[k] = s.yaw_rate;
}

TrajectorySamples Trajectory::sample_at_rate(double rate_hz) const {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw InvalidInput("rate must be > 0 Hz, got " + num(rate_hz));
  const double steps = duration() * rate_hz;
  if (steps > Limits::kMaxTrajectorySamples)
    throw InvalidInput("rate " + num(rate_hz) + " Hz gives more than " + num(Limits::kMaxTrajectorySamples) +
                       " samples");
  // t_i = i / rate while t_i < duration (1e-9 s short of it counts as the end), then the end.
  const Eigen::Index inner = static_cast<Eigen::Index>(std::ceil(steps - 1e-9 * rate_hz));
  Eigen::VectorXd times(inner + 1);
  for (Eigen::Index i = 0; i < inner; ++i) times[i] = static_cast<double>(i) / rate_hz;
  times[inner] = duration();
  return sample(times);
}

}  // namespace hhpso
