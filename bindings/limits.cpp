// Bindings of hhpso/limits.hpp: the documented limits as the dict pyhhpso._core.LIMITS, so
// that the Python side checks against the same numbers as the C++ core.

#include "common.hpp"
#include "hhpso/limits.hpp"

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
  d["max_json_depth"] = Limits::kMaxJsonDepth;
  d["max_json_array_items"] = Limits::kMaxJsonArrayItems;
  d["max_json_values"] = Limits::kMaxJsonValues;
  d["max_document_bytes"] = Limits::kMaxDocumentBytes;
  m.attr("LIMITS") = d;
}

}  // namespace hhpso_py
