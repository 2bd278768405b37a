#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/scenario.hpp"

namespace hhpso::detail {

/// Horizontal routes for a climb or descent too steep for the straight line (RouteSeed's
/// Slope need; docs/route-seeds.md): a sideways sine bulge where the map has room for one
/// long enough, else a loop, since in a small map only circling gives the horizontal length.

/// The largest height (m) of a sine bulge to `side` (+1 left of S→T) whose samples stay
/// `margin` inside the map's bounds.
double bulge_room(const Scenario& s, double side, double margin);

/// A sine bulge of height h to `side` sampled at `samples` points.
std::vector<Eigen::Vector2d> bulge(const Scenario& s, double h, double side, int samples);

/// Horizontal length of the bulge of height h.
double bulge_length(const Scenario& s, double h, double side);

/// A loop route: along S→T to its middle, `turns` times round a circle tangent to S→T there
/// on `side`, of total length `extra` (its radius extra / (2π turns), at most `max_radius`),
/// then on to T; one smooth curve sampled about every `step` metres.
std::vector<Eigen::Vector2d> loop(const Scenario& s, double extra, double side, int turns, double max_radius,
                                  double step);

/// The largest radius of that circle on `side` that keeps it `margin` inside the bounds.
double loop_room(const Scenario& s, double side, double margin);

}  // namespace hhpso::detail
