#include "hhpso/se3_controller.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "hhpso/error.hpp"

namespace hhpso {

namespace {

Vector3 vee(const Eigen::Matrix3d& s) { return Vector3(s(2, 1), s(0, 2), s(1, 0)); }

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
  const Vector3 force =
      limit_tilt(mass_ * (-gains_.k_x * e_x - gains_.k_v * e_v + kGravity * Vector3::UnitZ() + reference.acceleration) +
                 drag_ * reference.velocity);
  out.position_error = e_x;

  const Eigen::Matrix3d& r = state.rotation;
  const Eigen::Matrix3d rd = desired_attitude(force, limited_yaw(reference.yaw, r));
  out.thrust = std::max(0.0, force.dot(r.col(2)));
  const Vector3 omega_d = desired_rates(rd, mass_, force.norm(), reference);
  const Vector3 e_r = 0.5 * vee(rd.transpose() * r - r.transpose() * rd);
  const Vector3 e_omega = state.body_rates - r.transpose() * rd * omega_d;
  out.attitude_error = 0.5 * (3.0 - (rd.transpose() * r).trace());
  const Vector3 j_omega = inertia_.cwiseProduct(state.body_rates);
  out.moment = inertia_.cwiseProduct(-gains_.k_R * e_r - gains_.k_omega * e_omega) + state.body_rates.cross(j_omega);
  return out;
}

}  // namespace hhpso
