// The cost model's strict checks (CostModel, hhpso/cost.hpp): the segment-level tests of
// strict success (no segment cutting a zone, the polyline's clearance over the terrain), and
// the full evaluation that adds them to the hot path's. A vehicle with a collision radius r
// keeps r from every zone (the exact distance, zone_clearance.hpp) and H_safe + r above the
// terrain.
#include "hhpso/cost.hpp"

namespace hhpso {

bool CostModel::polyline_clear(const Points& waypoints, Evaluation& out) const {
  check_waypoints(waypoints);
  return polyline_clear(waypoints.data(), static_cast<int>(waypoints.rows()), out);
}

bool CostModel::polyline_clear(const double* waypoints, int n, Evaluation& out) const {
  const bool radius = scenario_.limits.collision_radius > 0;
  out.first_segment_in_nfz =
      radius ? clearance_test_.first_segment_within(waypoints, n) : segment_test_.first_segment_hit(waypoints, n);
  const double lowest = scenario_.terrain.min_clearance_along(waypoints, n);
  out.min_polyline_clearance = lowest;
  return out.first_segment_in_nfz < 0 && lowest >= scenario_.limits.terrain_clearance();
}

bool CostModel::segment_in_zone(int zone, const Vector3& a, const Vector3& b) const {
  const double r = scenario_.limits.collision_radius;
  if (!(r > 0)) return segment_test_.hits(zone, a, b);
  return zone_distance(scenario_.no_fly_zones.at(static_cast<std::size_t>(zone)), a, b) <= r;
}

int CostModel::segments_in_zones(const double* waypoints, int n) const {
  return scenario_.limits.collision_radius > 0 ? clearance_test_.segments_within(waypoints, n)
                                               : segment_test_.segments_hit(waypoints, n);
}

Evaluation CostModel::evaluate(const Points& waypoints) const {
  check_waypoints(waypoints);
  Evaluation e;
  const int n = static_cast<int>(waypoints.rows());
  evaluate(waypoints.data(), n, e);
  const bool clear = polyline_clear(waypoints.data(), n, e);  // checked above
  e.strict_success = e.conditions_met() == 5 && clear;
  return e;
}

}  // namespace hhpso
