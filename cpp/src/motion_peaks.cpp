#include "hhpso/motion_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

// Below this speed (m/s) a sample is at rest: its direction of travel is a neighbour's.
constexpr double kRestSpeed = 1e-9;

}  // namespace

MotionComponents motion_components(const Points& velocity, const Points& acceleration) {
  const Eigen::Index n = velocity.rows();
  if (acceleration.rows() != n)
    throw InvalidInput("velocity and acceleration must have as many rows, got " + std::to_string(n) + " and " +
                       std::to_string(acceleration.rows()));
  MotionComponents out;
  out.speed = velocity.rowwise().norm();
  out.tangential.setZero(n);
  out.normal.setZero(n);
  std::vector<Eigen::Index> moving;
  for (Eigen::Index i = 0; i < n; ++i)
    if (out.speed[i] > kRestSpeed) moving.push_back(i);
  if (moving.empty()) {
    out.normal = acceleration.rowwise().norm();
    return out;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    // The nearest moving sample (the later one on a tie).
    const auto it = std::lower_bound(moving.begin(), moving.end(), i);
    Eigen::Index j;
    if (it == moving.end()) j = moving.back();
    else if (it == moving.begin() || *it == i) j = *it;
    else j = (i - *(it - 1) < *it - i) ? *(it - 1) : *it;
    const Vector3 direction = velocity.row(j).transpose() / out.speed[j];
    const Vector3 a = acceleration.row(i).transpose();
    out.tangential[i] = a.dot(direction);
    out.normal[i] = (a - out.tangential[i] * direction).norm();
  }
  return out;
}

MotionPeaks motion_peaks(const Points& velocity, const Points& acceleration, const Points& jerk,
                         const Eigen::VectorXd& yaw_rate) {
  const Eigen::Index n = velocity.rows();
  if ((jerk.rows() != 0 && jerk.rows() != n) || (yaw_rate.size() != 0 && yaw_rate.size() != n))
    throw InvalidInput("jerk and yaw_rate must have as many rows as velocity (or none), got " +
                       std::to_string(jerk.rows()) + " and " + std::to_string(yaw_rate.size()) + " for " +
                       std::to_string(n));
  const MotionComponents c = motion_components(velocity, acceleration);
  MotionPeaks p;
  if (n == 0) return p;
  p.speed = c.speed.maxCoeff();
  p.tangential_acceleration = c.tangential.cwiseAbs().maxCoeff();
  p.normal_acceleration = c.normal.maxCoeff();
  p.acceleration = acceleration.rowwise().norm().maxCoeff();
  if (jerk.rows()) p.jerk = jerk.rowwise().norm().maxCoeff();
  if (yaw_rate.size()) p.yaw_rate = yaw_rate.cwiseAbs().maxCoeff();
  return p;
}

double MotionPeaks::worst_ratio(const VehicleProfile& v, bool total_acceleration_cap) const {
  double r = std::max(
      {speed / v.v_max, tangential_acceleration / v.a_max, normal_acceleration / v.a_max, yaw_rate / v.yaw_rate_max});
  if (total_acceleration_cap) r = std::max(r, acceleration / v.a_max);
  if (v.has_j_max()) r = std::max(r, jerk / v.j_max);
  return r;
}

double MotionPeaks::time_stretch(const VehicleProfile& v, bool total_acceleration_cap) const {
  const double a = total_acceleration_cap ? acceleration : std::max(tangential_acceleration, normal_acceleration);
  double lambda = std::max({1.0, speed / v.v_max, std::sqrt(a / v.a_max), yaw_rate / v.yaw_rate_max});
  if (v.has_j_max()) lambda = std::max(lambda, std::cbrt(jerk / v.j_max));
  return lambda;
}

}  // namespace hhpso
