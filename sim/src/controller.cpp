#include "hhpso/controller.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/mellinger_controller.hpp"
#include "hhpso/se3_controller.hpp"

namespace hhpso {

std::unique_ptr<Controller> Controller::make(const VehicleProfile& vehicle, const std::string& type) {
  const std::string chosen = type.empty() ? vehicle.controller.type : type;
  if (chosen == "se3") return std::make_unique<Se3Controller>(vehicle);
  if (chosen == "mellinger") return std::make_unique<MellingerController>(vehicle);
  throw InvalidInput("controller must be se3 or mellinger, got '" + detail::printable(chosen) + "'");
}

Vector3 Controller::limit_tilt(Vector3 force) {
  const double horizontal = std::hypot(force.x(), force.y());
  const double horizontal_max = std::max(force.z(), 0.0) * std::tan(kMaxTilt);
  if (horizontal > horizontal_max && horizontal > 0.0) {
    force.x() *= horizontal_max / horizontal;
    force.y() *= horizontal_max / horizontal;
  }
  return force;
}

double Controller::limited_yaw(double reference_yaw, const Eigen::Matrix3d& r) {
  const double yaw_now = std::atan2(r(1, 0), r(0, 0));
  const double yaw_error = std::remainder(reference_yaw - yaw_now, 2.0 * M_PI);
  return std::abs(yaw_error) <= kMaxHeadingError ? reference_yaw : yaw_now + std::copysign(kMaxHeadingError, yaw_error);
}

Eigen::Matrix3d Controller::desired_attitude(const Vector3& force, double yaw) {
  const double force_norm = force.norm();
  const Vector3 b3 = force_norm > 1e-9 ? Vector3(force / force_norm) : Vector3(Vector3::UnitZ());
  const Vector3 heading(std::cos(yaw), std::sin(yaw), 0.0);
  Vector3 b2 = b3.cross(heading);
  if (b2.norm() < 1e-6) b2 = b3.cross(Vector3::UnitX());  // heading along the force: any b1
  b2.normalize();
  const Vector3 b1 = b2.cross(b3);
  Eigen::Matrix3d rd;
  rd << b1, b2, b3;
  return rd;
}

Vector3 Controller::desired_rates(const Eigen::Matrix3d& rd, double mass, double force_norm,
                                  const TrajectorySample& reference) {
  if (!(force_norm > 1e-9)) return Vector3::Zero();
  const Vector3 b1 = rd.col(0), b2 = rd.col(1), b3 = rd.col(2);
  const Vector3 h = (mass / force_norm) * (reference.jerk - b3.dot(reference.jerk) * b3);
  return Vector3(-h.dot(b2), h.dot(b1), reference.yaw_rate * b3.z());
}

}  // namespace hhpso
