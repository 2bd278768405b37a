#include "hhpso/cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {
namespace {

/// Slope of a segment with (almost) no horizontal extent: Δz divided by this floor, which
/// keeps it finite, steep, and of the sign of Δz (docs/model.md, eq. 17).
constexpr double kMinHorizontal = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool circle_meets_rect(double cx, double cy, double r, double x0, double y0, double x1, double y1) {
  const double dx = cx < x0 ? x0 - cx : cx > x1 ? cx - x1 : 0.0;
  const double dy = cy < y0 ? y0 - cy : cy > y1 ? cy - y1 : 0.0;
  return dx * dx + dy * dy <= r * r;
}

}  // namespace

CostModel::CostModel(const Scenario& scenario) : scenario_(scenario), world_(scenario.no_fly_zones) {
  // A scenario built in code has not been through from_json: check it here, once.
  scenario_.validate();
  world_box_ = scenario_.bounds.world();
  for (const Radar& r : scenario_.radars)
    radar_data_.insert(radar_data_.end(), {r.position.x(), r.position.y(), r.position.z(), r.range * r.range});
  for (const Missile& m : scenario_.missiles)
    missile_data_.insert(missile_data_.end(), {m.position.x(), m.position.y(), m.position.z(), m.range * m.range});
  build_grid();
}

void CostModel::build_grid() {
  // The grid covers everything a hazard can reach, so a point outside it meets none.
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  auto grow = [&](double lx, double ly, double hx, double hy) {
    x0 = std::min(x0, lx), y0 = std::min(y0, ly), x1 = std::max(x1, hx), y1 = std::max(y1, hy);
  };
  for (const Radar& r : scenario_.radars)
    grow(r.position.x() - r.range, r.position.y() - r.range, r.position.x() + r.range, r.position.y() + r.range);
  for (const Missile& m : scenario_.missiles)
    grow(m.position.x() - m.range, m.position.y() - m.range, m.position.x() + m.range, m.position.y() + m.range);
  for (const NoFlyZone& z : scenario_.no_fly_zones) grow(z.lower().x(), z.lower().y(), z.upper().x(), z.upper().y());
  if (!(x1 >= x0)) {  // no hazards at all
    gnx_ = gny_ = 1;
    gx0_ = gy0_ = 0;
    cell_size_ = 1;
    cells_.assign(1, Cell{});
    items_.clear();
    outside_ = true;
    return;
  }
  outside_ = false;
  // About 16 cells across the larger side: a 10 m threat on the paper's 100 m map then
  // touches ~16 cells, and a waypoint is tested against a handful of hazards, not all.
  const double extent = std::max({x1 - x0, y1 - y0, 1e-6});
  cell_size_ = extent / 16.0;
  gx0_ = x0;
  gy0_ = y0;
  gnx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_size_)));
  gny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_size_)));
  gx1_ = x1;
  gy1_ = y1;
  std::vector<std::vector<Item>> lists(static_cast<std::size_t>(gnx_) * gny_);
  auto add_disc = [&](int kind, int index, double cx, double cy, double r) {
    for (int cyi = 0; cyi < gny_; ++cyi)
      for (int cxi = 0; cxi < gnx_; ++cxi) {
        const double rx0 = gx0_ + cxi * cell_size_, ry0 = gy0_ + cyi * cell_size_;
        if (circle_meets_rect(cx, cy, r, rx0, ry0, rx0 + cell_size_, ry0 + cell_size_))
          lists[cyi * gnx_ + cxi].push_back({kind, index});
      }
  };
  for (std::size_t i = 0; i < scenario_.radars.size(); ++i)
    add_disc(kRadar, static_cast<int>(i), scenario_.radars[i].position.x(), scenario_.radars[i].position.y(),
             scenario_.radars[i].range);
  for (std::size_t i = 0; i < scenario_.missiles.size(); ++i)
    add_disc(kMissile, static_cast<int>(i), scenario_.missiles[i].position.x(), scenario_.missiles[i].position.y(),
             scenario_.missiles[i].range);
  for (std::size_t i = 0; i < scenario_.no_fly_zones.size(); ++i) {
    const NoFlyZone& z = scenario_.no_fly_zones[i];
    for (int cyi = 0; cyi < gny_; ++cyi)
      for (int cxi = 0; cxi < gnx_; ++cxi) {
        const double rx0 = gx0_ + cxi * cell_size_, ry0 = gy0_ + cyi * cell_size_;
        if (z.lower().x() <= rx0 + cell_size_ && z.upper().x() >= rx0 && z.lower().y() <= ry0 + cell_size_ &&
            z.upper().y() >= ry0)
          lists[cyi * gnx_ + cxi].push_back({kZone, static_cast<int>(i)});
      }
  }
  cells_.resize(lists.size());
  items_.clear();
  for (std::size_t c = 0; c < lists.size(); ++c) {
    cells_[c].begin = static_cast<int>(items_.size());
    items_.insert(items_.end(), lists[c].begin(), lists[c].end());
    cells_[c].end = static_cast<int>(items_.size());
  }
}

int CostModel::cell_of(double x, double y) const {
  if (outside_ || !(x >= gx0_ && x <= gx1_ && y >= gy0_ && y <= gy1_)) return -1;
  const int cx = std::min(gnx_ - 1, static_cast<int>((x - gx0_) / cell_size_));
  const int cy = std::min(gny_ - 1, static_cast<int>((y - gy0_) / cell_size_));
  return cy * gnx_ + cx;
}

void CostModel::evaluate(const double* w, int n, Evaluation& e) const {
  const Terrain& terrain = scenario_.terrain;
  const VehicleLimits& limits = scenario_.limits;
  const RadarModel& radar_model = scenario_.radar_model;

  // Segments 0..n-2: length, climb/glide slopes, and the turn at each segment's start.
  double length = 0.0, g1 = -kInf, g2 = -kInf, turn_sum = 0.0, turn_max = 0.0;
  double pdx = 0.0, pdy = 0.0, ph = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const double* a = w + 3 * i;
    const double dx = a[3] - a[0], dy = a[4] - a[1], dz = a[5] - a[2];
    const double h2 = dx * dx + dy * dy;
    const double h = std::sqrt(h2);
    length += std::sqrt(h2 + dz * dz);
    const double slope = dz / std::max(h, kMinHorizontal);
    g1 = std::max(g1, slope - limits.max_climb(a[2]));
    g2 = std::max(g2, limits.min_glide(a[2]) - slope);
    if (i > 0) {
      // Horizontal turning angle at waypoint i (eq. 12): arccos(a·b / |a||b|), computed as
      // atan2(|a×b|, a·b), the same angle without arccos's cancellation near 0 and π (a
      // straight path gives exactly 0). A zero-length leg turns by 0.
      double theta = 0.0;
      if (ph > 0.0 && h > 0.0) theta = std::atan2(std::abs(pdx * dy - pdy * dx), pdx * dx + pdy * dy);
      turn_sum += theta;
      turn_max = std::max(turn_max, theta);
    }
    pdx = dx, pdy = dy, ph = h;
  }
  const double* first = w;
  const double* last = w + 3 * (n - 1);
  const double direct = std::sqrt((last[0] - first[0]) * (last[0] - first[0]) + (last[1] - first[1]) * (last[1] - first[1]) +
                                  (last[2] - first[2]) * (last[2] - first[2]));

  // Interior waypoints 1..n-2: altitude, threats, zones.
  double altitude = 0.0, radar = 0.0, missile = 0.0, min_clearance = kInf;
  int in_zones = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double x = w[3 * i], y = w[3 * i + 1], z = w[3 * i + 2];
    const double clearance = z - terrain.height(x, y);
    altitude += std::max(0.0, clearance);
    min_clearance = std::min(min_clearance, clearance);
    const int cell = cell_of(x, y);
    if (cell < 0) continue;
    bool counted = false;
    for (int k = cells_[cell].begin; k < cells_[cell].end; ++k) {
      const Item item = items_[k];
      if (item.kind == kZone) {
        if (!counted && scenario_.no_fly_zones[item.index].contains(Vector3(x, y, z))) {
          ++in_zones;
          counted = true;
        }
        continue;
      }
      const double* site = (item.kind == kRadar ? radar_data_.data() : missile_data_.data()) + 4 * item.index;
      const double sx = x - site[0], sy = y - site[1], sz = z - site[2];
      const double d2 = sx * sx + sy * sy + sz * sz;
      if (d2 > site[3]) continue;
      if (item.kind == kRadar) {
        const double ratio = d2 * d2 / radar_model.sigma;
        const double term = radar_model.zeta1 == 1.0 ? ratio : std::pow(ratio, radar_model.zeta1);
        radar += 1.0 / (1.0 + radar_model.zeta2 * term);
      } else {
        const double r4 = site[3] * site[3];
        missile += r4 / (r4 + d2 * d2);
      }
    }
  }
  if (n <= 2) {
    // No interior waypoint: the altitude condition falls back to the end points.
    min_clearance = std::min(first[2] - terrain.height(first[0], first[1]), last[2] - terrain.height(last[0], last[1]));
  }

  const int interior = std::max(0, n - 2);
  e.f1_length = direct > 0.0 ? length / direct : length;
  e.f2_altitude = altitude / n;
  e.f3_radar = radar;
  e.f4_missile = missile;
  e.f5_smoothness = interior > 0 ? turn_sum / interior : 0.0;
  e.g1_climb = g1;
  e.g2_glide = g2;
  e.g3_turn = turn_max - limits.theta_max;
  e.g4_altitude = limits.h_safe - min_clearance;
  e.h1_nfz = in_zones;
  const auto sq = [](double g) { return g > 0.0 ? g * g : 0.0; };
  e.constraint_value = sq(e.g1_climb) + sq(e.g2_glide) + sq(e.g3_turn) + sq(e.g4_altitude) + e.h1_nfz;
  const auto& wt = scenario_.weights;
  e.objective = wt[0] * e.f1_length + wt[1] * e.f2_altitude + wt[2] * e.f3_radar + wt[3] * e.f4_missile +
                wt[4] * e.f5_smoothness;
  e.success = e.constraint_value <= kSuccessMaxConstraintValue && e.conditions_met() >= kSuccessMinConditions;
  e.strict_success = false;
  e.first_segment_in_nfz = -1;
  e.min_polyline_clearance = std::numeric_limits<double>::quiet_NaN();  // not checked here
}

void CostModel::check_waypoints(const Points& waypoints) const {
  if (waypoints.rows() < 2)
    throw InvalidInput("waypoints must hold at least 2 points, got " + std::to_string(waypoints.rows()));
  if (waypoints.rows() > Limits::kMaxWaypoints)
    throw InvalidInput("waypoints must hold at most " + std::to_string(Limits::kMaxWaypoints) + " points, got " +
                       std::to_string(waypoints.rows()));
  for (Eigen::Index i = 0; i < waypoints.rows(); ++i) {
    if (!waypoints.row(i).allFinite())
      throw InvalidInput("waypoints[" + std::to_string(i) + "] must be finite numbers");
    // Inside the world box nothing of the model can overflow (Limits).
    if (!world_box_.contains(waypoints(i, 0), waypoints(i, 1), waypoints(i, 2)))
      throw InvalidInput("waypoints[" + std::to_string(i) + "] (" + std::to_string(waypoints(i, 0)) + ", " +
                         std::to_string(waypoints(i, 1)) + ", " + std::to_string(waypoints(i, 2)) +
                         ") is outside the world box " + world_box_.describe());
  }
}

bool CostModel::polyline_clear(const Points& waypoints, Evaluation& out) const {
  check_waypoints(waypoints);
  out.first_segment_in_nfz = world_.first_segment_hit(waypoints);
  const double lowest = scenario_.terrain.min_clearance_along(waypoints.data(), static_cast<int>(waypoints.rows()));
  out.min_polyline_clearance = lowest;
  return out.first_segment_in_nfz < 0 && lowest >= scenario_.limits.h_safe;
}

Evaluation CostModel::evaluate(const Points& waypoints) const {
  check_waypoints(waypoints);
  Evaluation e;
  evaluate(waypoints.data(), static_cast<int>(waypoints.rows()), e);
  const bool clear = polyline_clear(waypoints, e);
  e.strict_success = e.conditions_met() == 5 && clear;
  return e;
}

}  // namespace hhpso

namespace hhpso {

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
  const auto sq = [](double g) { return g > 0.0 ? g * g : 0.0; };
  e.constraint_value = sq(e.g1_climb) + sq(e.g2_glide) + sq(e.g3_turn) + sq(e.g4_altitude) + e.h1_nfz;
  const auto& wt = scenario_.weights;
  e.objective = wt[0] * e.f1_length + wt[1] * e.f2_altitude + wt[2] * e.f3_radar + wt[3] * e.f4_missile +
                wt[4] * e.f5_smoothness;
  e.success = e.constraint_value <= kSuccessMaxConstraintValue && e.conditions_met() >= kSuccessMinConditions;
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
