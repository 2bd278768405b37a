#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include <random>

#include <Eigen/Core>

#include "hhpso/cancel.hpp"
#include "hhpso/controller.hpp"
#include "hhpso/flight_report.hpp"
#include "hhpso/polynomial_trajectory.hpp"
#include "hhpso/rotor_mixer.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/se3_controller.hpp"
#include "hhpso/segment_zone_intersector.hpp"
#include "hhpso/sim_options.hpp"
#include "hhpso/trajectory.hpp"
#include "hhpso/types.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {

/// A quadrotor in an ODE world (double precision) over a scenario's terrain (a trimesh, or a
/// plane when flat) among its no-fly zones (boxes, cylinders, polygon prisms as trimeshes),
/// all scaled to the vehicle's metres: rotor thrust k_f ω² and drag torque k_m ω² at the
/// rotor positions, first-order motors with speed limits, gravity, linear air drag, a
/// constant wind and seeded gusts; the profile's controller (SE(3) or Mellinger, or the one
/// SimOptions::controller names) tracks the reference through the X mixer.
///
/// After every step the flight is checked for what ends it, whatever ODE's contacts see:
/// ODE's trimeshes are hollow surfaces, so a body wholly inside a polygon prism or below the
/// terrain mesh (or off its edge) touches nothing. A contact of the body's collision sphere
/// with the terrain, or its centre below the terrain surface (Terrain::height, defined off
/// the grid too) ends it as Crashed; a contact with a zone, or the centre's move over the
/// step crossing or entering a zone (the exact segment test of the planner), as
/// EnteredZone; the centre outside the map by more than kMapMargin as LeftMap; a non-finite
/// state, a tracking error beyond divergence_distance or a lasting attitude error as
/// Diverged. A flight whose start is already in such a place is refused (InvalidInput)
/// before any step.
///
/// Simulators are independent: each flies in any thread, in parallel with the others. One
/// simulator flies one flight at a time: fly() or fly_on() while it flies (from another
/// thread, or from its own hook), or set_state() from another thread, throws
/// std::logic_error.
class Simulator {
 public:
  /// How far (a fraction of the map's smaller horizontal extent, in every direction but
  /// down) the centre may stray beyond the map's footprint [x_min, x_max] × [y_min, y_max]
  /// and ceiling z_max before the flight has left the map: room for tracking errors about a
  /// path planned along the map's edge, far below any real departure.
  static constexpr double kMapMargin = 0.05;

  using Reference = std::function<TrajectorySample(double t)>;
  /// Called after every step with the flight's time; may change the state through set_state
  /// or end the flight through stop().
  using StepHook = std::function<void(Simulator&, double t)>;

  /// `vehicle` needs a body; the world is the scenario scaled by `scale` (> 0).
  Simulator(const Scenario& scenario, const VehicleProfile& vehicle, double scale, SimOptions options = {});
  Simulator(const Scenario& scenario, const VehicleProfile& vehicle, SimOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Fly a trajectory (in the vehicle's metres, as Trajectory makes it) from its start, at
  /// rest with the rotors at hover speed, for its duration plus settle_time.
  FlightReport fly(const Trajectory& trajectory, const StepHook& hook = {});
  /// Fly Crazyflie polynomials (what `hhpso export --format crazyflie` writes, in the
  /// vehicle's metres) the same way: from their start at rest, for their duration plus
  /// settle_time, holding their end after it.
  FlightReport fly(const PolynomialTrajectory& polynomials, const StepHook& hook = {});
  /// Fly any reference from `start` for `duration` seconds; `goal` for the final distance.
  FlightReport fly(const Reference& reference, double duration, const Vector3& start, double start_yaw,
                   const Vector3& goal, const StepHook& hook = {});
  /// Fly on from the current state (position, velocity, attitude, rotor speeds as the last
  /// flight or set_state left them), without resetting: how a vehicle in the air takes a new
  /// trajectory (a replanned leg, a trajectory received over LCM). The flight's time starts
  /// at 0 with the trajectory's; the first fly() (or set_state) places the vehicle.
  FlightReport fly_on(const Trajectory& trajectory, const StepHook& hook = {});
  FlightReport fly_on(const Reference& reference, double duration, const Vector3& goal, const StepHook& hook = {});
  /// InvalidInput saying why a flight may not start at `at` (vehicle metres): what fly()
  /// and fly_on() check before any step.
  void check_start(const Vector3& at) const;
  /// From a hook: end the current flight after this step. The report's outcome stays
  /// Completed and `stopped` is set; the state is kept for fly_on.
  void stop() { stop_requested_ = true; }

  BodyState state() const;
  void set_state(const BodyState& state);
  const std::array<double, 4>& motor_speeds() const { return motor_speeds_; }
  double hover_rotor_speed() const;
  const SimOptions& options() const { return options_; }
  /// The wind now: the constant wind plus the current gust (m/s).
  Vector3 wind() const { return options_.wind + gust_; }
  std::string controller_type() const { return controller_->type(); }
  double scale() const { return scale_; }

 private:
  struct World;
  void reset(const Vector3& position, double yaw);
  FlightReport run(const Reference& reference, double duration, const Vector3& goal, const StepHook& hook);
  void apply_forces(const std::array<double, 4>& commanded);
  void reset_gusts();                            // the gust process from its seed, at its stationary start
  void advance_gusts();                          // one step of the gust process
  std::string contact(const Vector3& at) const;  // what the body's sphere at `at` touches, empty if nothing
  /// What ends a flight whose centre moved from `from` to `to` (vehicle metres) over a step
  /// (the body's sphere at `to`):
  /// Completed with an empty event when nothing does.
  std::pair<FlightReport::Outcome, std::string> breach(const Vector3& from, const Vector3& to) const;

  Scenario scenario_;
  VehicleProfile vehicle_;
  double scale_;
  SimOptions options_;
  std::unique_ptr<Controller> controller_;
  RotorMixer mixer_;
  std::mt19937_64 gust_rng_;
  Vector3 gust_ = Vector3::Zero();
  std::array<double, 4> motor_speeds_{};
  std::unique_ptr<World> world_;
  std::unique_ptr<SegmentZoneIntersector> zones_;  // the exact zone test, scenario metres
  class Flying;                                    // holds flying_in_ for one flight
  std::atomic<std::thread::id> flying_in_{};       // the thread flying now; none: std::thread::id()
  bool placed_ = false;                            // a flight or set_state has placed the vehicle
  bool stop_requested_ = false;                    // stop() called during the current flight
};

}  // namespace hhpso
