#include "route_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "hhpso/no_fly_zone.hpp"

namespace hhpso::detail {

namespace {

/// Grid cell (metres) and the largest grid: larger maps get coarser cells.
constexpr double kCell = 1.0;
constexpr double kMaxCells = 120000.0;
/// The route keeps at least kMinClearance from every zone (cell centres) and pays for
/// coming closer than kNearRange: a step there costs up to 1 + kNearCost times its length,
/// so the route takes the middle of a gap and keeps off the zones where it has room.
constexpr double kMinClearance = 0.5;
constexpr double kNearRange = 4.0;
constexpr double kNearCost = 4.0;
/// A vertex of the shortened route that turns by more than this is a bend (radians).
constexpr double kBendAngle = 20.0 * 3.14159265358979323846 / 180.0;

/// Horizontal distance from p to a zone's footprint (negative or 0 inside).
double footprint_distance(const NoFlyZone& zone, const Eigen::Vector2d& p) {
  if (zone.shape() == NoFlyZone::Shape::Cylinder) return (p - zone.center()).norm() - zone.radius();
  const Eigen::MatrixX2d& v = zone.vertices();  // counter-clockwise
  const Eigen::Index k = v.rows();
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Vector2d a = v.row(i).transpose(), b = v.row((i + 1) % k).transpose();
    const Eigen::Vector2d ab = b - a, ap = p - a;
    if (ab.x() * ap.y() - ab.y() * ap.x() < 0) inside = false;  // right of a CCW edge
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (ap - t * ab).norm());
  }
  return inside ? -best : best;
}

/// A zone the path cannot fly over nor under: it reaches the ceiling and comes down to the
/// lower of the start's and goal's altitudes.
bool ground_to_sky(const NoFlyZone& zone, const Scenario& s) {
  return zone.z_max() >= s.bounds.z_max && zone.z_min() <= std::min(s.start.z(), s.goal.z());
}

/// The map as a grid of cells with each cell's distance to the nearest ground-to-sky zone,
/// A* on it and line-of-sight tests.
class Grid {
 public:
  explicit Grid(const Scenario& s) : s_(&s) {
    const MapBounds& b = s.bounds;
    const double w = b.x_max - b.x_min, h = b.y_max - b.y_min;
    cell_ = std::max(kCell, std::sqrt(w * h / kMaxCells));
    nx_ = static_cast<int>(std::ceil(w / cell_)) + 1;
    ny_ = static_cast<int>(std::ceil(h / cell_)) + 1;
    const double inf = std::numeric_limits<double>::infinity();
    clearance_.assign(static_cast<std::size_t>(nx_) * ny_, inf);
    // Exact distances near the zones (within kNearRange + a cell of their footprints).
    const double reach = kNearRange + cell_;
    for (const NoFlyZone& z : s.no_fly_zones) {
      if (!ground_to_sky(z, s)) continue;
      const int i0 = std::max(0, index_x(z.lower().x() - reach) - 1);
      const int i1 = std::min(nx_ - 1, index_x(z.upper().x() + reach) + 1);
      const int j0 = std::max(0, index_y(z.lower().y() - reach) - 1);
      const int j1 = std::min(ny_ - 1, index_y(z.upper().y() + reach) + 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          double& c = clearance_[at(i, j)];
          c = std::min(c, std::max(footprint_distance(z, centre(i, j)), 0.0));
        }
    }
  }

  double cell() const { return cell_; }
  bool free(int c) const { return clearance_[c] >= kMinClearance + 0.5 * cell_; }

  /// Lowest clearance along the segment a→b (sampled at a quarter cell), the cells at a
  /// and b themselves left out.
  double clearance_along(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int ia = cell_of(a), ib = cell_of(b);
    const double len = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.25 * cell_))));
    double low = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= steps; ++k) {
      const int c = cell_of(a + (b - a) * (static_cast<double>(k) / steps));
      if (c != ia && c != ib) low = std::min(low, clearance_[c]);
    }
    return low;
  }
  bool clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    return clearance_along(a, b) >= kMinClearance + 0.5 * cell_;
  }

  /// Cheapest 8-connected path of cell centres from a's cell to b's cell (empty if none),
  /// a and b themselves as its ends: steps cost their length, more near the zones.
  /// Diagonal steps need both side cells free.
  std::vector<Eigen::Vector2d> cheapest(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int start = cell_of(a), goal = cell_of(b);
    const std::size_t cells = clearance_.size();
    std::vector<double> g(cells, std::numeric_limits<double>::infinity());
    std::vector<int> parent(cells, -1);
    std::vector<char> closed(cells, 0);
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    const int gi = goal % nx_, gj = goal / nx_;
    auto heuristic = [&](int c) {  // octile distance: a step costs at least its length
      const double dx = std::abs(c % nx_ - gi), dy = std::abs(c / nx_ - gj);
      return cell_ * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
    };
    auto weight = [&](int c) { return 1.0 + kNearCost * std::max(0.0, 1.0 - clearance_[c] / kNearRange); };
    g[start] = 0;
    open.emplace(heuristic(start), start);
    while (!open.empty()) {
      const int c = open.top().second;
      open.pop();
      if (closed[c]) continue;
      closed[c] = 1;
      if (c == goal) break;
      const int ci = c % nx_, cj = c / nx_;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          const int i = ci + di, j = cj + dj;
          if (i < 0 || j < 0 || i >= nx_ || j >= ny_) continue;
          const int n = at(i, j);
          if (closed[n] || (!free(n) && n != goal)) continue;
          if (di != 0 && dj != 0 && (!free(at(ci + di, cj)) || !free(at(ci, cj + dj)))) continue;
          const double step = ((di != 0 && dj != 0) ? std::sqrt(2.0) : 1.0) * cell_ * weight(n);
          if (g[c] + step < g[n]) {
            g[n] = g[c] + step;
            parent[n] = c;
            open.emplace(g[n] + heuristic(n), n);
          }
        }
    }
    if (!closed[goal]) return {};
    std::vector<Eigen::Vector2d> path;
    for (int c = goal; c != start; c = parent[c]) path.push_back(centre(c % nx_, c / nx_));
    path.push_back(a);
    std::reverse(path.begin(), path.end());
    path.back() = b;
    return path;
  }

  /// The path shortened by line of sight: from each kept vertex straight to the farthest
  /// later vertex it sees with no less clearance than the path had in between (so the
  /// shortening does not pull the route out of a gap's middle onto its edge).
  std::vector<Eigen::Vector2d> shorten(const std::vector<Eigen::Vector2d>& path) const {
    std::vector<Eigen::Vector2d> out;
    if (path.empty()) return out;
    const std::size_t n = path.size();
    std::vector<double> own(n);
    for (std::size_t k = 0; k < n; ++k) own[k] = clearance_[cell_of(path[k])];
    std::size_t i = 0;
    out.push_back(path[0]);
    std::vector<double> low(n);  // low[j]: the path's lowest clearance strictly between i and j
    while (i + 1 < n) {
      low[i + 1] = std::numeric_limits<double>::infinity();
      for (std::size_t k = i + 2; k < n; ++k) low[k] = std::min(low[k - 1], own[k - 1]);
      std::size_t j = n - 1;
      for (; j > i + 1; --j) {
        const double need = std::min(low[j], kNearRange);
        if (clearance_along(path[i], path[j]) >= std::max(need, kMinClearance + 0.5 * cell_) - 1e-9) break;
      }
      out.push_back(path[j]);
      i = j;
    }
    return out;
  }

 private:
  int index_x(double x) const { return static_cast<int>(std::lround((x - s_->bounds.x_min) / cell_)); }
  int index_y(double y) const { return static_cast<int>(std::lround((y - s_->bounds.y_min) / cell_)); }
  int at(int i, int j) const { return j * nx_ + i; }
  int cell_of(const Eigen::Vector2d& p) const {
    return at(std::clamp(index_x(p.x()), 0, nx_ - 1), std::clamp(index_y(p.y()), 0, ny_ - 1));
  }
  Eigen::Vector2d centre(int i, int j) const { return {s_->bounds.x_min + i * cell_, s_->bounds.y_min + j * cell_}; }

  const Scenario* s_;
  double cell_ = kCell;
  int nx_ = 0, ny_ = 0;
  std::vector<double> clearance_;  // metres to the nearest ground-to-sky zone (capped: inf)
};

/// A generous estimate, without a grid, of how far a route must leave the straight line to
/// get round the ground-to-sky zones: zones whose circumcircles come closer than two
/// minimum clearances are one cluster (taken as impassable between them), and a cluster
/// near the line is passed on its narrower side, kNearRange beyond its extent across the
/// line (circumcircles overstate the extents). Where even this stays below the trigger, as
/// on the paper's scenarios, whose small zones are passed close to the line, the grid
/// search is skipped.
double detour_bound(const Scenario& s) {
  std::vector<const NoFlyZone*> zones;
  for (const NoFlyZone& z : s.no_fly_zones)
    if (ground_to_sky(z, s)) zones.push_back(&z);
  const std::size_t n = zones.size();
  std::vector<std::size_t> root(n);
  for (std::size_t i = 0; i < n; ++i) root[i] = i;
  auto find = [&](std::size_t i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  const double join = 2.0 * (kMinClearance + kCell);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double gap =
          (zones[i]->center() - zones[j]->center()).norm() - zones[i]->circumradius() - zones[j]->circumradius();
      if (gap < join) root[find(i)] = find(j);
    }
  const Eigen::Vector2d a = s.start.head<2>(), b = s.goal.head<2>();
  const double length = (b - a).norm();
  const Eigen::Vector2d u = (b - a) / length, normal(-u.y(), u.x());
  // Per cluster: its extent across the line (lo, hi) and whether it comes near the segment.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> lo(n, inf), hi(n, -inf);
  std::vector<char> near(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c = find(i);
    const Eigen::Vector2d d = zones[i]->center() - a;
    const double r = zones[i]->circumradius();
    const double across = normal.dot(d), along = std::clamp(u.dot(d), 0.0, length);
    lo[c] = std::min(lo[c], across - r);
    hi[c] = std::max(hi[c], across + r);
    if ((d - along * u).norm() < r + kNearRange) near[c] = 1;
  }
  double bound = 0.0;
  for (std::size_t c = 0; c < n; ++c)
    if (near[c]) bound = std::max(bound, std::min(std::max(hi[c], 0.0), std::max(-lo[c], 0.0)) + kNearRange);
  return bound;
}

}  // namespace

GridRoute blocked_route(const Scenario& s, double min_detour) {
  // Only if going round the zones near the line may need a wide detour.
  if (detour_bound(s) <= min_detour) return {};
  const Eigen::Vector2d a = s.start.head<2>(), b = s.goal.head<2>();
  const Grid grid(s);
  if (grid.clearance_along(a, b) >= kNearRange) return {};
  const std::vector<Eigen::Vector2d> path = grid.cheapest(a, b);
  if (path.empty()) return {};
  return {grid.shorten(path), grid.cell()};
}

/// Vertices of a polyline that turn by more than kBendAngle.
int count_bends(const std::vector<Eigen::Vector2d>& p) {
  int bends = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    const Eigen::Vector2d u = p[k] - p[k - 1], v = p[k + 1] - p[k];
    const double c = u.dot(v) / std::max(u.norm() * v.norm(), 1e-12);
    if (std::acos(std::clamp(c, -1.0, 1.0)) > kBendAngle) ++bends;
  }
  return bends;
}

}  // namespace hhpso::detail
