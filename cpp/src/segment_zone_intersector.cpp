#include "hhpso/segment_zone_intersector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hhpso/isa.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {

SegmentZoneIntersector::SegmentZoneIntersector(const std::vector<NoFlyZone>& zones) {
  if (zones.empty()) return;
  zones_.reserve(zones.size());
  gx0_ = gy0_ = std::numeric_limits<double>::infinity();
  gx1_ = gy1_ = -std::numeric_limits<double>::infinity();
  for (const NoFlyZone& nz : zones) {
    Zone z{};
    z.x0 = nz.lower().x();
    z.y0 = nz.lower().y();
    z.x1 = nz.upper().x();
    z.y1 = nz.upper().y();
    // Clipped like the FCL world (collision.cpp): the same answers for any segment within
    // ±kMaxCoordinate, and no overflow in the clipping arithmetic for a 1e308-tall zone.
    z.z0 = std::max(nz.z_min(), -Limits::kMaxCoordinate);
    z.z1 = std::min(nz.z_max(), Limits::kMaxCoordinate);
    z.cx = nz.center().x();
    z.cy = nz.center().y();
    z.r2 = nz.radius() * nz.radius();
    z.first = static_cast<int>(vertices_.size() / 2);
    z.count = nz.shape() == NoFlyZone::Shape::Cylinder ? 0 : static_cast<int>(nz.vertices().rows());
    for (int i = 0; i < z.count; ++i) {
      vertices_.push_back(nz.vertices()(i, 0));
      vertices_.push_back(nz.vertices()(i, 1));
    }
    zones_.push_back(z);
    gx0_ = std::min(gx0_, z.x0);
    gy0_ = std::min(gy0_, z.y0);
    gx1_ = std::max(gx1_, z.x1);
    gy1_ = std::max(gy1_, z.y1);
  }
  // Cells of about the size of a zone: a waypoint segment then meets a handful of zones. 8 to
  // 16 a side (measured: fewer instructions per plan than 4–8 or 16–32), the size a power of
  // two, so that finding a cell is an exact product rather than a division.
  const double extent = std::max({gx1_ - gx0_, gy1_ - gy0_, 1e-6});
  int exponent = 0;
  std::frexp(std::max(extent / 16.0, 1e-3), &exponent);
  cell_ = std::ldexp(1.0, exponent);  // the smallest power of two above extent / 16
  inv_cell_ = 1.0 / cell_;
  gnx_ = std::max(1, static_cast<int>(std::ceil((gx1_ - gx0_) * inv_cell_)));
  gny_ = std::max(1, static_cast<int>(std::ceil((gy1_ - gy0_) * inv_cell_)));
  auto cx = [&](double x) { return std::min(gnx_ - 1, std::max(0, static_cast<int>((x - gx0_) * inv_cell_))); };
  auto cy = [&](double y) { return std::min(gny_ - 1, std::max(0, static_cast<int>((y - gy0_) * inv_cell_))); };
  // Each cell's zones in index order as one flat list: count, then fill (a plan builds this
  // test for each of its problems, so no list per cell to allocate).
  const std::size_t n_cells = static_cast<std::size_t>(gnx_) * gny_;
  cells_.assign(n_cells + 1, 0);
  for (const Zone& z : zones_)
    for (int j = cy(z.y0); j <= cy(z.y1); ++j)
      for (int i = cx(z.x0); i <= cx(z.x1); ++i) ++cells_[static_cast<std::size_t>(j * gnx_ + i) + 1];
  for (std::size_t c = 0; c < n_cells; ++c) cells_[c + 1] += cells_[c];
  items_.resize(static_cast<std::size_t>(cells_[n_cells]));
  std::vector<int> next(cells_.begin(), cells_.end() - 1);
  for (std::size_t k = 0; k < zones_.size(); ++k) {
    const Zone& z = zones_[k];
    for (int j = cy(z.y0); j <= cy(z.y1); ++j)
      for (int i = cx(z.x0); i <= cx(z.x1); ++i)
        items_[static_cast<std::size_t>(next[static_cast<std::size_t>(j * gnx_ + i)]++)] = static_cast<int>(k);
  }
  if (zones_.size() <= static_cast<std::size_t>(kMaskZones)) {
    masks_.assign(n_cells, 0);
    for (std::size_t c = 0; c < n_cells; ++c)
      for (int k = cells_[c]; k < cells_[c + 1]; ++k) masks_[c] |= 1ULL << items_[static_cast<std::size_t>(k)];
  }
}

bool SegmentZoneIntersector::hits(int zone, const Vector3& a, const Vector3& b) const {
  return hits(zones_.at(static_cast<std::size_t>(zone)), a.data(), b.data());
}

bool SegmentZoneIntersector::hits(const Zone& z, const double* a, const double* b) const {
  // Footprint bounding boxes first.
  if (std::max(a[0], b[0]) < z.x0 || std::min(a[0], b[0]) > z.x1 || std::max(a[1], b[1]) < z.y0 ||
      std::min(a[1], b[1]) > z.y1)
    return false;
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  double t0 = 0.0, t1 = 1.0;
  // Clip to z_min <= z <= z_max.
  if (dz != 0.0) {
    double ta = (z.z0 - a[2]) / dz, tb = (z.z1 - a[2]) / dz;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  } else if (a[2] < z.z0 || a[2] > z.z1) {
    return false;
  }
  if (z.count == 0) {
    // Cylinder: closest point of the clipped 2-D segment to the centre.
    const double ux = z.cx - a[0], uy = z.cy - a[1];
    const double dd = dx * dx + dy * dy;
    double t = dd > 0.0 ? (ux * dx + uy * dy) / dd : t0;
    t = std::min(std::max(t, t0), t1);
    const double ex = a[0] + t * dx - z.cx, ey = a[1] + t * dy - z.cy;
    return ex * ex + ey * ey <= z.r2;
  }
  // Convex footprint, counter-clockwise: inside is left of every edge (Cyrus–Beck).
  const double* v = vertices_.data() + 2 * z.first;
  for (int i = 0; i < z.count; ++i) {
    const int j = i + 1 == z.count ? 0 : i + 1;
    const double vx = v[2 * i], vy = v[2 * i + 1];
    const double ex = v[2 * j] - vx, ey = v[2 * j + 1] - vy;
    // f(t) = e × (p(t) − v) >= 0 is inside this edge's half-plane.
    const double f0 = ex * (a[1] - vy) - ey * (a[0] - vx);
    const double df = ex * dy - ey * dx;
    if (df == 0.0) {
      if (f0 < 0.0) return false;
      continue;
    }
    const double t = -f0 / df;
    if (df > 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

bool SegmentZoneIntersector::hits_any(unsigned long long zones, const double* a, const double* b) const {
  for (; zones != 0; zones &= zones - 1)
    if (hits(zones_[static_cast<std::size_t>(__builtin_ctzll(zones))], a, b)) return true;
  return false;
}

bool SegmentZoneIntersector::segment_hits(const double* ab) const {
  const double *a = ab, *b = ab + 3;
  if (!masks_.empty()) {  // the zones of the cells under the segment's box, each once
    unsigned long long near = 0;
    near_zones(ab, 1, 1, &near);  // with stride 1 the structure of arrays is the point pair
    return hits_any(near, a, b);
  }
  const double lx = std::min(a[0], b[0]), hx = std::max(a[0], b[0]);
  const double ly = std::min(a[1], b[1]), hy = std::max(a[1], b[1]);
  if (hx < gx0_ || lx > gx1_ || hy < gy0_ || ly > gy1_) return false;
  // Clamped both ways: a segment on the grid's far edge (x = gx1_) lies in the last cell.
  const int i0 = std::min(gnx_ - 1, std::max(0, static_cast<int>((lx - gx0_) * inv_cell_)));
  const int i1 = std::min(gnx_ - 1, static_cast<int>((hx - gx0_) * inv_cell_));
  const int j0 = std::min(gny_ - 1, std::max(0, static_cast<int>((ly - gy0_) * inv_cell_)));
  const int j1 = std::min(gny_ - 1, static_cast<int>((hy - gy0_) * inv_cell_));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int c = j * gnx_ + i;
      for (int k = cells_[c]; k < cells_[c + 1]; ++k)
        if (hits(zones_[items_[k]], a, b)) return true;
    }
  return false;
}

int SegmentZoneIntersector::segments_hit(const double* w, int n) const {
  if (zones_.empty()) return 0;
  int count = 0;
  for (int s = 0; s + 1 < n; ++s) count += segment_hits(w + 3 * s);
  return count;
}

// The broad phase with the cells' masks (up to kMaskZones zones), for the segments from point
// s to s + 1 of `lanes` polylines (ax: the x of point s of the first, in the structure of
// arrays of the given stride; a single segment's point pair is stride 1): the zones of the (up
// to) four cells under each segment's box, or all of them when the box spans more cells
// (rare), none off the grid. The indices are clamped before the conversion, which gives the
// cells the zones were listed in wherever the box is on the grid, and no overflow elsewhere.
// No branch: across polylines the loop vectorizes.
HHPSO_ALWAYS_INLINE inline void SegmentZoneIntersector::near_zones(const double* __restrict ax, int stride, int lanes,
                                                                   unsigned long long* __restrict near) const {
  const double* __restrict ay = ax + stride, * __restrict bx = ax + 3 * stride, * __restrict by = ax + 4 * stride;
  const unsigned long long every = zones_.size() == 64 ? ~0ULL : (1ULL << zones_.size()) - 1;
  const double top_x = gnx_ - 1.0, top_y = gny_ - 1.0;
  const double gx0 = gx0_, gy0 = gy0_, gx1 = gx1_, gy1 = gy1_, inv = inv_cell_;
  const int gnx = gnx_;
  const unsigned long long* masks = masks_.data();
  for (int p = 0; p < lanes; ++p) {
    const double lx = std::min(ax[p], bx[p]), hx = std::max(ax[p], bx[p]);
    const double ly = std::min(ay[p], by[p]), hy = std::max(ay[p], by[p]);
    const bool on_grid = !(hx < gx0) & !(lx > gx1) & !(hy < gy0) & !(ly > gy1);
    const int i0 = static_cast<int>(std::min(std::max(0.0, (lx - gx0) * inv), top_x));
    const int i1 = static_cast<int>(std::min(std::max(0.0, (hx - gx0) * inv), top_x));
    const int j0 = static_cast<int>(std::min(std::max(0.0, (ly - gy0) * inv), top_y));
    const int j1 = static_cast<int>(std::min(std::max(0.0, (hy - gy0) * inv), top_y));
    const unsigned long long cells =
        masks[j0 * gnx + i0] | masks[j0 * gnx + i1] | masks[j1 * gnx + i0] | masks[j1 * gnx + i1];
    const unsigned long long wide = 0 - static_cast<unsigned long long>((i1 - i0 > 1) | (j1 - j0 > 1));
    near[p] = ((cells & ~wide) | (every & wide)) & (0 - static_cast<unsigned long long>(on_grid));
  }
}

void SegmentZoneIntersector::near_zones_baseline(const double* ax, int stride, int lanes,
                                                 unsigned long long* near) const {
  near_zones(ax, stride, lanes, near);
}

#if defined(HHPSO_X86_DISPATCH)
__attribute__((target("avx2"))) void SegmentZoneIntersector::near_zones_avx2(const double* ax, int stride, int lanes,
                                                                             unsigned long long* near) const {
  near_zones(ax, stride, lanes, near);
}
#endif

void SegmentZoneIntersector::segments_hit(const double* soa, int n, int stride, int count, int* out) const {
  for (int p = 0; p < count; ++p) out[p] = 0;
  if (zones_.empty()) return;
  auto point = [&](int i, int p, double* q) {
    for (int c = 0; c < 3; ++c) q[c] = soa[static_cast<std::size_t>(3 * i + c) * stride + p];
  };
  if (masks_.empty()) {  // many zones: one polyline after the other
    for (int p = 0; p < count; ++p) {
      double ab[6];
      point(0, p, ab + 3);
      for (int s = 0; s + 1 < n; ++s) {
        std::copy(ab + 3, ab + 6, ab);
        point(s + 1, p, ab + 3);
        out[p] += segment_hits(ab);
      }
    }
    return;
  }
  constexpr int kGroup = 64;
  unsigned long long near[kGroup];
  for (int p0 = 0; p0 < count; p0 += kGroup) {
    const int lanes = std::min(kGroup, count - p0);
    // Whole vectors of four where the stride has room: a lane read beyond `count` costs less
    // than the scalar remainder.
    const int read = std::min(stride - p0, (lanes + 3) / 4 * 4);
    for (int s = 0; s + 1 < n; ++s) {
      const double* ax = soa + static_cast<std::size_t>(3 * s) * stride + p0;
#if defined(HHPSO_X86_DISPATCH)
      if (active_isa() == Isa::Avx2) near_zones_avx2(ax, stride, read, near);
      else
#endif
        near_zones_baseline(ax, stride, read, near);
      for (int p = 0; p < lanes; ++p) {
        if (near[p] == 0) continue;
        double a[3], b[3];
        point(s, p0 + p, a);
        point(s + 1, p0 + p, b);
        out[p0 + p] += hits_any(near[p], a, b);
      }
    }
  }
}

int SegmentZoneIntersector::first_segment_hit(const double* w, int n) const {
  if (zones_.empty()) return -1;
  for (int s = 0; s + 1 < n; ++s)
    if (segment_hits(w + 3 * s)) return s;
  return -1;
}

}  // namespace hhpso
