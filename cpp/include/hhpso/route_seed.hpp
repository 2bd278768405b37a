#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/problem.hpp"
#include "hhpso/scenario.hpp"

namespace hhpso {

/// Coarse routes that seed the swarm where the heuristic initialization (section 3.2) cannot
/// reach a strict plan: it samples control points about the straight start–goal line, so it
/// never proposes a path through a gap far off that line, nor the lengthened path that a
/// climb or descent steeper than α(z) / β(z) over the straight distance needs.
///
/// A RouteSeed reads the world once (allocation happens here, never in the search) and
/// finds which of two needs it has:
/// - Blocked: ground-to-sky zones force a detour. A shortest 8-connected grid path (A*) from
///   start to goal around the zones' footprints, each grown by a clearance, shortened by
///   line of sight, is the route, when it leaves the straight line by more than
///   kDetourTrigger × |ST| (small zones on the line, as in the paper's scenarios, are left to
///   the heuristic: the route seed does not trigger there).
/// - Slope: the straight line breaks the glide or climb limit. Lengthened routes to the left
///   and to the right of the line, long enough horizontally once fitted that the altitude
///   change needs kSlopeUses of the limit: sine bulges where the map has room for the first
///   use's bulge on that side, else loops (kLoopUseMin and up) about a circle tangent to
///   the line at its middle, once or more (detail/route_loop.hpp), since in a small map only
///   circling gives the length. Their altitudes are refitted to the lowest profile at
///   kProfileUses of the limits (down from the start, low over the ground, up to the goal).
///   Climbs with room for bulges are left to the heuristic: it and the final repair make
///   most of them strict, and bulges measured a worse objective (docs/route-seeds.md).
/// The routes' altitudes run linearly in arc length from the start's to the goal's, kept
/// H_safe + 1 m above the terrain. fit() turns a route into decision control points by least
/// squares on the problem's B-spline basis; the PSO puts some of them, jittered, in its
/// initial swarm. Deterministic: no randomness here, and the result does not depend on
/// threads.
class RouteSeed {
 public:
  enum class Need { None, Blocked, Slope };

  /// The route seeds `scenario` needs (none for the paper's scenarios).
  explicit RouteSeed(const Scenario& scenario);

  Need need() const { return need_; }
  bool active() const { return need_ != Need::None; }
  /// The routes (each k × 3, start first, goal last); empty when not needed.
  const std::vector<Points>& routes() const { return routes_; }
  /// Largest horizontal distance of the blocked route's vertices from the straight line (0
  /// if no grid route was searched).
  double detour() const { return detour_; }
  /// Interior vertices of the blocked route after line-of-sight shortening (its bends).
  int bends() const { return bends_; }
  /// Decision control points the route's bends call for: kControlPerBend a bend, never
  /// fewer than `given` nor more than Limits::kMaxControlPoints; `given` without a need.
  /// With loop routes: kControlBase + kControlPerTurn a turn of the loops.
  int control_points(int given) const;
  /// The most loops any route makes (0: bulges or a blocked route).
  int turns() const;
  /// Waypoints the blocked route calls for: one every kRouteSpacing metres along it, never
  /// fewer than `given` nor more than max(given, kMaxRouteWaypoints); for loop routes, one
  /// every min(2 kRouteSpacing, θ_max r / 2) metres along the longest (a loop of radius r then
  /// turns by at most θ_max / 2 a waypoint); `given` otherwise.
  int waypoints(int given) const;

  /// Each route fitted to the decision control points of `problem` (one row each,
  /// dimension() columns), clamped to its bounds. For a Slope route the lateral offset is
  /// scaled so that the fitted waypoints' horizontal length is what the slope needs.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> fit(const Problem& problem) const;

  /// A route's polyline sampled at n points evenly spaced in arc length.
  static Points resample(const Points& route, int n);

  /// The blocked route must leave the line by more than this fraction of |ST|.
  static constexpr double kDetourTrigger = 0.15;
  /// The fitted Slope routes, one of each per side, are long enough that the climb or
  /// descent needs these fractions of the slope limit.
  static constexpr double kSlopeUses[] = {0.9, 0.65, 0.45, 0.3};
  /// The Slope seeds fly the lowest altitude profile that climbs and descends at the first
  /// of these fractions of the slope limits whose fit keeps the limits (their f2 is then as
  /// low as the route allows), else an even climb or descent.
  static constexpr double kProfileUses[] = {0.9, 0.7, 0.5};
  /// Decision control points per bend of a blocked route.
  static constexpr int kControlPerBend = 2;
  /// Waypoint spacing along a blocked route (metres) and the most waypoints it asks for.
  static constexpr double kRouteSpacing = 4.0;
  static constexpr int kMaxRouteWaypoints = 150;
  /// Loop routes: the least slope use they are drawn for, the margin their circle (and the
  /// widest bulge tried before them) keeps inside the map, and the decision control points
  /// they call for: kControlBase + kControlPerTurn a turn.
  static constexpr double kLoopUseMin = 0.6;
  static constexpr double kLoopMargin = 4.0;
  static constexpr int kControlBase = 4;
  static constexpr int kControlPerTurn = 6;

 private:
  Scenario scenario_;
  Need need_ = Need::None;
  std::vector<Points> routes_;
  std::vector<double> sides_;  // Slope routes: +1 left, −1 right of S→T
  std::vector<double> uses_;   // Slope routes: the fraction of the slope limit they use
  std::vector<int> turns_;     // Slope routes: loops made (0: a bulge)
  std::vector<double> radii_;  // Slope routes: the largest loop radius on their side
  double required_horizontal_ = 0.0;
  double detour_ = 0.0;
  int bends_ = 0;
};

}  // namespace hhpso
