// Bindings of hhpso/limits.hpp: the documented limits as the dict pyhhpso._core.LIMITS, so
// that the Python side checks against the same numbers as the C++ core.

#include "hhpso/limits.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::Limits;

void bind_limits(py::module_& m) {
  py::dict d;
  d["max_map_coordinate"] = Limits::kMaxMapCoordinate;
  d["min_map_extent"] = Limits::kMinMapExtent;
  d["world_margin"] = Limits::kWorldMargin;
  d["max_coordinate"] = Limits::kMaxCoordinate;
  d["max_grid_nodes_per_side"] = Limits::kMaxGridNodesPerSide;
  d["max_perlin_layers"] = Limits::kMaxPerlinLayers;
  d["max_perlin_node_layers"] = Limits::kMaxPerlinNodeLayers;
  d["max_radars"] = Limits::kMaxRadars;
  d["max_missiles"] = Limits::kMaxMissiles;
  d["max_no_fly_zones"] = Limits::kMaxNoFlyZones;
  d["max_polygon_vertices"] = Limits::kMaxPolygonVertices;
  d["max_weight"] = Limits::kMaxWeight;
  d["max_slope_coefficient"] = Limits::kMaxSlopeCoefficient;
  d["min_sigma"] = Limits::kMinSigma;
  d["max_sigma"] = Limits::kMaxSigma;
  d["max_zeta1"] = Limits::kMaxZeta1;
  d["max_zeta2"] = Limits::kMaxZeta2;
  d["max_penalty"] = Limits::kMaxPenalty;
  d["max_waypoints"] = Limits::kMaxWaypoints;
  d["max_particles"] = Limits::kMaxParticles;
  d["max_iterations"] = Limits::kMaxIterations;
  d["max_plan_waypoints"] = Limits::kMaxPlanWaypoints;
  d["max_control_points"] = Limits::kMaxControlPoints;
  d["max_lead_in"] = Limits::kMaxLeadIn;
  d["max_restarts"] = Limits::kMaxRestarts;
  d["max_threads"] = Limits::kMaxThreads;
  d["max_time_budget_ms"] = Limits::kMaxTimeBudgetMs;
  d["min_vehicle_scale"] = Limits::kMinVehicleScale;
  d["max_vehicle_scale"] = Limits::kMaxVehicleScale;
  d["max_vehicle_speed"] = Limits::kMaxVehicleSpeed;
  d["max_vehicle_acceleration"] = Limits::kMaxVehicleAcceleration;
  d["max_vehicle_yaw_rate"] = Limits::kMaxVehicleYawRate;
  d["max_vehicle_jerk"] = Limits::kMaxVehicleJerk;
  d["max_vehicle_mass"] = Limits::kMaxVehicleMass;
  d["min_vehicle_inertia"] = Limits::kMinVehicleInertia;
  d["max_vehicle_inertia"] = Limits::kMaxVehicleInertia;
  d["max_vehicle_length"] = Limits::kMaxVehicleLength;
  d["max_rotor_coefficient"] = Limits::kMaxRotorCoefficient;
  d["max_rotor_speed"] = Limits::kMaxRotorSpeed;
  d["max_motor_time_constant"] = Limits::kMaxMotorTimeConstant;
  d["max_drag_coefficient"] = Limits::kMaxDragCoefficient;
  d["max_controller_gain"] = Limits::kMaxControllerGain;
  d["min_sim_step"] = Limits::kMinSimStep;
  d["max_sim_step"] = Limits::kMaxSimStep;
  d["max_flight_steps"] = Limits::kMaxFlightSteps;
  d["max_history_samples"] = Limits::kMaxHistorySamples;
  d["max_settle_time"] = Limits::kMaxSettleTime;
  d["max_wind_speed"] = Limits::kMaxWindSpeed;
  d["max_gust_intensity"] = Limits::kMaxGustIntensity;
  d["min_gust_time_constant"] = Limits::kMinGustTimeConstant;
  d["max_gust_time_constant"] = Limits::kMaxGustTimeConstant;
  d["max_body_rate"] = Limits::kMaxBodyRate;
  d["max_body_speed"] = Limits::kMaxBodySpeed;
  d["max_trajectory_grid_intervals"] = Limits::kMaxTrajectoryGridIntervals;
  d["max_trajectory_samples"] = Limits::kMaxTrajectorySamples;
  d["max_bench_runs"] = Limits::kMaxBenchRuns;
  d["ray_connect_seconds"] = Limits::kRayConnectSeconds;
  d["max_json_depth"] = Limits::kMaxJsonDepth;
  d["max_json_array_items"] = Limits::kMaxJsonArrayItems;
  d["max_json_values"] = Limits::kMaxJsonValues;
  d["max_document_bytes"] = Limits::kMaxDocumentBytes;
  m.attr("LIMITS") = d;
}

}  // namespace hhpso_py
