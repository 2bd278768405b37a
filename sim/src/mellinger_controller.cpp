#include "hhpso/mellinger_controller.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "hhpso/error.hpp"

namespace hhpso {

namespace {

Vector3 vee(const Eigen::Matrix3d& s) { return Vector3(s(2, 1), s(0, 2), s(1, 0)); }

double clamp(double v, double range) { return std::min(std::max(v, -range), range); }

}  // namespace

MellingerController::MellingerController(const VehicleProfile& vehicle)
    : mass_(vehicle.body.mass),
      inertia_(vehicle.body.inertia[0], vehicle.body.inertia[1], vehicle.body.inertia[2]),
      gains_(vehicle.controller.mellinger) {
  if (!vehicle.has_body)
    throw InvalidInput("vehicle '" + vehicle.name + "' has no body and controller section to simulate");
  if (!vehicle.controller.has_mellinger)
    throw InvalidInput("vehicle '" + vehicle.name + "' has no controller.mellinger gains for the Mellinger controller");
  vehicle.validate();
}

void MellingerController::reset() {
  position_integral_.setZero();
  attitude_integral_.setZero();
  previous_rate_error_.setZero();
  have_previous_ = false;
}

ControlOutput MellingerController::update(const BodyState& state, const TrajectorySample& reference, double dt) {
  const MellingerGains& g = gains_;
  ControlOutput out;
  const Vector3 e_p = reference.position - state.position;  // the firmware's sign: setpoint − state
  const Vector3 e_v = reference.velocity - state.velocity;
  out.position_error = -e_p;

  position_integral_ += e_p * dt;
  position_integral_.x() = clamp(position_integral_.x(), g.i_range_xy);
  position_integral_.y() = clamp(position_integral_.y(), g.i_range_xy);
  position_integral_.z() = clamp(position_integral_.z(), g.i_range_z);

  const Vector3 kp(g.kp_xy, g.kp_xy, g.kp_z), kd(g.kd_xy, g.kd_xy, g.kd_z), ki(g.ki_xy, g.ki_xy, g.ki_z);
  const Vector3 force =
      limit_tilt(mass_ * (reference.acceleration + kGravity * Vector3::UnitZ() + kp.cwiseProduct(e_p) +
                          kd.cwiseProduct(e_v) + ki.cwiseProduct(position_integral_)));

  const Eigen::Matrix3d& r = state.rotation;
  out.thrust = std::max(0.0, force.dot(r.col(2)));
  const Eigen::Matrix3d rd = desired_attitude(force, limited_yaw(reference.yaw, r));
  out.attitude_error = 0.5 * (3.0 - (rd.transpose() * r).trace());

  const Vector3 e_r = vee(rd.transpose() * r - r.transpose() * rd);
  // The firmware's setpoint rates are those of the desired frame; in the body frame they are
  // Rᵀ R_d ω_d (the firmware takes them as they are, the same near the desired attitude).
  const Vector3 omega_d = r.transpose() * rd * desired_rates(rd, mass_, force.norm(), reference);
  const Vector3 e_w = omega_d - state.body_rates;
  Vector3 e_w_rate = Vector3::Zero();
  if (have_previous_ && dt > 0) e_w_rate = (e_w - previous_rate_error_) / dt;
  previous_rate_error_ = e_w;
  have_previous_ = true;

  attitude_integral_ -= e_r * dt;
  attitude_integral_.x() = clamp(attitude_integral_.x(), g.i_range_m_xy);
  attitude_integral_.y() = clamp(attitude_integral_.y(), g.i_range_m_xy);
  attitude_integral_.z() = clamp(attitude_integral_.z(), g.i_range_m_z);

  const Vector3 k_r(g.kR_xy, g.kR_xy, g.kR_z), k_w(g.kw_xy, g.kw_xy, g.kw_z), k_i(g.ki_m_xy, g.ki_m_xy, g.ki_m_z);
  Vector3 per_inertia = -k_r.cwiseProduct(e_r) + k_w.cwiseProduct(e_w) + k_i.cwiseProduct(attitude_integral_);
  per_inertia.x() += g.kd_omega_rp * e_w_rate.x();
  per_inertia.y() += g.kd_omega_rp * e_w_rate.y();
  out.moment = inertia_.cwiseProduct(per_inertia);
  // The firmware zeroes the moment and resets its integrals when it commands no thrust.
  if (!(out.thrust > 0.0)) {
    out.moment.setZero();
    reset();
  }
  return out;
}

}  // namespace hhpso
