#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hhpso/cancel.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// How a flight is simulated. Lengths in the vehicle's metres (the scenario scaled by the
/// vehicle's scale), times in seconds.
struct SimOptions {
  double step = 0.001;             ///< fixed ODE step (s), > 0
  double history_rate = 100.0;     ///< states kept per second (Hz), > 0
  Vector3 wind = Vector3::Zero();  ///< constant wind (m/s, world frame): drag acts on v − wind
  /// Gusts on top of the constant wind: each component a first-order Gauss–Markov process
  /// (an exponentially correlated random wind, the Dryden model's first-order form):
  /// g(t + dt) = a g(t) + σ √(1 − a²) n, a = exp(−dt/τ), n ~ N(0, 1) from gust_seed, starting
  /// from its stationary N(0, σ²). σ is gust_intensity (m/s) for x and y and half of it for
  /// z (vertical gusts are about half as strong near the ground: MIL-F-8785C's low-altitude
  /// σ_u/σ_w = (0.177 + 0.000823 h)^−0.4 ≈ 2 at 10 m). 0: no gusts. The same seed gives the
  /// same gusts, hence the same flight, bit for bit.
  double gust_intensity = 0.0;
  double gust_time_constant = 2.0;  ///< τ (s), > 0
  std::uint64_t gust_seed = 0;
  /// Which controller flies: "se3", "mellinger", or empty for the profile's controller.type.
  std::string controller;
  double settle_time = 1.0;  ///< flown on after the trajectory ends, holding its end (s)
  /// Final distance to the goal that counts as reached (m); 0: half a scenario metre.
  double goal_tolerance = 0.0;
  /// Tracking error beyond which the flight has diverged (m); 0: 20 scenario metres.
  double divergence_distance = 0.0;
  /// Attitude error Ψ (0 on target, 1 at 90° off) beyond which, held for
  /// divergence_hold seconds, the flight has diverged.
  double divergence_attitude = 1.0;
  double divergence_hold = 0.5;
  /// Raised from another thread (a Ctrl-C handler), it ends the flight within a step:
  /// fly() and fly_on() throw Cancelled.
  std::shared_ptr<const CancelToken> cancel;

  /// InvalidInput naming the field; the ranges are hhpso::Limits' (step, settle time, wind,
  /// gusts).
  void validate() const;
};

}  // namespace hhpso
