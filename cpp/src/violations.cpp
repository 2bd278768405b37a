#include "hhpso/violations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hhpso/zone_clearance.hpp"

namespace hhpso {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The hot-path evaluation of the k points at p (row-major k × 3).
Evaluation evaluate_points(const CostModel& model, const double* p, int k) {
  Evaluation e;
  model.evaluate(p, k, e);
  return e;
}

/// The model's g4 of the single point p: the evaluation of the path p, p, p, whose one
/// interior waypoint is p (no length, no turn), is H_safe − (z − Map(x, y)) as the model
/// computes it for an interior waypoint.
Evaluation evaluate_point(const CostModel& model, const double* p) {
  const double three[9] = {p[0], p[1], p[2], p[0], p[1], p[2], p[0], p[1], p[2]};
  return evaluate_points(model, three, 3);
}

}  // namespace

std::string violation_kind_name(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::Climb: return "climb";
    case ViolationKind::Glide: return "glide";
    case ViolationKind::Turn: return "turn";
    case ViolationKind::Altitude: return "altitude";
    case ViolationKind::ZoneWaypoint: return "zone_waypoint";
    case ViolationKind::ZoneSegment: return "zone_segment";
    case ViolationKind::TerrainSegment: return "terrain_segment";
    case ViolationKind::StartClearance: return "start_clearance";
    case ViolationKind::GoalClearance: return "goal_clearance";
    case ViolationKind::ClimbDistance: return "climb_distance";
    case ViolationKind::GlideDistance: return "glide_distance";
    case ViolationKind::StartZoneClearance: return "start_zone_clearance";
    case ViolationKind::GoalZoneClearance: return "goal_zone_clearance";
  }
  return "unknown";
}

ConstraintTerms constraint_terms(const CostModel& model, const Points& waypoints, const Points& lead_in) {
  model.check_waypoints(waypoints);
  model.check_lead_in(lead_in);
  const Scenario& s = model.scenario();
  const int n = static_cast<int>(waypoints.rows());
  const double* w = waypoints.data();
  ConstraintTerms t;
  t.h_safe = s.limits.terrain_clearance();
  t.theta_max = s.limits.theta_max;
  t.climb.resize(n - 1), t.glide.resize(n - 1), t.climb_limit.resize(n - 1), t.glide_limit.resize(n - 1);
  t.segment_clearance.resize(n - 1);
  t.turn = Eigen::VectorXd::Constant(n, kNaN);
  t.altitude.resize(n), t.clearance.resize(n);
  t.zone = Eigen::VectorXi::Constant(n, -1);
  t.zone_segments.assign(s.no_fly_zones.size(), {});
  t.zone_waypoints.assign(s.no_fly_zones.size(), {});
  t.zone_source = zone_sources(s.no_fly_zones);
  // Each term is the model's evaluation of the waypoints it depends on: a segment's slopes
  // of the path of its two ends, a turn of the waypoint and its neighbours (docs/model.md,
  // eq. 12–19), so the largest of them is the model's g to the last bit.
  for (int i = 0; i + 1 < n; ++i) {
    const Evaluation e = evaluate_points(model, w + 3 * i, 2);
    t.climb[i] = e.g1_climb;
    t.glide[i] = e.g2_glide;
    t.climb_limit[i] = s.limits.max_climb(w[3 * i + 2]);
    t.glide_limit[i] = s.limits.min_glide(w[3 * i + 2]);
    const Vector3 a = waypoints.row(i).transpose(), b = waypoints.row(i + 1).transpose();
    t.segment_clearance[i] = s.terrain.min_clearance_along(a, b);
    for (std::size_t k = 0; k < s.no_fly_zones.size(); ++k)
      if (model.segment_in_zone(static_cast<int>(k), a, b)) t.zone_segments[k].push_back(i);
  }
  for (int i = 1; i + 1 < n; ++i) t.turn[i] = evaluate_points(model, w + 3 * (i - 1), 3).g3_turn;
  if (lead_in.rows() > 0) {  // the turn at the start after the lead-in (CostModel::add_lead_in_turn)
    Evaluation e = evaluate_points(model, w, 2);
    model.add_lead_in_turn(w, 2, CostModel::lead_in_heading(lead_in, waypoints.row(0).transpose()), e);
    t.turn[0] = e.g3_turn;
  }
  for (int i = 0; i < n; ++i) {
    t.altitude[i] = evaluate_point(model, w + 3 * i).g4_altitude;
    t.clearance[i] = w[3 * i + 2] - s.terrain.height(w[3 * i], w[3 * i + 1]);
    const Vector3 p = waypoints.row(i).transpose();
    for (std::size_t k = s.no_fly_zones.size(); k-- > 0;)
      if (s.no_fly_zones[k].contains(p)) {
        t.zone[i] = static_cast<int>(k);  // the lowest index last
        t.zone_waypoints[k].push_back(i);
      }
  }
  return t;
}

std::vector<Violation> violations(const ConstraintTerms& t) {
  std::vector<Violation> out;
  const int n = static_cast<int>(t.altitude.size());
  for (int i = 0; i + 1 < n; ++i)
    if (t.climb[i] > 0)
      out.push_back({ViolationKind::Climb, i, -1, t.climb[i], t.climb[i] + t.climb_limit[i], t.climb_limit[i]});
  for (int i = 0; i + 1 < n; ++i)
    if (t.glide[i] > 0)
      out.push_back({ViolationKind::Glide, i, -1, t.glide[i], t.glide_limit[i] - t.glide[i], t.glide_limit[i]});
  for (int i = 0; i < n; ++i)
    if (t.turn[i] > 0) out.push_back({ViolationKind::Turn, i, -1, t.turn[i], t.turn[i] + t.theta_max, t.theta_max});
  // g4 sees the interior waypoints; a path of two has none and falls back to its ends.
  const int first = n > 2 ? 1 : 0, last = n > 2 ? n - 2 : n - 1;
  for (int i = first; i <= last; ++i)
    if (t.altitude[i] > 0)
      out.push_back({ViolationKind::Altitude, i, -1, t.altitude[i], t.h_safe - t.altitude[i], t.h_safe});
  // Zones by the index the scenario file gives them: the pieces of a non-convex polygon are
  // one zone there (zone_sources), named once.
  const auto source = [&](std::size_t k) { return k < t.zone_source.size() ? t.zone_source[k] : static_cast<int>(k); };
  for (int i = 1; i + 1 < n; ++i)
    if (t.zone[i] >= 0)
      out.push_back({ViolationKind::ZoneWaypoint, i, source(static_cast<std::size_t>(t.zone[i])), 1.0, kNaN, kNaN});
  for (int i = 0; i + 1 < n; ++i)
    for (std::size_t k = 0; k < t.zone_segments.size(); ++k)
      if (std::binary_search(t.zone_segments[k].begin(), t.zone_segments[k].end(), i)) {
        const int zone = source(k);
        if (!out.empty() && out.back().kind == ViolationKind::ZoneSegment && out.back().index == i &&
            out.back().zone == zone)
          continue;  // another piece of the same polygon
        out.push_back({ViolationKind::ZoneSegment, i, zone, 1.0, kNaN, kNaN});
      }
  for (int i = 0; i + 1 < n; ++i)
    if (!(t.segment_clearance[i] >= t.h_safe))  // as the strict check: NaN fails
      out.push_back(
          {ViolationKind::TerrainSegment, i, -1, t.h_safe - t.segment_clearance[i], t.segment_clearance[i], t.h_safe});
  return out;
}

std::vector<Violation> violations(const CostModel& model, const Points& waypoints, const Points& lead_in) {
  return violations(constraint_terms(model, waypoints, lead_in));
}

std::vector<Violation> world_violations(const CostModel& model) {
  const Scenario& s = model.scenario();
  const VehicleLimits& lim = s.limits;
  std::vector<Violation> out;
  const std::pair<ViolationKind, const Vector3*> ends[2] = {{ViolationKind::StartClearance, &s.start},
                                                            {ViolationKind::GoalClearance, &s.goal}};
  for (const auto& [kind, p] : ends) {
    const double g4 = evaluate_point(model, p->data()).g4_altitude;
    if (g4 > 0) out.push_back({kind, -1, -1, g4, lim.terrain_clearance() - g4, lim.terrain_clearance()});
  }
  // An end within the collision radius of a zone: every path's first or last segment fails
  // the strict zone check (distance <= r). One violation a zone of the file, at its nearest
  // piece.
  const double r = lim.collision_radius;
  const std::vector<int> sources = zone_sources(s.no_fly_zones);
  const std::pair<ViolationKind, const Vector3*> near[2] = {{ViolationKind::StartZoneClearance, &s.start},
                                                            {ViolationKind::GoalZoneClearance, &s.goal}};
  for (const auto& [kind, p] : near) {
    std::vector<Violation> found;  // by source zone, in the file's order
    for (std::size_t i = 0; i < s.no_fly_zones.size(); ++i) {
      const double d = zone_distance(s.no_fly_zones[i], *p);
      if (!(d <= r)) continue;
      if (!found.empty() && found.back().zone == sources[i]) {
        if (d < found.back().measured) found.back() = {kind, -1, sources[i], r - d, d, r};
      } else {
        found.push_back({kind, -1, sources[i], r - d, d, r});
      }
    }
    out.insert(out.end(), found.begin(), found.end());
  }
  // The straight horizontal distance S–T against the least the slope limits at the two ends'
  // altitudes need for the height difference (eq. 15–17).
  const double dz = s.goal.z() - s.start.z();
  const double distance = std::hypot(s.goal.x() - s.start.x(), s.goal.y() - s.start.y());
  const double z_low = std::min(s.start.z(), s.goal.z()), z_high = std::max(s.start.z(), s.goal.z());
  const double inf = std::numeric_limits<double>::infinity();
  if (dz > 0) {
    const double slope = std::min(lim.max_climb(z_low), lim.max_climb(z_high));
    const double need = slope > 0 ? dz / slope : inf;
    if (need > distance) out.push_back({ViolationKind::ClimbDistance, -1, -1, need - distance, distance, need});
  } else if (dz < 0) {
    const double slope = std::min(-lim.min_glide(z_low), -lim.min_glide(z_high));
    const double need = slope > 0 ? -dz / slope : inf;
    if (need > distance) out.push_back({ViolationKind::GlideDistance, -1, -1, need - distance, distance, need});
  }
  return out;
}

int worst_violation(const std::vector<Violation>& v) {
  // The largest term of CV (max(0, g)² for g1..g4, h1 for the zones; eq. 29), at the worst
  // instance of its kind; without one, the first strict failure (a zone, then the terrain).
  double best_term = 0.0;
  int best = -1;
  for (ViolationKind kind : {ViolationKind::Climb, ViolationKind::Glide, ViolationKind::Turn, ViolationKind::Altitude,
                             ViolationKind::ZoneWaypoint}) {
    int at = -1, count = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i].kind != kind) continue;
      ++count;
      if (at < 0 || v[i].value > v[static_cast<std::size_t>(at)].value) at = static_cast<int>(i);
    }
    if (at < 0) continue;
    const double g = v[static_cast<std::size_t>(at)].value;
    const double term = kind == ViolationKind::ZoneWaypoint ? count : g * g;
    if (term > best_term) best_term = term, best = at;
  }
  if (best >= 0) return best;
  for (ViolationKind kind : {ViolationKind::ZoneSegment, ViolationKind::TerrainSegment}) {
    int at = -1;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].kind == kind && (at < 0 || v[i].value > v[static_cast<std::size_t>(at)].value)) at = static_cast<int>(i);
    if (at >= 0) return at;
  }
  return -1;
}

}  // namespace hhpso
