#pragma once

// The body and the controller gains of a vehicle profile (hhpso/vehicle_profile.hpp): what the
// simulator (hhpso::sim) flies, and nothing the planner reads. They are loaded and validated
// with the rest of the profile, so a bad gain is refused when the file is read, not mid-flight.

#include <string>
#include <vector>

namespace hhpso {

/// A profile's two optional sections (both given or both absent), in SI units with rotor
/// speeds in rad/s:
///
///   "body": {"mass": kg, "inertia": [Ixx, Iyy, Izz] (kg m²), "arm_length": m (centre to
///            rotor axis), "k_f": N/(rad/s)², "k_m": N m/(rad/s)², "motor_time_constant": s,
///            "max_rotor_speed": rad/s, "drag_coefficient": N/(m/s) (linear air drag),
///            "collision_radius": m (the sphere that collides)},
///   "controller": {"type": "se3" | "mellinger" (default "se3": which one flies),
///                  "k_x": 1/s², "k_v": 1/s, "k_R": 1/s², "k_omega": 1/s,
///                  "mellinger": {"kp_xy": 1/s², "kd_xy": 1/s, "ki_xy": 1/s³, "i_range_xy": m s,
///                                "kp_z", "kd_z", "ki_z", "i_range_z" (likewise),
///                                "kR_xy": 1/s², "kw_xy": 1/s, "ki_m_xy": 1/s³, "i_range_m_xy": rad s,
///                                "kR_z", "kw_z", "ki_m_z", "i_range_m_z" (likewise),
///                                "kd_omega_rp": 1 (rate-error derivative gain)}}
///
/// k_x..k_omega are the gains of the geometric SE(3) tracking controller (Lee, Leok,
/// McClamroch 2010), always given; `mellinger` those of the Crazyflie firmware's Mellinger
/// controller (needed when it is chosen). Every gain is divided by the mass (position loop)
/// or the inertia about its axis (attitude loop), so that a gain set carries over between
/// vehicles of one shape.
struct VehicleBody {
  double mass = 0.0;
  double inertia[3] = {0.0, 0.0, 0.0};
  double arm_length = 0.0;
  double k_f = 0.0, k_m = 0.0;
  double motor_time_constant = 0.0;
  double max_rotor_speed = 0.0;
  double drag_coefficient = 0.0;
  double collision_radius = 0.0;
};

/// Gains of the Crazyflie firmware's Mellinger controller (controller_mellinger.c), per unit
/// mass (position) and per unit inertia (attitude), the attitude error being the firmware's
/// e_R = (R_dᵀR − RᵀR_d)^∨ (no ½). Integrals are clamped to ±i_range.
struct MellingerGains {
  double kp_xy = 0.0, kd_xy = 0.0, ki_xy = 0.0, i_range_xy = 0.0;
  double kp_z = 0.0, kd_z = 0.0, ki_z = 0.0, i_range_z = 0.0;
  double kR_xy = 0.0, kw_xy = 0.0, ki_m_xy = 0.0, i_range_m_xy = 0.0;
  double kR_z = 0.0, kw_z = 0.0, ki_m_z = 0.0, i_range_m_z = 0.0;
  double kd_omega_rp = 0.0;
};

/// The controller section: which controller flies, the SE(3) gains per unit mass and per unit
/// inertia, and optionally the Mellinger gains.
struct ControllerGains {
  std::string type = "se3";  ///< "se3" or "mellinger" (controller_types())
  double k_x = 0.0, k_v = 0.0, k_R = 0.0, k_omega = 0.0;
  bool has_mellinger = false;
  MellingerGains mellinger;

  static const std::vector<std::string>& controller_types();
};

}  // namespace hhpso
