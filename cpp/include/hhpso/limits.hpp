#pragma once

#include <cstddef>
#include <cstdint>

namespace hhpso {

/// The documented limits of hhpso, in one place: scenario loading, the bindings and the
/// planner options check against these, so that no input can make a computation overflow,
/// run away in time or memory, or exhaust the stack. Each check names the field it guards.
///
/// Coordinates are bounded relative to the map: every position (sites, zones, start, goal,
/// terrain nodes, the waypoints of an evaluated path) lies inside the *world box*, the map
/// box grown on every side by kWorldMargin times the map's extent (see WorldBox). With the
/// map itself within ±kMaxMapCoordinate, every d², R⁴ and slope in the model stays far
/// below the double range, and every segment stays within the clipped collision geometry.
struct Limits {
  // --- map and world -----------------------------------------------------------------------
  /// |x|, |y|, |z| of the map bounds (m): 10,000 km.
  static constexpr double kMaxMapCoordinate = 1e7;
  /// Smallest map extent along x and y (m).
  static constexpr double kMinMapExtent = 1e-3;
  /// The world box is the map box grown by this many map extents on every side.
  static constexpr double kWorldMargin = 10.0;
  /// |coordinate| of anything built outside a scenario (a NoFlyZone, a Terrain, a point
  /// given to a query): it holds every world box, and keeps 1e-5 m resolution.
  static constexpr double kMaxCoordinate = 1e10;

  // --- terrain -----------------------------------------------------------------------------
  /// Grid nodes along each side, so at most 4096 × 4096 nodes (checked before allocating).
  static constexpr std::int64_t kMaxGridNodesPerSide = 4096;
  static constexpr int kMaxPerlinLayers = 16;
  /// Perlin work: grid nodes × layers, one layer over the largest grid (about 1 s).
  static constexpr std::int64_t kMaxPerlinNodeLayers = kMaxGridNodesPerSide * kMaxGridNodesPerSide;

  // --- hazards -----------------------------------------------------------------------------
  static constexpr int kMaxRadars = 10000;
  static constexpr int kMaxMissiles = 10000;
  static constexpr int kMaxNoFlyZones = 10000;
  static constexpr int kMaxPolygonVertices = 1024;

  // --- model parameters --------------------------------------------------------------------
  /// Objective weights ω and the climb/glide polynomial coefficients, in absolute value.
  static constexpr double kMaxWeight = 1e6;
  static constexpr double kMaxSlopeCoefficient = 1e6;
  /// Radar model (eq. 1): σ in [kMinSigma, kMaxSigma] m², ζ1 in (0, kMaxZeta1], ζ2 in
  /// [0, kMaxZeta2]; with these (d⁴/σ)^ζ1 · ζ2 stays finite anywhere in the world box.
  static constexpr double kMinSigma = 1e-12;
  static constexpr double kMaxSigma = 1e12;
  static constexpr double kMaxZeta1 = 4.0;
  static constexpr double kMaxZeta2 = 1e12;
  /// The penalty factor r of F + r·CV (the schedule's own values are 0..10).
  static constexpr double kMaxPenalty = 1e6;

  // --- paths -------------------------------------------------------------------------------
  /// Waypoints of a path given to evaluate (a file, an array).
  static constexpr int kMaxWaypoints = 10000;

  // --- planner (checked by the planner options) --------------------------------------------
  static constexpr int kMaxParticles = 10000;
  static constexpr int kMaxIterations = 1000000;
  static constexpr int kMaxPlanWaypoints = 10000;
  static constexpr int kMaxControlPoints = 100;
  /// Fixed points in front of a plan's waypoints (ProblemOptions::lead_in): the paper puts
  /// the previous plan's last three there.
  static constexpr int kMaxLeadIn = 8;
  static constexpr int kMaxRestarts = 100000;
  static constexpr int kMaxThreads = 256;
  /// 24 hours.
  static constexpr double kMaxTimeBudgetMs = 24.0 * 3600.0 * 1000.0;

  // --- vehicle profiles (SI units) -----------------------------------------------------------
  /// Far beyond any real multirotor (a 27 g Crazyflie to a 100 kg lifter), and small enough
  /// that every force, torque and rate the simulator computes from them stays finite: with
  /// every number at its bound, one step's torque over the smallest inertia is ~1e22 rad/s²,
  /// which the body-rate guard (kMaxBodyRate) ends as a divergence instead of ODE aborting
  /// on a non-finite quaternion.
  static constexpr double kMinVehicleScale = 1e-6;
  static constexpr double kMaxVehicleScale = 1e6;
  static constexpr double kMaxVehicleSpeed = 1e3;         ///< limits.v_max (m/s)
  static constexpr double kMaxVehicleAcceleration = 1e4;  ///< limits.a_max (m/s²)
  static constexpr double kMaxVehicleYawRate = 1e3;       ///< limits.yaw_rate_max (rad/s)
  static constexpr double kMaxVehicleJerk = 1e6;          ///< limits.j_max (m/s³)
  static constexpr double kMaxVehicleMass = 1e4;          ///< body.mass (kg)
  static constexpr double kMinVehicleInertia = 1e-9;      ///< body.inertia (kg m²)
  static constexpr double kMaxVehicleInertia = 1e5;
  static constexpr double kMaxVehicleLength = 100.0;     ///< body.arm_length, collision_radius (m)
  static constexpr double kMaxRotorCoefficient = 1.0;    ///< body.k_f (N/(rad/s)²), k_m (N m/(rad/s)²)
  static constexpr double kMaxRotorSpeed = 1e5;          ///< body.max_rotor_speed (rad/s)
  static constexpr double kMaxMotorTimeConstant = 10.0;  ///< body.motor_time_constant (s)
  static constexpr double kMaxDragCoefficient = 1e4;     ///< body.drag_coefficient (N/(m/s))
  static constexpr double kMaxControllerGain = 1e6;      ///< every controller gain and integral range

  // --- flights (the simulator's options) ----------------------------------------------------
  /// The ODE step (s): below 10 µs a flight of minutes takes millions of steps for nothing
  /// (the rotors' time constants are ≥ 10 ms); above 50 ms the attitude loop is unstable.
  static constexpr double kMinSimStep = 1e-5;
  static constexpr double kMaxSimStep = 0.05;
  /// Steps of one flight (its duration plus the settle time over the step): about ten
  /// minutes of computing at ~5 µs a step.
  static constexpr double kMaxFlightSteps = 1e8;
  /// States kept of one flight (its duration times the history rate), ~200 B each.
  static constexpr double kMaxHistorySamples = 1e7;
  static constexpr double kMaxSettleTime = 600.0;       ///< s
  static constexpr double kMaxWindSpeed = 100.0;        ///< |each component| of the wind (m/s)
  static constexpr double kMaxGustIntensity = 50.0;     ///< σ of the gusts (m/s)
  static constexpr double kMinGustTimeConstant = 1e-3;  ///< τ of the gusts (s)
  static constexpr double kMaxGustTimeConstant = 1e4;
  /// A body rate (rad/s) or speed (m/s) beyond these ends a flight as diverged before ODE
  /// steps it: no vehicle gets there, and ODE's integration would soon overflow.
  static constexpr double kMaxBodyRate = 1e4;
  static constexpr double kMaxBodySpeed = 1e4;

  // --- trajectories and exports ---------------------------------------------------------------
  /// Intervals of a trajectory's timing grid (memory and time linear in it).
  static constexpr int kMaxTrajectoryGridIntervals = 1 << 20;
  /// Samples of a trajectory at a rate, and samples of any export (Crazyflie fits, CSV).
  static constexpr double kMaxTrajectorySamples = 1e7;

  // --- the bench (pyhhpso.bench, `hhpso bench`) ------------------------------------------------
  /// Plans of one bench (scenarios × algorithms × modes × runs): each keeps its result (about
  /// a kilobyte) until the tables are written. Its worker processes: kMaxThreads.
  static constexpr std::int64_t kMaxBenchRuns = 1000000;
  /// Seconds `hhpso bench --ray ADDRESS` tries to join a cluster (Ray's own default is 20:
  /// a wrong address should fail in one line, soon).
  static constexpr int kRayConnectSeconds = 5;

  // --- scenario documents ------------------------------------------------------------------
  /// Nesting of JSON objects and arrays (the scenario format needs 4).
  static constexpr int kMaxJsonDepth = 64;
  /// Items of any one JSON array (a terrain row, the radars, ...).
  static constexpr std::size_t kMaxJsonArrayItems = 10000;
  /// Values (numbers, strings, objects, lists) in one document: a 4096 × 4096 grid and more.
  static constexpr std::size_t kMaxJsonValues = std::size_t{4096} * 4096 + (std::size_t{1} << 20);
  /// Size of a scenario document (a frozen 4096 × 4096 terrain is about 350 MB).
  static constexpr std::size_t kMaxDocumentBytes = std::size_t{512} << 20;
};

}  // namespace hhpso
