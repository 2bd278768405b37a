#include "hhpso/se3_controller.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "hhpso/error.hpp"

namespace hhpso {

namespace {

Vector3 vee(const Eigen::Matrix3d& s) { return Vector3(s(2, 1), s(0, 2), s(1, 0)); }

/// The largest heading error the attitude loop is given (rad). A new trajectory flown on
/// from the current state (a replanned leg) may start at a heading far from the vehicle's;
/// the full error would ask for a yaw moment the rotors cannot give beside thrust and a
/// geometric error near its singular 180°. Limited, the vehicle turns towards the heading
/// at the loop's pace; in tracking the error stays well inside it and nothing changes.
constexpr double kMaxHeadingError = 0.5;

/// The largest tilt the position loop may ask for (rad, 45°). The trajectories ask for at
/// most 30° (a_max = g tan 30° in the profiles), so tracking never meets it; a large error
/// (a trajectory taken on at speed in another direction) would otherwise tilt the vehicle
/// past the point where the thrust holds it up.
constexpr double kMaxTilt = M_PI / 4.0;

}  // namespace

Se3Controller::Se3Controller(const VehicleProfile& vehicle)
    : mass_(vehicle.body.mass),
      inertia_(vehicle.body.inertia[0], vehicle.body.inertia[1], vehicle.body.inertia[2]),
      drag_(vehicle.body.drag_coefficient),
      gains_(vehicle.controller) {
  if (!vehicle.has_body)
    throw InvalidInput("vehicle '" + vehicle.name + "' has no body and controller section to simulate");
  vehicle.validate();
}

ControlOutput Se3Controller::update(const BodyState& state, const TrajectorySample& reference) const {
  ControlOutput out;
  const Vector3 e_x = state.position - reference.position;
  const Vector3 e_v = state.velocity - reference.velocity;
  // The air drag of the reference velocity is fed forward (in still air: the wind is unknown
  // to the controller).
  Vector3 force = mass_ * (-gains_.k_x * e_x - gains_.k_v * e_v + kGravity * Vector3::UnitZ() +
                           reference.acceleration) +
                  drag_ * reference.velocity;
  const double horizontal = std::hypot(force.x(), force.y());
  const double horizontal_max = std::max(force.z(), 0.0) * std::tan(kMaxTilt);
  if (horizontal > horizontal_max && horizontal > 0.0) {
    force.x() *= horizontal_max / horizontal;
    force.y() *= horizontal_max / horizontal;
  }
  out.position_error = e_x;

  // Desired attitude: b3 along the force, b1 as close to the heading as b3 allows.
  const double force_norm = force.norm();
  const Vector3 b3 = force_norm > 1e-9 ? Vector3(force / force_norm) : Vector3(Vector3::UnitZ());
  const Eigen::Matrix3d& r = state.rotation;
  const double yaw_now = std::atan2(r(1, 0), r(0, 0));
  const double yaw_error = std::remainder(reference.yaw - yaw_now, 2.0 * M_PI);
  const double yaw = std::abs(yaw_error) <= kMaxHeadingError
                         ? reference.yaw
                         : yaw_now + std::copysign(kMaxHeadingError, yaw_error);
  const Vector3 heading(std::cos(yaw), std::sin(yaw), 0.0);
  Vector3 b2 = b3.cross(heading);
  if (b2.norm() < 1e-6) b2 = b3.cross(Vector3::UnitX());  // heading along the force: any b1
  b2.normalize();
  const Vector3 b1 = b2.cross(b3);
  Eigen::Matrix3d rd;
  rd << b1, b2, b3;

  out.thrust = std::max(0.0, force.dot(r.col(2)));

  // Desired body rates from the jerk: the rate at which b3 must turn.
  Vector3 omega_d = Vector3::Zero();
  if (force_norm > 1e-9) {
    const Vector3 h = (mass_ / force_norm) * (reference.jerk - b3.dot(reference.jerk) * b3);
    omega_d = Vector3(-h.dot(b2), h.dot(b1), reference.yaw_rate * b3.z());
  }
  const Vector3 e_r = 0.5 * vee(rd.transpose() * r - r.transpose() * rd);
  const Vector3 e_omega = state.body_rates - r.transpose() * rd * omega_d;
  out.attitude_error = 0.5 * (3.0 - (rd.transpose() * r).trace());
  const Vector3 j_omega = inertia_.cwiseProduct(state.body_rates);
  out.moment = inertia_.cwiseProduct(-gains_.k_R * e_r - gains_.k_omega * e_omega) +
               state.body_rates.cross(j_omega);
  return out;
}

}  // namespace hhpso
