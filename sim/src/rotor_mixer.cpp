#include "hhpso/rotor_mixer.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace hhpso {

RotorMixer::RotorMixer(const VehicleBody& body) : body_(body) {
  Eigen::Matrix4d allocation;  // rotor thrusts -> (thrust, moment x, y, z)
  for (int i = 0; i < 4; ++i) {
    const double angle = M_PI / 4.0 + i * M_PI / 2.0;
    positions_[i] = Vector3(body.arm_length * std::cos(angle), body.arm_length * std::sin(angle), 0.0);
    // Thrust f along z at (x, y, 0) gives the moment (y f, −x f, 0); drag torque s k_m/k_f f.
    allocation.col(i) << 1.0, positions_[i].y(), -positions_[i].x(), spins_[i] * body.k_m / body.k_f;
  }
  inverse_allocation_ = allocation.inverse();
}

namespace {

/// The largest a in [0, 1] with base + a·delta inside [0, f_max] everywhere (0 if base is not).
double largest_fraction(const Eigen::Vector4d& base, const Eigen::Vector4d& delta, double f_max) {
  double a = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (base[i] < 0.0 || base[i] > f_max) return 0.0;
    const double end = base[i] + delta[i];
    if (end < 0.0) a = std::min(a, base[i] / -delta[i]);
    if (end > f_max) a = std::min(a, (f_max - base[i]) / delta[i]);
  }
  return std::max(0.0, a);
}

}  // namespace

std::array<double, 4> RotorMixer::rotor_speeds(double thrust, const Vector3& moment, bool* saturated) const {
  const double f_max = body_.k_f * body_.max_rotor_speed * body_.max_rotor_speed;
  const Eigen::Vector4d collective = inverse_allocation_ * Eigen::Vector4d(thrust, 0, 0, 0);
  const Eigen::Vector4d roll_pitch = inverse_allocation_ * Eigen::Vector4d(0, moment.x(), moment.y(), 0);
  const Eigen::Vector4d yaw = inverse_allocation_ * Eigen::Vector4d(0, 0, 0, moment.z());
  Eigen::Vector4d f = collective + roll_pitch + yaw;
  bool clamped = false;
  if (!((f.array() >= 0.0).all() && (f.array() <= f_max).all())) {
    clamped = true;
    const double keep_roll_pitch = largest_fraction(collective, roll_pitch, f_max);
    const Eigen::Vector4d attitude = collective + keep_roll_pitch * roll_pitch;
    f = attitude + (keep_roll_pitch < 1.0 ? 0.0 : largest_fraction(attitude, yaw, f_max)) * yaw;
  }
  std::array<double, 4> speeds{};
  for (int i = 0; i < 4; ++i) {
    double fi = f[i];
    if (!(fi >= 0.0)) fi = 0.0;  // also NaN: the simulator reports the non-finite control
    if (fi > f_max) fi = f_max;
    speeds[i] = std::sqrt(fi / body_.k_f);
  }
  if (saturated) *saturated = clamped;
  return speeds;
}

}  // namespace hhpso
