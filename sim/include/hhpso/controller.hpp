#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "hhpso/trajectory.hpp"
#include "hhpso/types.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {

/// The rigid body's state as the controller sees it (world frame: x east, y north, z up).
struct BodyState {
  Vector3 position = Vector3::Zero(), velocity = Vector3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< body to world
  Vector3 body_rates = Vector3::Zero();                    ///< angular velocity in the body frame
};

/// What the controller asks of the rotors: the collective thrust along the body z axis (N)
/// and the moment about the body axes (N m), and the errors it acted on.
struct ControlOutput {
  double thrust = 0.0;
  Vector3 moment = Vector3::Zero();
  Vector3 position_error = Vector3::Zero();
  /// Ψ = ½ tr(I − R_dᵀ R) in [0, 2]: 0 on the desired attitude, 1 at 90° off.
  double attitude_error = 0.0;
};

/// A tracking controller: from the state and the reference (position, velocity,
/// acceleration, jerk, yaw, yaw rate) to thrust and moment, called once a step. A controller
/// may keep state (integrals, previous rates); reset() clears it when a flight starts from
/// rest, and a flight flown on from the current state keeps it, as a vehicle in the air does.
class Controller {
 public:
  static constexpr double kGravity = 9.81;

  virtual ~Controller() = default;
  virtual ControlOutput update(const BodyState& state, const TrajectorySample& reference, double dt) = 0;
  virtual void reset() {}
  virtual std::string type() const = 0;

  /// The controller `type` ("se3" or "mellinger"; empty: the profile's controller.type) with
  /// the profile's gains. InvalidInput for an unknown type, a vehicle without a body, or
  /// Mellinger asked of a profile without its gains.
  static std::unique_ptr<Controller> make(const VehicleProfile& vehicle, const std::string& type = "");

 protected:
  /// hhpso's guards, shared by the controllers and inactive while tracking. The largest
  /// heading error the attitude loop is given (rad): a trajectory flown on from the current
  /// state (a replanned leg) may start at a heading far from the vehicle's, and the full error
  /// would ask for a yaw moment the rotors cannot give beside thrust. Limited, the vehicle
  /// turns towards the heading at the loop's pace.
  static constexpr double kMaxHeadingError = 0.5;
  /// The largest tilt the position loop may ask for (rad, 45°). The trajectories ask for at
  /// most 30° (a_max = g tan 30° in the profiles); a large error (a trajectory taken on at
  /// speed in another direction) would otherwise tilt the vehicle past the point where the
  /// thrust holds it up.
  static constexpr double kMaxTilt = 0.7853981633974483;

  /// The desired force with its horizontal part cut to kMaxTilt from vertical.
  static Vector3 limit_tilt(Vector3 force);
  /// The reference heading, or the vehicle's own turned by kMaxHeadingError towards it.
  static double limited_yaw(double reference_yaw, const Eigen::Matrix3d& rotation);
  /// The desired attitude: b3 along the force, b1 as close to the heading as b3 allows.
  static Eigen::Matrix3d desired_attitude(const Vector3& force, double yaw);
  /// The desired body rates from the reference jerk (Mellinger and Kumar 2011: the rate at
  /// which b3 must turn, and the yaw rate about it), in the desired body frame.
  static Vector3 desired_rates(const Eigen::Matrix3d& rd, double mass, double force_norm,
                               const TrajectorySample& reference);
};

}  // namespace hhpso
