#pragma once

#include <cmath>

#include "hhpso/types.hpp"

namespace hhpso {

/// Radar parameters of eq. 1. sigma is the radar cross-section in m²: the paper gives
/// "RCS = −23.8" without a unit, read as dBsm, 10^−2.38 ≈ 4.17e−3 m². The paper gives no
/// ζ1, ζ2 (they "depend on the radar used"): ζ1 = 1 and ζ2 = 3.75e−6 are hhpso's choice,
/// which puts P_R ≈ 0.1 at 10 m, the paper's radar range (docs/model.md, eq. 1).
struct RadarModel {
  double sigma = 4.168693834703354e-3;
  double zeta1 = 1.0;
  double zeta2 = 3.75e-6;
};

/// A ground radar site (eq. 1): its danger is the ball of radius `range` about `position`.
struct Radar {
  Vector3 position = Vector3::Zero();
  double range = 10.0;
};

/// A ground missile site (eq. 2).
struct Missile {
  Vector3 position = Vector3::Zero();
  double range = 10.0;
};

/// Eq. 1 from the squared distance d² (no square root needed: the model uses d⁴).
inline double radar_probability_sq(double d2, double range, const RadarModel& m) {
  if (d2 > range * range) return 0.0;
  const double ratio = d2 * d2 / m.sigma;
  const double term = m.zeta1 == 1.0 ? ratio : std::pow(ratio, m.zeta1);
  return 1.0 / (1.0 + m.zeta2 * term);
}

/// Eq. 2 from the squared distance d².
inline double missile_probability_sq(double d2, double range) {
  if (d2 > range * range) return 0.0;
  const double r2 = range * range;
  return r2 * r2 / (r2 * r2 + d2 * d2);
}

inline double radar_probability(double d, double range, const RadarModel& m) {
  return radar_probability_sq(d * d, range, m);
}
inline double missile_probability(double d, double range) { return missile_probability_sq(d * d, range); }

}  // namespace hhpso
