#pragma once

#include <Eigen/Core>

#include "hhpso/controller.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {

/// The Crazyflie firmware's Mellinger controller (bitcraze/crazyflie-firmware,
/// src/modules/src/controller/controller_mellinger.c; D. Mellinger and V. Kumar, "Minimum snap
/// trajectory generation and control for quadrotors", ICRA 2011), with z up, in SI units:
///
///   F_d = m (ẍ_d + g e₃) + K_p e_p + K_d e_v + K_i ∫e_p     (e_p = x_d − x, per axis xy and z,
///                                                            integrals clamped to ±i_range)
///   f   = F_d · R e₃,  z_B,d = F_d / |F_d|,  y_B,d = z_B,d × (cos ψ_d, sin ψ_d, 0) normalized,
///         x_B,d = y_B,d × z_B,d
///   e_R = (R_dᵀ R − Rᵀ R_d)^∨                                 (the firmware's: no ½)
///   e_ω = ω_d − ω
///   M   = J (−K_R e_R + K_ω e_ω + K_I,m ∫(−e_R) + k_d,ω d(e_ω)/dt)   (the last for roll, pitch)
///
/// The gains are the profile's controller.mellinger, per unit mass and per unit inertia (the
/// firmware's are in newtons and PWM units; the crazyflie profile's sources say how they
/// were converted). The firmware's setpoint rates come from the trajectory's jerk; here ω_d
/// is the same as the SE(3) controller's. Like the firmware, no gyroscopic term Ω × JΩ and no
/// drag feed-forward. Beyond it, hhpso's tilt and heading guards (Controller), inactive
/// while tracking. State: the position and attitude integrals and the previous rate error
/// (for its derivative), cleared by reset().
class MellingerController : public Controller {
 public:
  /// `vehicle` needs a body and controller.mellinger gains (InvalidInput otherwise).
  explicit MellingerController(const VehicleProfile& vehicle);
  ControlOutput update(const BodyState& state, const TrajectorySample& reference, double dt) override;
  void reset() override;
  std::string type() const override { return "mellinger"; }

 private:
  double mass_;
  Eigen::Vector3d inertia_;
  MellingerGains gains_;
  Vector3 position_integral_ = Vector3::Zero();
  Vector3 attitude_integral_ = Vector3::Zero();
  Vector3 previous_rate_error_ = Vector3::Zero();
  bool have_previous_ = false;
};

}  // namespace hhpso
