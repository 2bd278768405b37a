#pragma once
// The Blocked need's route search of RouteSeed (hhpso/route_seed.hpp): the map as a grid of
// each cell's clearance to the ground-to-sky zones, A* on it and line-of-sight shortening.

#include <vector>

#include <Eigen/Core>

#include "hhpso/scenario.hpp"

namespace hhpso::detail {

/// A route found on the grid: its horizontal vertices (start first, goal last) and the
/// grid's cell size (metres), the step its altitudes are sampled at.
struct GridRoute {
  std::vector<Eigen::Vector2d> vertices;
  double cell = 0.0;
};

/// The shortest 8-connected grid path from start to goal around the ground-to-sky zones'
/// footprints, each grown by a clearance, shortened by line of sight. Empty when no route
/// is worth searching (the zones near the line cannot force a detour wider than
/// `min_detour` metres, or the straight line keeps its distance from them) or none exists.
GridRoute blocked_route(const Scenario& s, double min_detour);

/// Vertices of a polyline that turn by more than the bend angle (20 degrees).
int count_bends(const std::vector<Eigen::Vector2d>& p);

}  // namespace hhpso::detail
