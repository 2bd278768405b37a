#pragma once

#include <array>

#include <Eigen/Core>

#include "hhpso/types.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {

/// Four rotors in X configuration: rotor i sits at arm_length·(cos θᵢ, sin θᵢ, 0) in the body
/// frame, θᵢ = 45°, 135°, 225°, 315°, and spins so that its drag torque about body z is
/// sᵢ k_m ω² with s = (+1, −1, +1, −1). Thrust kf ω² along body z.
class RotorMixer {
 public:
  explicit RotorMixer(const VehicleBody& body);

  /// Rotor speeds (rad/s) for a collective thrust (N) and a moment (N m): the thrust split
  /// exactly when it can be. When it cannot, the yaw moment is given up first, then roll and
  /// pitch (each scaled down only as far as the rotors' range [0, k_f ω_max²] needs), and the
  /// rest clamped: the vehicle keeps its thrust and attitude over a large yaw error, which a
  /// plain per-rotor clamp would trade for a tumble. `saturated` tells whether any of that
  /// was needed.
  std::array<double, 4> rotor_speeds(double thrust, const Vector3& moment, bool* saturated) const;

  Vector3 rotor_position(int i) const { return positions_[i]; }
  double spin(int i) const { return spins_[i]; }

 private:
  VehicleBody body_;
  std::array<Vector3, 4> positions_;
  std::array<double, 4> spins_{1.0, -1.0, 1.0, -1.0};
  Eigen::Matrix4d inverse_allocation_;  // (thrust, moment) -> rotor thrusts
};

}  // namespace hhpso
