#pragma once

#include <Eigen/Core>

#include "hhpso/controller.hpp"
#include "hhpso/trajectory.hpp"
#include "hhpso/types.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {

/// The geometric tracking controller on SE(3) of Lee, Leok and McClamroch (CDC 2010), with z
/// up: f = (−k_x e_x − k_v e_v + m g e₃ + m ẍ_d)·R e₃, the desired attitude from that force
/// and the heading, and M = −k_R e_R − k_Ω e_Ω + Ω × JΩ. The desired body rates take the
/// reference jerk into account (as in Mellinger and Kumar 2011), their derivative is left
/// out; the air drag of the reference velocity is fed forward. Gains are the profile's, per unit mass and per unit
/// inertia. It keeps no state. The tilt and heading guards of Controller apply.
class Se3Controller : public Controller {
 public:
  /// `vehicle` must have a body (InvalidInput otherwise).
  explicit Se3Controller(const VehicleProfile& vehicle);
  ControlOutput update(const BodyState& state, const TrajectorySample& reference) const;
  ControlOutput update(const BodyState& state, const TrajectorySample& reference, double) override {
    return update(state, reference);
  }
  std::string type() const override { return "se3"; }

 private:
  double mass_;
  Eigen::Vector3d inertia_;
  double drag_;
  ControllerGains gains_;
};

}  // namespace hhpso
