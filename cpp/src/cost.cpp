#include "hhpso/cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {
namespace {

/// Slope of a segment with (almost) no horizontal extent: Δz divided by this floor, which
/// keeps it finite, steep, and of the sign of Δz (docs/model.md, eq. 17).
constexpr double kMinHorizontal = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The turning angle atan2(c, d) for c >= 0 (so in [0, π]), branch-free so that the batch
// loops vectorize: Cephes' arctangent (S. L. Moshier; also Go's math.Atan), which reduces
// t = c / |d| to |x| <= 0.66 (x = t, (t − 1)/(t + 1) or −1/t, each as one division of c and
// |d|) and uses atan x = x + x·z·P(z)/Q(z), z = x². Within a few ulp of std::atan2
// (tests/cpp/test_cost.cpp); several times cheaper than libm's correctly rounded atan2.
constexpr double kAtanP0 = -8.750608600031904122785e-01, kAtanP1 = -1.615753718733365076637e+01,
                 kAtanP2 = -7.500855792314704667340e+01, kAtanP3 = -1.228866684490136173410e+02,
                 kAtanP4 = -6.485021904942025371773e+01;
constexpr double kAtanQ0 = 2.485846490142306297962e+01, kAtanQ1 = 1.650270098316988542046e+02,
                 kAtanQ2 = 4.328810604912902668951e+02, kAtanQ3 = 4.853903996359136964868e+02,
                 kAtanQ4 = 1.945506571482613964425e+02;
constexpr double kTan3Pi8 = 2.41421356237309504880;     // tan(3π/8)
constexpr double kMoreBits = 6.123233995736765886130e-17;  // π/2 − double(π/2)
constexpr double kPi = 3.14159265358979323846, kPi2 = 1.57079632679489661923, kPi4 = 0.78539816339744830962;

inline double turn_angle(double c, double d) {
  const double ad = std::abs(d);
  const bool small = c <= 0.66 * ad;   // t <= 0.66: atan t
  const bool big = c > kTan3Pi8 * ad;  // t > tan(3π/8): π/2 + atan(−1/t)
  const double num = small ? c : big ? -ad : c - ad;  // else π/4 + atan((t − 1)/(t + 1))
  const double den = small ? ad : big ? c : c + ad;
  // c = d = 0 (only by underflow: both legs have length) gives 0, as atan2(0, 0) does.
  const double x = num / (den == 0.0 ? 1.0 : den);
  const double z = x * x;
  const double r = z * ((((kAtanP0 * z + kAtanP1) * z + kAtanP2) * z + kAtanP3) * z + kAtanP4) /
                   (((((z + kAtanQ0) * z + kAtanQ1) * z + kAtanQ2) * z + kAtanQ3) * z + kAtanQ4);
  const double offset = small ? 0.0 : big ? kPi2 : kPi4;
  const double more = small ? 0.0 : big ? kMoreBits : 0.5 * kMoreBits;
  const double a = offset + (x * r + x + more);
  return d < 0.0 ? kPi - a : a;
}

bool circle_meets_rect(double cx, double cy, double r, double x0, double y0, double x1, double y1) {
  const double dx = cx < x0 ? x0 - cx : cx > x1 ? cx - x1 : 0.0;
  const double dy = cy < y0 ? y0 - cy : cy > y1 ? cy - y1 : 0.0;
  return dx * dx + dy * dy <= r * r;
}

// How a zone's footprint meets the rectangle [x0, x1] × [y0, y1], decided with a margin: Covers
// when every point of the rectangle is inside by more than `margin`, Disjoint when every point
// is outside by more, else Partial. The margin (far above the rounding of the footprint test)
// makes NoFlyZone::contains_xy agree with Covers and Disjoint for every point of the cell,
// however it rounds.
enum class Overlap { Disjoint, Partial, Covers };

// Polygon edge i (vertex i to i + 1, as NoFlyZone::contains_xy takes it) against the corners
// of the rectangle [x0, x1] × [y0, y1]: the edge vector, the least and greatest cross product
// ex·(y − v_y) − ey·(x − v_x) over the corners, and `margin` as a cross product (`reach`).
// The cross product is linear in the point, so over the whole rectangle it lies between the
// corners' least and greatest.
struct EdgeSides {
  double ex, ey, reach, lowest, highest;
};
EdgeSides edge_sides(const Eigen::MatrixX2d& v, Eigen::Index i, double x0, double y0, double x1, double y1,
                     double margin) {
  const Eigen::Index j = i + 1 == v.rows() ? 0 : i + 1;
  EdgeSides e{v(j, 0) - v(i, 0), v(j, 1) - v(i, 1), 0.0, kInf, -kInf};
  e.reach = margin * std::sqrt(e.ex * e.ex + e.ey * e.ey);
  const double corners[4][2] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
  for (const auto& c : corners) {
    const double side = e.ex * (c[1] - v(i, 1)) - e.ey * (c[0] - v(i, 0));
    e.lowest = std::min(e.lowest, side), e.highest = std::max(e.highest, side);
  }
  return e;
}

Overlap footprint_overlap(const NoFlyZone& zone, double x0, double y0, double x1, double y1, double margin) {
  if (zone.shape() == NoFlyZone::Shape::Cylinder) {
    const double cx = zone.center().x(), cy = zone.center().y(), r = zone.radius();
    const double nx = std::max({x0 - cx, 0.0, cx - x1}), ny = std::max({y0 - cy, 0.0, cy - y1});
    if (nx * nx + ny * ny > (r + margin) * (r + margin)) return Overlap::Disjoint;
    const double fx = std::max(std::abs(x0 - cx), std::abs(x1 - cx));
    const double fy = std::max(std::abs(y0 - cy), std::abs(y1 - cy));
    return r > margin && fx * fx + fy * fy < (r - margin) * (r - margin) ? Overlap::Covers : Overlap::Partial;
  }
  // A counter-clockwise convex polygon: the rectangle is inside when its corners are left of
  // every edge, and outside when they are all right of one edge (or off the box, which the
  // caller has tested).
  const Eigen::MatrixX2d& v = zone.vertices();
  bool covers = true;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const EdgeSides e = edge_sides(v, i, x0, y0, x1, y1, margin);
    if (e.highest < -e.reach) return Overlap::Disjoint;
    covers = covers && e.lowest > e.reach;
  }
  return covers ? Overlap::Covers : Overlap::Partial;
}

}  // namespace

// Zone `index` as the points of the rectangle [x0, x1] × [y0, y1] see it (CostModel::CellZone):
// an edge whose side is more than the margin positive at every corner passes for every point
// of the rectangle, however the test rounds (the side is linear, so its least is at a corner).
CostModel::CellZone CostModel::zone_in_cell(const NoFlyZone& zone, int index, double x0, double y0, double x1,
                                            double y1, double margin) {
  CellZone cz;
  cz.zone = index;
  cz.z_min = zone.z_min(), cz.z_max = zone.z_max();
  cz.x_lo = zone.lower().x(), cz.x_hi = zone.upper().x(), cz.y_lo = zone.lower().y(), cz.y_hi = zone.upper().y();
  if (zone.shape() == NoFlyZone::Shape::Cylinder) {
    cz.cx = zone.center().x(), cz.cy = zone.center().y(), cz.r2 = zone.radius() * zone.radius();
    return cz;
  }
  const Eigen::MatrixX2d& v = zone.vertices();
  int kept = 0;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const EdgeSides e = edge_sides(v, i, x0, y0, x1, y1, margin);  // ex, ey as contains_xy's
    if (e.lowest > e.reach) continue;
    if (kept == kCellEdges) {
      cz.whole = true;
      return cz;
    }
    cz.vx[kept] = v(i, 0), cz.vy[kept] = v(i, 1), cz.ex[kept] = e.ex, cz.ey[kept] = e.ey;
    ++kept;
  }
  return cz;
}

CostModel::CostModel(const Scenario& scenario)
    : scenario_(scenario), world_(scenario.no_fly_zones), segment_test_(scenario.no_fly_zones) {
  // A scenario built in code has not been through from_json: check it here, once.
  scenario_.validate();
  world_box_ = scenario_.bounds.world();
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
    cell_size_ = inv_cell_size_ = 1;
    cells_.assign(1, Cell{});
    chunks_.clear();
    zone_items_.clear();
    outside_ = true;
    return;
  }
  outside_ = false;
  // 32 to 64 cells across the larger side (2 m on the paper's maps): a waypoint is tested
  // against the few hazards near it, and more cells lie above every dome of theirs (no site
  // tested at all). Measured: 1.2x faster about the start–goal line than 16 to 32 cells,
  // no faster with 64 to 128. The cell size is a power of two, so that finding a cell
  // multiplies exactly.
  const double extent = std::max({x1 - x0, y1 - y0, 1e-6});
  int exponent = 0;
  std::frexp(extent / 32.0, &exponent);
  cell_size_ = std::ldexp(1.0, exponent - 1);  // the largest power of two <= extent / 32
  inv_cell_size_ = 1.0 / cell_size_;
  gx0_ = x0;
  gy0_ = y0;
  gnx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_size_)));
  gny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_size_)));
  gx1_ = x1;
  gy1_ = y1;
  const std::size_t n_cells = static_cast<std::size_t>(gnx_) * gny_;
  // The cells of the bounding box [lx, hx] × [ly, hy] (one cell of slack each side).
  auto cell_range = [&](double lx, double hx, double ly, double hy, int& i0, int& i1, int& j0, int& j1) {
    auto index = [&](double v, double origin, int n) {
      const double c = std::floor((v - origin) * inv_cell_size_);
      return c < 0 ? 0 : c >= n ? n - 1 : static_cast<int>(c);
    };
    i0 = std::max(0, index(lx, gx0_, gnx_) - 1), i1 = std::min(gnx_ - 1, index(hx, gx0_, gnx_) + 1);
    j0 = std::max(0, index(ly, gy0_, gny_) - 1), j1 = std::min(gny_ - 1, index(hy, gy0_, gny_) + 1);
  };
  // Calls visit(cell) for each cell a threat's disc meets.
  auto disc_cells = [&](const Vector3& centre, double r, auto visit) {
    int i0, i1, j0, j1;
    const double cx = centre.x(), cy = centre.y();
    cell_range(cx - r, cx + r, cy - r, cy + r, i0, i1, j0, j1);
    for (int cyi = j0; cyi <= j1; ++cyi)
      for (int cxi = i0; cxi <= i1; ++cxi) {
        const double rx0 = gx0_ + cxi * cell_size_, ry0 = gy0_ + cyi * cell_size_;
        if (circle_meets_rect(cx, cy, r, rx0, ry0, rx0 + cell_size_, ry0 + cell_size_)) visit(cyi * gnx_ + cxi);
      }
  };
  // Calls visit(cell, overlap) for each cell a zone's footprint box meets, with how the
  // footprint meets the cell (footprint_overlap, with a margin of 1e-9 of the coordinates'
  // scale: the footprint test's rounding, and a point's rounding into its cell, are ~1e-16).
  double scale = 1.0;
  for (double c : {gx0_, gx1_, gy0_, gy1_}) scale = std::max(scale, std::abs(c));
  const double margin = 1e-9 * scale;
  auto zone_cells = [&](const NoFlyZone& z, auto visit) {
    int i0, i1, j0, j1;
    cell_range(z.lower().x(), z.upper().x(), z.lower().y(), z.upper().y(), i0, i1, j0, j1);
    for (int cyi = j0; cyi <= j1; ++cyi)
      for (int cxi = i0; cxi <= i1; ++cxi) {
        const double rx0 = gx0_ + cxi * cell_size_, ry0 = gy0_ + cyi * cell_size_;
        const double rx1 = rx0 + cell_size_, ry1 = ry0 + cell_size_;
        if (!(z.lower().x() <= rx1 && z.upper().x() >= rx0 && z.lower().y() <= ry1 && z.upper().y() >= ry0)) continue;
        const Overlap overlap = footprint_overlap(z, rx0, ry0, rx1, ry1, margin);
        if (overlap != Overlap::Disjoint) visit(cyi * gnx_ + cxi, overlap);
      }
  };
  // Each cell's items in index order, as flat lists from (cell, item) pairs in item order
  // (each pair found once; no list per cell to allocate: a plan builds this model once or
  // twice, and that is part of its time).
  struct CellLists {
    std::vector<int> start, items;  // cell c's items are items[start[c], start[c + 1])
  };
  struct Pair {
    int cell, item;
  };
  auto lists_of = [&](const std::vector<Pair>& pairs) {
    CellLists lists;
    lists.start.assign(n_cells + 1, 0);
    for (const Pair& pair : pairs) ++lists.start[static_cast<std::size_t>(pair.cell) + 1];
    for (std::size_t c = 0; c < n_cells; ++c) lists.start[c + 1] += lists.start[c];
    lists.items.resize(pairs.size());
    std::vector<int> next(lists.start.begin(), lists.start.end() - 1);
    for (const Pair& pair : pairs) lists.items[static_cast<std::size_t>(next[pair.cell]++)] = pair.item;
    return lists;
  };
  auto site_pairs = [&](const auto& sites) {
    std::vector<Pair> pairs;
    for (std::size_t i = 0; i < sites.size(); ++i)
      disc_cells(sites[i].position, sites[i].range, [&](int c) { pairs.push_back({c, static_cast<int>(i)}); });
    return pairs;
  };
  const CellLists radars = lists_of(site_pairs(scenario_.radars));
  const CellLists missiles = lists_of(site_pairs(scenario_.missiles));
  // A cell inside a zone's footprint needs no footprint test: a point in it is in the zone
  // when it is in the zone's altitude band. The first such zone of a cell is its cover (not in
  // its list); the others stay in the list.
  cells_.assign(n_cells, Cell{});
  std::vector<Pair> zone_pairs;
  std::vector<char> covered(n_cells, 0);
  for (std::size_t i = 0; i < scenario_.no_fly_zones.size(); ++i) {
    const NoFlyZone& zone = scenario_.no_fly_zones[i];
    zone_cells(zone, [&](int c, Overlap overlap) {
      if (overlap == Overlap::Covers && !covered[c]) {
        covered[c] = 1;
        cells_[c].cover_z_min = zone.z_min();
        cells_[c].cover_z_max = zone.z_max();
      } else {
        zone_pairs.push_back({c, static_cast<int>(i)});
      }
    });
  }
  const CellLists zones = lists_of(zone_pairs);
  // Each cell's sites copied in (radars, then missiles, in index order: the sums add up in
  // the same order whatever the grid), four to a chunk; its zones by index.
  chunks_.clear();
  chunks_.reserve(n_cells + (radars.items.size() + missiles.items.size()) / kChunk + 1);
  zone_items_.clear();
  zone_items_.reserve(zones.items.size());
  // An unused slot: d² >= 0 > range², so its term is computed and then dropped (+0.0).
  SiteChunk unused{};
  for (int j = 0; j < kChunk; ++j) unused.range2[j] = -1.0;
  // The highest point of a site's dome over the cell at (rx0, ry0): at its horizontal distance d from
  // the site, the dome (d² + (z − z_s)² <= range²) ends at z_s + sqrt(range² − d²), and cells
  // near the rim lie below much less than z_s + range. With room for rounding: d less
  // `margin` (a point's rounding into its cell), and 1e-6 of the magnitudes above, which
  // puts a point higher than this out of reach by far more than the rounding of its d².
  auto dome_top = [&](double rx0, double ry0, const Vector3& site, double range) {
    const double dx = std::max({0.0, rx0 - site.x(), site.x() - (rx0 + cell_size_)});
    const double dy = std::max({0.0, ry0 - site.y(), site.y() - (ry0 + cell_size_)});
    const double d = std::max(0.0, std::sqrt(dx * dx + dy * dy) - margin);
    const double rise = std::sqrt(std::max(0.0, range * range - d * d));
    return site.z() + rise + 1e-6 * (1.0 + std::abs(site.z()) + range);
  };
  // Cell c's sites, its lower corner at (rx0, ry0).
  auto add_sites = [&](const CellLists& lists, std::size_t c, double rx0, double ry0, auto site_of, double& top) {
    const int first = lists.start[c], count = lists.start[c + 1] - first;
    for (int k = 0; k < count; ++k) {
      if (k % kChunk == 0) chunks_.push_back(unused);
      const auto& site = site_of(lists.items[static_cast<std::size_t>(first + k)]);
      SiteChunk& chunk = chunks_.back();
      const int j = k % kChunk;
      chunk.x[j] = site.position.x(), chunk.y[j] = site.position.y(), chunk.z[j] = site.position.z();
      chunk.range2[j] = site.range * site.range;
      top = std::max(top, dome_top(rx0, ry0, site.position, site.range));
    }
  };
  for (std::size_t c = 0; c < n_cells; ++c) {
    Cell& cell = cells_[c];
    const double rx0 = gx0_ + static_cast<double>(c % static_cast<std::size_t>(gnx_)) * cell_size_;
    const double ry0 = gy0_ + static_cast<double>(c / static_cast<std::size_t>(gnx_)) * cell_size_;
    // Above every dome of the cell no site can reach a point (with room for rounding).
    double top = -kInf;
    cell.radars = static_cast<int>(chunks_.size());
    add_sites(radars, c, rx0, ry0, [&](int i) -> const Radar& { return scenario_.radars[i]; }, top);
    cell.missiles = static_cast<int>(chunks_.size());
    add_sites(missiles, c, rx0, ry0, [&](int i) -> const Missile& { return scenario_.missiles[i]; }, top);
    cell.sites_end = static_cast<int>(chunks_.size());
    cell.sites_top = cell.sites_end > cell.radars ? top : -kInf;
    cell.zones = static_cast<int>(zone_items_.size());
    for (int k = zones.start[c]; k < zones.start[c + 1]; ++k) {
      const int z = zones.items[static_cast<std::size_t>(k)];
      zone_items_.push_back(zone_in_cell(scenario_.no_fly_zones[static_cast<std::size_t>(z)], z, rx0, ry0,
                                      rx0 + cell_size_, ry0 + cell_size_, margin));
    }
    cell.zones_end = static_cast<int>(zone_items_.size());
  }
}

HHPSO_ALWAYS_INLINE inline int CostModel::cell_of(double x, double y) const {
  if (outside_ || !(x >= gx0_ && x <= gx1_ && y >= gy0_ && y <= gy1_)) return -1;
  const int cx = std::min(gnx_ - 1, static_cast<int>((x - gx0_) * inv_cell_size_));
  const int cy = std::min(gny_ - 1, static_cast<int>((y - gy0_) * inv_cell_size_));
  return cy * gnx_ + cx;
}

HHPSO_ALWAYS_INLINE inline int CostModel::cell_of_branchless(double x, double y) const {
  // cell_of() without a branch (the batch kernel's loop over paths vectorizes): the index is
  // computed for every point, clamped first so that no conversion overflows (NaN clamps to 0).
  const bool inside = !outside_ & (x >= gx0_) & (x <= gx1_) & (y >= gy0_) & (y <= gy1_);
  const int cx = static_cast<int>(std::min(std::max(0.0, (x - gx0_) * inv_cell_size_), gnx_ - 1.0));
  const int cy = static_cast<int>(std::min(std::max(0.0, (y - gy0_) * inv_cell_size_), gny_ - 1.0));
  return inside ? cy * gnx_ + cx : -1;
}

template <bool kLinearRadar>
HHPSO_ALWAYS_INLINE inline void CostModel::add_hazards(int c, double x, double y, double z, double& radar,
                                                     double& missile, int& in_zones) const {
  if (c < 0) return;
  const Cell& cell = cells_[c];
  const RadarModel& model = scenario_.radar_model;
  const SiteChunk* chunks = chunks_.data();
  const int sites_end = z > cell.sites_top ? cell.radars : cell.sites_end;  // above the domes: none
  const int missiles = std::min(cell.missiles, sites_end);
  // A site out of range adds exactly +0.0 (no change; so do the unused slots), so the loops
  // need no branch on the range test (taken or not at random): a chunk's four terms are
  // computed as one vector, then added in order, which gives the sums of the in-range sites
  // alone, in index order.
  double term[kChunk];
  if constexpr (kLinearRadar) {  // ζ1 = 1
    for (int k = cell.radars; k < missiles; ++k) {
      const SiteChunk& s = chunks[k];
      for (int j = 0; j < kChunk; ++j) {
        const double sx = x - s.x[j], sy = y - s.y[j], sz = z - s.z[j];
        const double d2 = sx * sx + sy * sy + sz * sz;
        const double t = 1.0 / (1.0 + model.zeta2 * (d2 * d2 / model.sigma));
        term[j] = d2 > s.range2[j] ? 0.0 : t;
      }
      for (int j = 0; j < kChunk; ++j) radar += term[j];
    }
  } else {
    for (int k = cell.radars; k < missiles; ++k) {
      const SiteChunk& s = chunks[k];
      for (int j = 0; j < kChunk; ++j) {
        const double sx = x - s.x[j], sy = y - s.y[j], sz = z - s.z[j];
        const double d2 = sx * sx + sy * sy + sz * sz;
        if (d2 > s.range2[j]) continue;
        radar += 1.0 / (1.0 + model.zeta2 * std::pow(d2 * d2 / model.sigma, model.zeta1));
      }
    }
  }
  for (int k = missiles; k < sites_end; ++k) {
    const SiteChunk& s = chunks[k];
    for (int j = 0; j < kChunk; ++j) {
      const double sx = x - s.x[j], sy = y - s.y[j], sz = z - s.z[j];
      const double d2 = sx * sx + sy * sy + sz * sz;
      const double r4 = s.range2[j] * s.range2[j];
      const double t = r4 / (r4 + d2 * d2);
      term[j] = d2 > s.range2[j] ? 0.0 : t;
    }
    for (int j = 0; j < kChunk; ++j) missile += term[j];
  }
  if (!(z < cell.cover_z_min) && !(z > cell.cover_z_max)) {  // NoFlyZone::contains' band test
    ++in_zones;
    return;
  }
  // Every listed zone, each without a branch (which zone holds a point, and how many, is a
  // coin toss along a path): the point counts once if any holds it.
  bool inside_any = false;
  for (int k = cell.zones; k < cell.zones_end; ++k) {
    const CellZone& zc = zone_items_[k];
    if (zc.whole) {
      inside_any |= scenario_.no_fly_zones[zc.zone].contains(Vector3(x, y, z));
      continue;
    }
    const double dx = x - zc.cx, dy = y - zc.cy;
    bool inside = !(z < zc.z_min) & !(z > zc.z_max) & !(x < zc.x_lo) & !(x > zc.x_hi) & !(y < zc.y_lo) &
                  !(y > zc.y_hi) & (dx * dx + dy * dy <= zc.r2);
    for (int e = 0; e < kCellEdges; ++e) inside &= !(zc.ex[e] * (y - zc.vy[e]) - zc.ey[e] * (x - zc.vx[e]) < 0);
    inside_any |= inside;
  }
  in_zones += inside_any;
}

template <bool kOnePath, bool kLinearRadar>
HHPSO_ALWAYS_INLINE inline void CostModel::evaluate_lanes(const double* w, int n, int stride_arg, int lanes_arg,
                                                         int readable_arg, Evaluation* out) const {
  const int stride = kOnePath ? 1 : stride_arg;
  const int lanes = kOnePath ? 1 : lanes_arg;
  // The loops that vectorize run over whole vectors where the layout has the room (`readable`
  // lanes from w): a lane beyond `lanes` is computed and dropped, which is cheaper than the
  // scalar remainder loop the compiler would add (with a branch per turn).
  const int vlanes = kOnePath ? 1 : std::min(readable_arg, (lanes_arg + kBatchBlock - 1) / kBatchBlock * kBatchBlock);
  const Terrain& terrain = scenario_.terrain;
  const VehicleLimits& limits = scenario_.limits;
  const double c0 = limits.climb[0], c1 = limits.climb[1], c2 = limits.climb[2];
  const double l0 = limits.glide[0], l1 = limits.glide[1], l2 = limits.glide[2];
  // Coordinate c of waypoint i of path p.
  auto at = [&](int i, int c) { return w + (3 * i + c) * stride; };

  // Segments 0..n-2: length, climb/glide slopes, and the turn at each segment's start, the
  // paths innermost (contiguous: these loops vectorize). In groups of 4 paths (one AVX2
  // vector), all the segments of a group before the next group: a group's running sums stay
  // in registers, where a pass over all paths per segment stores and reloads them each time.
  constexpr int kGroup = kOnePath ? 1 : 4;
  double length[kLanes], g1[kLanes], g2[kLanes], turn_sum[kLanes], turn_max[kLanes];
  for (int p0 = 0; p0 < vlanes; p0 += kGroup) {
    double len[kGroup], gc[kGroup], gg[kGroup], ts[kGroup], tm[kGroup], pdx[kGroup], pdy[kGroup], ph[kGroup];
    for (int p = 0; p < kGroup; ++p) {
      len[p] = 0.0, gc[p] = -kInf, gg[p] = -kInf, ts[p] = 0.0, tm[p] = 0.0;
      pdx[p] = 0.0, pdy[p] = 0.0, ph[p] = 0.0;
    }
    for (int i = 0; i + 1 < n; ++i) {
      const double *ax = at(i, 0) + p0, *ay = at(i, 1) + p0, *az = at(i, 2) + p0;
      const double *bx = at(i + 1, 0) + p0, *by = at(i + 1, 1) + p0, *bz = at(i + 1, 2) + p0;
      for (int p = 0; p < kGroup; ++p) {
        const double dx = bx[p] - ax[p], dy = by[p] - ay[p], dz = bz[p] - az[p], z = az[p];
        const double h2 = dx * dx + dy * dy;
        const double h = std::sqrt(h2);
        len[p] += std::sqrt(h2 + dz * dz);
        const double slope = dz / std::max(h, kMinHorizontal);
        // α(z) and β(z) of eq. 15–16 (VehicleLimits::max_climb, min_glide).
        gc[p] = std::max(gc[p], slope - ((c0 * z + c1) * z + c2));
        gg[p] = std::max(gg[p], ((l0 * z + l1) * z + l2) - slope);
        // Horizontal turning angle at waypoint i (eq. 12), 0 at i = 0 (no previous leg) and
        // for a zero-length leg: arccos(a·b / |a||b|) as atan2(|a×b|, a·b), the same angle
        // without arccos's cancellation near 0 and π (a straight path gives exactly 0).
        // (Computed for every leg and then selected: no branch, so the loop vectorizes.)
        const double angle = turn_angle(std::abs(pdx[p] * dy - pdy[p] * dx), pdx[p] * dx + pdy[p] * dy);
        const double theta = (ph[p] > 0.0) & (h > 0.0) ? angle : 0.0;
        ts[p] += theta;
        tm[p] = std::max(tm[p], theta);
        pdx[p] = dx, pdy[p] = dy, ph[p] = h;
      }
    }
    for (int p = 0; p < kGroup; ++p)
      length[p0 + p] = len[p], g1[p0 + p] = gc[p], g2[p0 + p] = gg[p], turn_sum[p0 + p] = ts[p],
      turn_max[p0 + p] = tm[p];
  }

  // Interior waypoints 1..n-2, a block of them at a time. First across the paths (these loops
  // vectorize): altitude (a terrain lookup per point) and the point's broad-phase cell. Then
  // threats and zones, scalar, one path after the other: consecutive waypoints of a path lie
  // in the same or neighbouring cells, so the branches on a cell's contents are predicted
  // better than when taking the paths in turn at each waypoint, which jumps between cells.
  // A block holds a whole path of up to 65 waypoints (the paper's 35 and most sized ones):
  // blocks of 8 cost a mispredicted loop exit per block and path (measured: 7 % more
  // mispredictions and 2.5 % more instructions about the start–goal line).
  constexpr int kBlock = 64;
  double altitude[kLanes], radar[kLanes], missile[kLanes], min_clearance[kLanes];
  int in_zones[kLanes];
  int cell[kBlock][kLanes];
  for (int p = 0; p < vlanes; ++p) altitude[p] = 0.0, min_clearance[p] = kInf;
  for (int p = 0; p < lanes; ++p) radar[p] = 0.0, missile[p] = 0.0, in_zones[p] = 0;
  if constexpr (kOnePath) {  // the same, without the blocks' bookkeeping
    for (int i = 1; i + 1 < n; ++i) {
      const double x = at(i, 0)[0], y = at(i, 1)[0], z = at(i, 2)[0];
      const double clearance = z - terrain.height(x, y);
      altitude[0] += std::max(0.0, clearance);
      min_clearance[0] = std::min(min_clearance[0], clearance);
      add_hazards<kLinearRadar>(cell_of(x, y), x, y, z, radar[0], missile[0], in_zones[0]);
    }
  }
  for (int i0 = 1; !kOnePath && i0 + 1 < n; i0 += kBlock) {
    const int i1 = std::min(n - 1, i0 + kBlock);
    for (int i = i0; i < i1; ++i) {
      const double *x = at(i, 0), *y = at(i, 1), *z = at(i, 2);
      int* cells = cell[i - i0];
      double height[kLanes];
      terrain.heights(x, y, vlanes, height);
      for (int p = 0; p < vlanes; ++p) {
        const double clearance = z[p] - height[p];
        altitude[p] += std::max(0.0, clearance);
        min_clearance[p] = std::min(min_clearance[p], clearance);
        cells[p] = cell_of_branchless(x[p], y[p]);
      }
    }
    for (int p = 0; p < lanes; ++p) {
      double r = radar[p], m = missile[p];
      int zones = in_zones[p];
      const double* q = at(i0, 0) + p;  // waypoint i of path p: q[0], q[stride], q[2 * stride]
      for (int i = i0; i < i1; ++i, q += 3 * stride)
        add_hazards<kLinearRadar>(cell[i - i0][p], q[0], q[stride], q[2 * stride], r, m, zones);
      radar[p] = r, missile[p] = m, in_zones[p] = zones;
    }
  }

  const int interior = std::max(0, n - 2);
  const auto& wt = scenario_.weights;
  const auto sq = [](double g) { return g > 0.0 ? g * g : 0.0; };
  for (int p = 0; p < lanes; ++p) {
    const double sx = at(0, 0)[p], sy = at(0, 1)[p], sz = at(0, 2)[p];
    const double tx = at(n - 1, 0)[p], ty = at(n - 1, 1)[p], tz = at(n - 1, 2)[p];
    const double direct = std::sqrt((tx - sx) * (tx - sx) + (ty - sy) * (ty - sy) + (tz - sz) * (tz - sz));
    // No interior waypoint: the altitude condition falls back to the end points.
    if (n <= 2) min_clearance[p] = std::min(sz - terrain.height(sx, sy), tz - terrain.height(tx, ty));
    Evaluation& e = out[p];
    e.f1_length = direct > 0.0 ? length[p] / direct : length[p];
    e.f2_altitude = altitude[p] / n;
    e.f3_radar = radar[p];
    e.f4_missile = missile[p];
    e.f5_smoothness = interior > 0 ? turn_sum[p] / interior : 0.0;
    e.g1_climb = g1[p];
    e.g2_glide = g2[p];
    e.g3_turn = turn_max[p] - limits.theta_max;
    e.g4_altitude = limits.h_safe - min_clearance[p];
    e.h1_nfz = in_zones[p];
    e.constraint_value = sq(e.g1_climb) + sq(e.g2_glide) + sq(e.g3_turn) + sq(e.g4_altitude) + e.h1_nfz;
    e.objective = wt[0] * e.f1_length + wt[1] * e.f2_altitude + wt[2] * e.f3_radar + wt[3] * e.f4_missile +
                  wt[4] * e.f5_smoothness;
    e.success = e.constraint_value <= kSuccessMaxConstraintValue && e.conditions_met() >= kSuccessMinConditions;
    e.strict_success = false;
    e.first_segment_in_nfz = -1;
    e.min_polyline_clearance = std::numeric_limits<double>::quiet_NaN();  // not checked here
  }
}

void CostModel::evaluate(const double* w, int n, Evaluation& e) const {
  // One path is a batch of one: with stride 1 the structure of arrays is the n × 3 array.
  if (scenario_.radar_model.zeta1 == 1.0)
    evaluate_lanes<true, true>(w, n, 1, 1, 1, &e);
  else
    evaluate_lanes<true, false>(w, n, 1, 1, 1, &e);
}

// The batch kernel once per instruction set: the same source inlined into functions built for
// each target, so the loops over the paths vectorize 2 or 4 wide (AVX-512's 8 measured no
// faster than AVX2 here). Same operations in the same order, none fused: the same bits from
// each (tests/cpp/test_problem.cpp compares them).
struct CostModel::Kernels {
  HHPSO_ALWAYS_INLINE static void run(const CostModel& m, const double* soa, int n, int stride, int count,
                                      Evaluation* out) {
    // ζ1 = 1 (the paper's radar, and the default) as a constant: the kernel then has no pow
    // branch, and the compiler keeps more of it in registers (6 % fewer instructions).
    const bool linear_radar = m.scenario_.radar_model.zeta1 == 1.0;
    for (int p0 = 0; p0 < count; p0 += kLanes) {
      const int lanes = std::min(kLanes, count - p0);
      if (linear_radar)
        m.evaluate_lanes<false, true>(soa + p0, n, stride, lanes, stride - p0, out + p0);
      else
        m.evaluate_lanes<false, false>(soa + p0, n, stride, lanes, stride - p0, out + p0);
    }
  }
  static void baseline(const CostModel& m, const double* soa, int n, int stride, int count, Evaluation* out) {
    run(m, soa, n, stride, count, out);
  }
#if defined(HHPSO_X86_DISPATCH)
  __attribute__((target("avx2"))) static void avx2(const CostModel& m, const double* soa, int n, int stride,
                                                    int count, Evaluation* out) {
    run(m, soa, n, stride, count, out);
  }
#endif
};

void CostModel::evaluate_batch(const double* soa, int n, int stride, int count, Evaluation* out) const {
  if (count < 0 || stride < count)
    throw InvalidInput("evaluate_batch needs 0 <= count <= stride, got count " + std::to_string(count) +
                       ", stride " + std::to_string(stride));
#if defined(HHPSO_X86_DISPATCH)
  switch (active_isa()) {
    case Isa::Avx2:
      return Kernels::avx2(*this, soa, n, stride, count, out);
    case Isa::Baseline:
      break;
  }
#endif
  Kernels::baseline(*this, soa, n, stride, count, out);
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
  return polyline_clear(waypoints.data(), static_cast<int>(waypoints.rows()), out);
}

bool CostModel::polyline_clear(const double* waypoints, int n, Evaluation& out) const {
  out.first_segment_in_nfz = segment_test_.first_segment_hit(waypoints, n);
  const double lowest = scenario_.terrain.min_clearance_along(waypoints, n);
  out.min_polyline_clearance = lowest;
  return out.first_segment_in_nfz < 0 && lowest >= scenario_.limits.h_safe;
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
