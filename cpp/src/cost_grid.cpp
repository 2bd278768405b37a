#include "cost_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hhpso::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

// Zone `index` as the points of the rectangle [x0, x1] × [y0, y1] see it (BroadPhaseGrid::CellZone):
// an edge whose side is more than the margin positive at every corner passes for every point
// of the rectangle, however the test rounds (the side is linear, so its least is at a corner).
BroadPhaseGrid::CellZone BroadPhaseGrid::zone_in_cell(const NoFlyZone& zone, int index, double x0, double y0, double x1,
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

BroadPhaseGrid::BroadPhaseGrid(const Scenario& scenario) {
  // The grid covers everything a hazard can reach, so a point outside it meets none.
  double x0 = kInf, y0 = kInf, x1 = -kInf, y1 = -kInf;
  auto grow = [&](double lx, double ly, double hx, double hy) {
    x0 = std::min(x0, lx), y0 = std::min(y0, ly), x1 = std::max(x1, hx), y1 = std::max(y1, hy);
  };
  for (const Radar& r : scenario.radars)
    grow(r.position.x() - r.range, r.position.y() - r.range, r.position.x() + r.range, r.position.y() + r.range);
  for (const Missile& m : scenario.missiles)
    grow(m.position.x() - m.range, m.position.y() - m.range, m.position.x() + m.range, m.position.y() + m.range);
  for (const NoFlyZone& z : scenario.no_fly_zones) grow(z.lower().x(), z.lower().y(), z.upper().x(), z.upper().y());
  if (!(x1 >= x0)) {  // no hazards at all
    gnx = gny = 1;
    gx0 = gy0 = 0;
    cell_size = inv_cell_size = 1;
    cells.assign(1, Cell{});
    chunks.clear();
    zone_items.clear();
    outside = true;
    return;
  }
  outside = false;
  // 32 to 64 cells across the larger side (2 m on the paper's maps): a waypoint is tested
  // against the few hazards near it, and more cells lie above every dome of theirs (no site
  // tested at all). Measured: 1.2x faster about the start–goal line than 16 to 32 cells,
  // no faster with 64 to 128. The cell size is a power of two, so that finding a cell
  // multiplies exactly.
  const double extent = std::max({x1 - x0, y1 - y0, 1e-6});
  int exponent = 0;
  std::frexp(extent / 32.0, &exponent);
  cell_size = std::ldexp(1.0, exponent - 1);  // the largest power of two <= extent / 32
  inv_cell_size = 1.0 / cell_size;
  gx0 = x0;
  gy0 = y0;
  gnx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_size)));
  gny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_size)));
  gx1 = x1;
  gy1 = y1;
  const std::size_t n_cells = static_cast<std::size_t>(gnx) * gny;
  // The cells of the bounding box [lx, hx] × [ly, hy] (one cell of slack each side).
  auto cell_range = [&](double lx, double hx, double ly, double hy, int& i0, int& i1, int& j0, int& j1) {
    auto index = [&](double v, double origin, int n) {
      const double c = std::floor((v - origin) * inv_cell_size);
      return c < 0 ? 0 : c >= n ? n - 1 : static_cast<int>(c);
    };
    i0 = std::max(0, index(lx, gx0, gnx) - 1), i1 = std::min(gnx - 1, index(hx, gx0, gnx) + 1);
    j0 = std::max(0, index(ly, gy0, gny) - 1), j1 = std::min(gny - 1, index(hy, gy0, gny) + 1);
  };
  // Calls visit(cell) for each cell a threat's disc meets.
  auto disc_cells = [&](const Vector3& centre, double r, auto visit) {
    int i0, i1, j0, j1;
    const double cx = centre.x(), cy = centre.y();
    cell_range(cx - r, cx + r, cy - r, cy + r, i0, i1, j0, j1);
    for (int cyi = j0; cyi <= j1; ++cyi)
      for (int cxi = i0; cxi <= i1; ++cxi) {
        const double rx0 = gx0 + cxi * cell_size, ry0 = gy0 + cyi * cell_size;
        if (circle_meets_rect(cx, cy, r, rx0, ry0, rx0 + cell_size, ry0 + cell_size)) visit(cyi * gnx + cxi);
      }
  };
  // Calls visit(cell, overlap) for each cell a zone's footprint box meets, with how the
  // footprint meets the cell (footprint_overlap, with a margin of 1e-9 of the coordinates'
  // scale: the footprint test's rounding, and a point's rounding into its cell, are ~1e-16).
  double scale = 1.0;
  for (double c : {gx0, gx1, gy0, gy1}) scale = std::max(scale, std::abs(c));
  const double margin = 1e-9 * scale;
  auto zone_cells = [&](const NoFlyZone& z, auto visit) {
    int i0, i1, j0, j1;
    cell_range(z.lower().x(), z.upper().x(), z.lower().y(), z.upper().y(), i0, i1, j0, j1);
    for (int cyi = j0; cyi <= j1; ++cyi)
      for (int cxi = i0; cxi <= i1; ++cxi) {
        const double rx0 = gx0 + cxi * cell_size, ry0 = gy0 + cyi * cell_size;
        const double rx1 = rx0 + cell_size, ry1 = ry0 + cell_size;
        if (!(z.lower().x() <= rx1 && z.upper().x() >= rx0 && z.lower().y() <= ry1 && z.upper().y() >= ry0)) continue;
        const Overlap overlap = footprint_overlap(z, rx0, ry0, rx1, ry1, margin);
        if (overlap != Overlap::Disjoint) visit(cyi * gnx + cxi, overlap);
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
  const CellLists radars = lists_of(site_pairs(scenario.radars));
  const CellLists missiles = lists_of(site_pairs(scenario.missiles));
  // A cell inside a zone's footprint needs no footprint test: a point in it is in the zone
  // when it is in the zone's altitude band. The first such zone of a cell is its cover (not in
  // its list); the others stay in the list.
  cells.assign(n_cells, Cell{});
  std::vector<Pair> zone_pairs;
  std::vector<char> covered(n_cells, 0);
  for (std::size_t i = 0; i < scenario.no_fly_zones.size(); ++i) {
    const NoFlyZone& zone = scenario.no_fly_zones[i];
    zone_cells(zone, [&](int c, Overlap overlap) {
      if (overlap == Overlap::Covers && !covered[c]) {
        covered[c] = 1;
        cells[c].cover_z_min = zone.z_min();
        cells[c].cover_z_max = zone.z_max();
      } else {
        zone_pairs.push_back({c, static_cast<int>(i)});
      }
    });
  }
  const CellLists zones = lists_of(zone_pairs);
  // Each cell's sites copied in (radars, then missiles, in index order: the sums add up in
  // the same order whatever the grid), four to a chunk; its zones by index.
  chunks.clear();
  chunks.reserve(n_cells + (radars.items.size() + missiles.items.size()) / kChunk + 1);
  zone_items.clear();
  zone_items.reserve(zones.items.size());
  // An unused slot: d² >= 0 > range², so its term is computed and then dropped (+0.0).
  SiteChunk unused{};
  for (int j = 0; j < kChunk; ++j) unused.range2[j] = -1.0;
  // The highest point of a site's dome over the cell at (rx0, ry0): at its horizontal distance d from
  // the site, the dome (d² + (z − z_s)² <= range²) ends at z_s + sqrt(range² − d²), and cells
  // near the rim lie below much less than z_s + range. With room for rounding: d less
  // `margin` (a point's rounding into its cell), and 1e-6 of the magnitudes above, which
  // puts a point higher than this out of reach by far more than the rounding of its d².
  auto dome_top = [&](double rx0, double ry0, const Vector3& site, double range) {
    const double dx = std::max({0.0, rx0 - site.x(), site.x() - (rx0 + cell_size)});
    const double dy = std::max({0.0, ry0 - site.y(), site.y() - (ry0 + cell_size)});
    const double d = std::max(0.0, std::sqrt(dx * dx + dy * dy) - margin);
    const double rise = std::sqrt(std::max(0.0, range * range - d * d));
    return site.z() + rise + 1e-6 * (1.0 + std::abs(site.z()) + range);
  };
  // Cell c's sites, its lower corner at (rx0, ry0).
  auto add_sites = [&](const CellLists& lists, std::size_t c, double rx0, double ry0, auto site_of, double& top) {
    const int first = lists.start[c], count = lists.start[c + 1] - first;
    for (int k = 0; k < count; ++k) {
      if (k % kChunk == 0) chunks.push_back(unused);
      const auto& site = site_of(lists.items[static_cast<std::size_t>(first + k)]);
      SiteChunk& chunk = chunks.back();
      const int j = k % kChunk;
      chunk.x[j] = site.position.x(), chunk.y[j] = site.position.y(), chunk.z[j] = site.position.z();
      chunk.range2[j] = site.range * site.range;
      top = std::max(top, dome_top(rx0, ry0, site.position, site.range));
    }
  };
  for (std::size_t c = 0; c < n_cells; ++c) {
    Cell& cell = cells[c];
    const double rx0 = gx0 + static_cast<double>(c % static_cast<std::size_t>(gnx)) * cell_size;
    const double ry0 = gy0 + static_cast<double>(c / static_cast<std::size_t>(gnx)) * cell_size;
    // Above every dome of the cell no site can reach a point (with room for rounding).
    double top = -kInf;
    cell.radars = static_cast<int>(chunks.size());
    add_sites(radars, c, rx0, ry0, [&](int i) -> const Radar& { return scenario.radars[i]; }, top);
    cell.missiles = static_cast<int>(chunks.size());
    add_sites(missiles, c, rx0, ry0, [&](int i) -> const Missile& { return scenario.missiles[i]; }, top);
    cell.sites_end = static_cast<int>(chunks.size());
    cell.sites_top = cell.sites_end > cell.radars ? top : -kInf;
    cell.zones = static_cast<int>(zone_items.size());
    for (int k = zones.start[c]; k < zones.start[c + 1]; ++k) {
      const int z = zones.items[static_cast<std::size_t>(k)];
      zone_items.push_back(zone_in_cell(scenario.no_fly_zones[static_cast<std::size_t>(z)], z, rx0, ry0,
                                        rx0 + cell_size, ry0 + cell_size, margin));
    }
    cell.zones_end = static_cast<int>(zone_items.size());
  }
}

}  // namespace hhpso::detail
