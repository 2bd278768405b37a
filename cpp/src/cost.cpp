// The cost model (hhpso/cost.hpp): its construction, the checks of its inputs and the
// lead-in's turn. The broad phase is in cost_grid.cpp, the hot path in cost_kernels.cpp, the
// strict checks in cost_strict.cpp.
#include "hhpso/cost.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "cost_grid.hpp"
#include "cost_terms.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {

CostModel::CostModel(const Scenario& scenario)
    : scenario_(scenario),
      world_(scenario.no_fly_zones),
      segment_test_(scenario.no_fly_zones),
      clearance_test_(scenario.limits.collision_radius > 0 ? scenario.no_fly_zones : std::vector<NoFlyZone>{},
                      scenario.limits.collision_radius) {
  // A scenario built in code has not been through from_json: check it here, once.
  scenario_.validate();
  world_box_ = scenario_.bounds.world();
  grid_ = std::make_shared<const detail::BroadPhaseGrid>(scenario_);
}

void check_waypoints(const Points& waypoints, const WorldBox& box) {
  if (waypoints.rows() < 2)
    throw InvalidInput("waypoints must hold at least 2 points, got " + std::to_string(waypoints.rows()));
  if (waypoints.rows() > Limits::kMaxWaypoints)
    throw InvalidInput("waypoints must hold at most " + std::to_string(Limits::kMaxWaypoints) + " points, got " +
                       std::to_string(waypoints.rows()));
  for (Eigen::Index i = 0; i < waypoints.rows(); ++i) {
    if (!waypoints.row(i).allFinite())
      throw InvalidInput("waypoints[" + std::to_string(i) + "] must be finite numbers");
    // Inside the world box nothing of the model can overflow (Limits).
    if (!box.contains(waypoints(i, 0), waypoints(i, 1), waypoints(i, 2)))
      throw InvalidInput("waypoints[" + std::to_string(i) + "] (" + std::to_string(waypoints(i, 0)) + ", " +
                         std::to_string(waypoints(i, 1)) + ", " + std::to_string(waypoints(i, 2)) +
                         ") is outside the world box " + box.describe());
  }
}

void CostModel::check_waypoints(const Points& waypoints) const { hhpso::check_waypoints(waypoints, world_box_); }

Eigen::Vector2d CostModel::lead_in_heading(const Points& lead_in, const Vector3& first) {
  // Walk back from `first` to the latest lead-in point horizontally apart from the one after
  // it: a lead-in ending at the start (the previous plan's goal) still gives its heading.
  Eigen::Vector2d next(first.x(), first.y());
  for (Eigen::Index i = lead_in.rows() - 1; i >= 0; --i) {
    const Eigen::Vector2d p(lead_in(i, 0), lead_in(i, 1));
    const Eigen::Vector2d d = next - p;
    if (d.x() != 0.0 || d.y() != 0.0) return d;
    next = p;
  }
  return Eigen::Vector2d::Zero();
}

void CostModel::add_lead_in_turn(const double* w, int n, const Eigen::Vector2d& heading, Evaluation& e) const {
  double theta = 0.0;
  if (n >= 2) {
    // As in evaluate(): eq. 12's angle as atan2(|a×b|, a·b); a leg without horizontal
    // length turns by 0.
    const double dx = w[3] - w[0], dy = w[4] - w[1];
    const bool moves = dx != 0.0 || dy != 0.0, headed = heading.x() != 0.0 || heading.y() != 0.0;
    if (moves && headed)
      theta = std::atan2(std::abs(heading.x() * dy - heading.y() * dx), heading.x() * dx + heading.y() * dy);
  }
  const int interior = std::max(0, n - 2);
  const VehicleLimits& limits = scenario_.limits;
  e.f5_smoothness = (e.f5_smoothness * interior + theta) / (interior + 1);
  e.g3_turn = std::max(e.g3_turn, theta - limits.theta_max);
  detail::combine_terms(scenario_, e);
  e.strict_success = e.strict_success && e.conditions_met() == 5;
}

void CostModel::check_lead_in(const Points& lead_in) const {
  if (lead_in.rows() > Limits::kMaxLeadIn)
    throw InvalidInput("lead_in must hold at most " + std::to_string(Limits::kMaxLeadIn) + " points, got " +
                       std::to_string(lead_in.rows()));
  for (Eigen::Index i = 0; i < lead_in.rows(); ++i) {
    if (!lead_in.row(i).allFinite()) throw InvalidInput("lead_in[" + std::to_string(i) + "] must be finite numbers");
    if (!world_box_.contains(lead_in(i, 0), lead_in(i, 1), lead_in(i, 2)))
      throw InvalidInput("lead_in[" + std::to_string(i) + "] (" + std::to_string(lead_in(i, 0)) + ", " +
                         std::to_string(lead_in(i, 1)) + ", " + std::to_string(lead_in(i, 2)) +
                         ") is outside the world box " + world_box_.describe());
  }
}

Evaluation CostModel::evaluate(const Points& waypoints, const Points& lead_in) const {
  check_lead_in(lead_in);
  Evaluation e = evaluate(waypoints);
  if (lead_in.rows() > 0) {
    const Vector3 first = waypoints.row(0).transpose();
    add_lead_in_turn(waypoints.data(), static_cast<int>(waypoints.rows()), lead_in_heading(lead_in, first), e);
  }
  return e;
}

}  // namespace hhpso
