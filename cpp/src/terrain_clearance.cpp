// The terrain's clearance along segments (Terrain::min_clearance_along, hhpso/terrain.hpp):
// the strict check that no flown segment dips below H_safe between the waypoints. The grid
// itself (its sources, the height lookup) is terrain.cpp.
#include "hhpso/terrain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "hhpso/isa.hpp"

namespace hhpso {

namespace {

// The clearance along a segment a→b is linear between the points where the segment crosses
// a grid line (u or v = const, in grid units) or a cell diagonal (u − v = const), so its
// minimum is at one of those crossings or at an end. The walks below evaluate the clearance
// there as p = a + t·(b − a), clearance = p.z − height(p.x, p.y), with t = (g − s0) / (s1 − s0)
// for the line g: the pruned walk computes every value it does compute with exactly these
// operations, so it finds the same minimum, to the bit, as the plain walk.

/// One family of lines: s = u, v or u − v from s0 (at a) to s1 (at b); the lines g are the
/// integers in [lo, hi]. Only lines inside the grid can be kinks: outside it the height is
/// the clamped border's, whose kinks are where the other coordinate crosses a grid line. So
/// each walk is bounded by the grid's size, however far the segment reaches.
struct Family {
  double s0 = 0, s1 = 0, lo = 0, hi = 0;
  Family() = default;
  Family(double s0_, double s1_, double g_min, double g_max)
      : s0(s0_), s1(s1_), lo(std::max(std::min(s0_, s1_), g_min)), hi(std::min(std::max(s0_, s1_), g_max)) {}
};

struct Segment {
  const double* a;
  double d[3];        // b − a
  double u[2], v[2];  // grid units at a and b
  Segment(const double* a_, const double* b, const double* u_, const double* v_)
      : a(a_), d{b[0] - a_[0], b[1] - a_[1], b[2] - a_[2]}, u{u_[0], u_[1]}, v{v_[0], v_[1]} {}
  double clearance(const Terrain& terrain, double t) const {
    const double px = a[0] + t * d[0], py = a[1] + t * d[1], pz = a[2] + t * d[2];
    return pz - terrain.height(px, py);
  }
};

/// The families of lines that segment `seg` can cross.
void families(const Terrain& terrain, const Segment& seg, Family* out) {
  const double umax = static_cast<double>(terrain.cols() - 1), vmax = static_cast<double>(terrain.rows() - 1);
  out[0] = Family(seg.u[0], seg.u[1], 0.0, umax);
  out[1] = Family(seg.v[0], seg.v[1], 0.0, vmax);
  out[2] = Family(seg.u[0] - seg.v[0], seg.u[1] - seg.v[1], -vmax, umax);
}

/// Lowers `lowest` by the clearance at every interior crossing of the segment, in the order
/// the minimum has always been taken (which matters only for NaN).
void every_crossing(const Terrain& terrain, const Segment& seg, double& lowest) {
  Family fams[3];
  families(terrain, seg, fams);
  for (const Family& f : fams) {
    if (f.s0 == f.s1) continue;
    for (double g = std::ceil(f.lo); g <= f.hi; g += 1.0) {
      const double t = (g - f.s0) / (f.s1 - f.s0);
      if (t > 0.0 && t < 1.0) lowest = std::min(lowest, seg.clearance(terrain, t));
    }
  }
}

/// The plain walk over one segment: its ends, then every crossing.
double plain_walk(const Terrain& terrain, const double* a, const double* b) {
  const double s = terrain.spacing();
  const double u[2] = {(a[0] - terrain.x0()) / s, (b[0] - terrain.x0()) / s};
  const double v[2] = {(a[1] - terrain.y0()) / s, (b[1] - terrain.y0()) / s};
  const Segment seg(a, b, u, v);
  double best = std::min(seg.clearance(terrain, 0.0), seg.clearance(terrain, 1.0));
  if (!terrain.is_flat()) every_crossing(terrain, seg, best);
  return best;
}

/// The crossings a walk keeps, gathered in a buffer and evaluated a buffer at a time, in
/// loops without branches that vectorize (with gathers for the height lookups where the CPU
/// has AVX2). Each point is computed as Segment::clearance computes it, so the values are
/// the same to the bit; the minimum does not depend on the order (no NaN reaches a walk).
class Crossings {
 public:
  Crossings(const Terrain& terrain, double& lowest) : terrain_(terrain), lowest_(lowest) {}
  Crossings(const Crossings&) = delete;
  Crossings& operator=(const Crossings&) = delete;

  /// The crossing at t, taken as is when t is inside (0, 1). Rounding can put a crossing
  /// that lies on an end at t <= 0 or t >= 1: clamped, it is that end, whose clearance is
  /// already counted (a + 0·d and a + 1·d, as the ends are computed), so the minimum is the
  /// same as when it is skipped, and there is no branch.
  void add(const Segment& seg, double t) {
    t = std::min(std::max(t, 0.0), 1.0);
    x_[count_] = seg.a[0] + t * seg.d[0];
    y_[count_] = seg.a[1] + t * seg.d[1];
    z_[count_] = seg.a[2] + t * seg.d[2];
    if (++count_ == kCapacity) flush();
  }
  /// Lowers `lowest` by the buffered crossings.
  void flush() {
    if (count_ == 0) return;
#if defined(HHPSO_X86_DISPATCH)
    if (active_isa() == Isa::Avx2) {
      lowest_ = lowest_avx2(terrain_, x_, y_, z_, h_, count_, lowest_);
      count_ = 0;
      return;
    }
#endif
    lowest_ = lowest_of(terrain_, x_, y_, z_, h_, count_, lowest_);
    count_ = 0;
  }

 private:
  static constexpr int kCapacity = 64;

  // __restrict: the buffers do not overlap, which the loops need to vectorize.
  HHPSO_ALWAYS_INLINE static inline double lowest_of(const Terrain& terrain, const double* __restrict x,
                                                     const double* __restrict y, const double* __restrict z,
                                                     double* __restrict h, int count, double lowest) {
    terrain.heights(x, y, count, h);
    for (int i = 0; i < count; ++i) h[i] = z[i] - h[i];
    for (int i = 0; i < count; ++i) lowest = std::min(lowest, h[i]);
    return lowest;
  }
#if defined(HHPSO_X86_DISPATCH)
  __attribute__((target("avx2"))) static double lowest_avx2(const Terrain& terrain, const double* x, const double* y,
                                                            const double* z, double* h, int count, double lowest) {
    return lowest_of(terrain, x, y, z, h, count, lowest);
  }
#endif

  const Terrain& terrain_;
  double& lowest_;
  int count_ = 0;
  double x_[kCapacity], y_[kCapacity], z_[kCapacity], h_[kCapacity];
};

/// The pruned walk over the interior crossings of a polyline's segments: it skips the
/// crossings that cannot be below the lowest clearance found so far, first by a bound over
/// the whole segment (its lower end against the terrain's highest point), then by bounds
/// over pieces of about kPieceCells grid cells (the piece's lower end against the highest
/// grid node of the cells under it). The bounds are lowered by a margin far larger than the
/// rounding of the arithmetic, so a skipped crossing is never below `lowest`.
class PrunedWalk {
 public:
  /// xy_mag, z_mag: the largest |x| or |y|, and |z|, of the points walked. False from
  /// usable() when they are too large for the margin's error analysis.
  PrunedWalk(const Terrain& terrain, double xy_mag, double z_mag) : terrain_(terrain) {
    // In grid units, below which |u|, |v|, |u − v| and their spans stay.
    const double uv_mag = (4.0 * xy_mag + std::abs(terrain.x0()) + std::abs(terrain.y0())) / terrain.spacing();
    usable_ = uv_mag <= 1e9 && z_mag <= 1e300;
    // How far a computed point can be from the exact one, in grid units: a few ulp of the
    // magnitudes in p = a + t·d and u = (x − x0) / s, and of t (a piece's ends, and the
    // piece a crossing belongs to by its t) times the span. A triangle's plane rises at
    // most the terrain's range per grid unit on each axis, so that moves the height by at
    // most 2·range·uv_error. Everything else (p.z, the interpolation, the final subtraction,
    // the bound itself) is a few ulp of the magnitudes, far below 1e-9 of them.
    const double uv_error = 1e-14 * (uv_mag + 1.0);
    const double h_mag = std::max(std::abs(terrain.min_height()), std::abs(terrain.max_height()));
    margin_ = 1e-9 * (1.0 + 2.0 * z_mag + h_mag) + 8.0 * uv_error * (terrain.max_height() - terrain.min_height());
    highest_ = terrain.max_height();
    rise_u_ = terrain.max_rise_x();
    rise_v_ = terrain.max_rise_y();
  }
  bool usable() const { return usable_; }

  /// Passes `crossings` the segment's interior crossings that may be below `lowest`; c0 and
  /// c1 are its clearances at t = 0 and 1.
  void interior(const Segment& seg, double c0, double c1, Crossings& crossings, const double& lowest) const {
    const double za = seg.a[2], zb = seg.a[2] + seg.d[2];
    if (std::min(za, zb) - highest_ - margin_ >= lowest) return;
    // The clearance changes along the segment by at most `rise` over the whole of t (its
    // own climb, and the steepest a triangle rises per grid unit times the grid units it
    // crosses), so nowhere on it is it below (c0 + c1 − rise) / 2. On low paths this skips
    // most short segments with no lookup at all.
    const double rise =
        std::abs(seg.d[2]) + rise_u_ * std::abs(seg.u[1] - seg.u[0]) + rise_v_ * std::abs(seg.v[1] - seg.v[0]);
    if (0.5 * (c0 + c1 - rise) - margin_ >= lowest) return;
    const double span = std::max(std::abs(seg.u[1] - seg.u[0]), std::abs(seg.v[1] - seg.v[0]));
    // span <= 2e9 (usable), so the count fits an int before the cap.
    const int pieces = span > kPieceCells ? static_cast<int>(std::min(kMaxPieces, std::ceil(span / kPieceCells))) : 1;
    Family fams[3];
    families(terrain_, seg, fams);
    double c_start = c0;  // the clearance at the piece's start
    for (int p = 0; p < pieces; ++p) {
      const double t0 = static_cast<double>(p) / pieces, t1 = static_cast<double>(p + 1) / pieces;
      // The same bound over the piece, from the clearances at its ends.
      const double c_end = p + 1 == pieces ? c1 : seg.clearance(terrain_, t1);
      const bool below = 0.5 * (c_start + c_end - rise / pieces) - margin_ < lowest;
      c_start = c_end;
      if (!below || piece_bound(seg, t0, t1, lowest) >= lowest) continue;
      for (const Family& f : fams) {
        if (f.s0 == f.s1) continue;
        // The lines whose crossing falls in this piece by its own t: such a line is within
        // a few ulp of the piece's stretch of s, which eps covers.
        double first = std::ceil(f.lo), last = f.hi;
        if (pieces > 1) {
          const double sa = f.s0 + t0 * (f.s1 - f.s0), sb = f.s0 + t1 * (f.s1 - f.s0);
          const double eps = 1e-14 * (1.0 + std::abs(f.s0) + std::abs(f.s1));
          first = std::max(first, std::ceil(std::min(sa, sb) - eps));
          last = std::min(last, std::max(sa, sb) + eps);
        }
        // A crossing that two pieces both take (near their common end) is evaluated twice,
        // which leaves the minimum as it is.
        for (double g = first; g <= last; g += 1.0) crossings.add(seg, (g - f.s0) / (f.s1 - f.s0));
      }
    }
  }

 private:
  static constexpr double kMaxPieces = 64;
  static constexpr double kPieceCells = 4.0;

  /// A lower bound on the clearance over the piece t in [t0, t1]: its lower end against the
  /// whole terrain when that already reaches `lowest`, else against the highest node of the
  /// cells it crosses.
  double piece_bound(const Segment& seg, double t0, double t1, double lowest) const {
    const double z_low = std::min(seg.a[2] + t0 * seg.d[2], seg.a[2] + t1 * seg.d[2]) - margin_;
    if (z_low - highest_ >= lowest) return z_low - highest_;
    Eigen::Index l0, l1, k0, k1;
    const double du = seg.u[1] - seg.u[0], dv = seg.v[1] - seg.v[0];
    node_range(seg.u[0] + t0 * du, seg.u[0] + t1 * du, terrain_.cols(), l0, l1);
    node_range(seg.v[0] + t0 * dv, seg.v[0] + t1 * dv, terrain_.rows(), k0, k1);
    return z_low - highest_node(l0, l1, k0, k1);
  }

  /// The highest grid node in columns l0..l1, rows k0..k1. A piece spans at most
  /// kPieceCells + 2 rows (unless capped by kMaxPieces): then each column reads a fixed
  /// window of kWindow consecutive rows that holds k0..k1 (more nodes can only raise the
  /// maximum, which keeps it a bound), an inner loop without a data-dependent exit to
  /// mispredict.
  double highest_node(Eigen::Index l0, Eigen::Index l1, Eigen::Index k0, Eigen::Index k1) const {
    constexpr int kWindow = static_cast<int>(kPieceCells) + 2;
    const Eigen::Index rows = terrain_.rows();
    const double* g = terrain_.grid().data();  // column-major: (k, l) at l·rows + k
    if (k1 - k0 < kWindow && rows >= kWindow) {
      const double* column = g + l0 * rows + std::min(k0, rows - kWindow);
      double h[kWindow];
      for (int j = 0; j < kWindow; ++j) h[j] = column[j];
      for (Eigen::Index l = l0 + 1; l <= l1; ++l) {
        column += rows;
        for (int j = 0; j < kWindow; ++j) h[j] = column[j] > h[j] ? column[j] : h[j];
      }
      double top = h[0];
      for (int j = 1; j < kWindow; ++j) top = h[j] > top ? h[j] : top;
      return top;
    }
    double top = g[l0 * rows + k0];
    for (Eigen::Index l = l0; l <= l1; ++l)
      for (Eigen::Index k = k0; k <= k1; ++k) top = g[l * rows + k] > top ? g[l * rows + k] : top;
    return top;
  }

  /// The nodes [first, last] of the cells that the lookup uses between grid coordinates s0
  /// and s1 (clamped to the grid as the lookup clamps).
  static void node_range(double s0, double s1, Eigen::Index nodes, Eigen::Index& first, Eigen::Index& last) {
    const double top = static_cast<double>(nodes - 1);
    const double lo = std::min(std::max(std::min(s0, s1), 0.0), top);
    const double hi = std::min(std::max(std::max(s0, s1), 0.0), top);
    first = std::min<Eigen::Index>(static_cast<Eigen::Index>(lo), nodes - 2);
    last = std::min<Eigen::Index>(static_cast<Eigen::Index>(hi) + 1, nodes - 1);
  }

  const Terrain& terrain_;
  bool usable_ = false;
  double margin_ = 0, highest_ = 0, rise_u_ = 0, rise_v_ = 0;
};

}  // namespace

double Terrain::min_clearance_along(const Vector3& a, const Vector3& b) const {
  const double points[6] = {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
  return min_clearance_along(points, 2);
}

double Terrain::min_clearance_along(const double* points, int n) const {
  double lowest = std::numeric_limits<double>::infinity();
  if (n < 2) return lowest;
  double xy_mag = 0.0, z_mag = 0.0;
  bool moderate = true;  // no NaN, no infinity, nothing near overflow
  for (int i = 0; i < n; ++i) {
    const double x = std::abs(points[3 * i]), y = std::abs(points[3 * i + 1]), z = std::abs(points[3 * i + 2]);
    moderate = moderate && x <= 1e300 && y <= 1e300 && z <= 1e300;
    xy_mag = std::max(xy_mag, std::max(x, y));
    z_mag = std::max(z_mag, z);
  }
  if (!moderate) {
    // Segment by segment with the plain walk, as the minimum has always been taken
    // (std::min keeps a NaN met first).
    for (int i = 0; i + 1 < n; ++i) lowest = std::min(lowest, plain_walk(*this, points + 3 * i, points + 3 * i + 3));
    return lowest;
  }
  // Every clearance is a number, so the minimum does not depend on the order they are met
  // in: the ends of a chunk of segments first, which gives the walks a low bar to prune
  // against, then the walk over those segments.
  // A segment's far end a + 1·(b − a) is usually the next one's near end b + 0·(c − b) to
  // the bit; then its clearance is the same and is computed once.
  const PrunedWalk walk(*this, xy_mag, z_mag);
  Crossings crossings(*this, lowest);
  constexpr int kChunk = 128;
  double near_end[kChunk], far_end[kChunk];  // the clearances at t = 0 and 1
  const double none[2] = {0.0, 0.0};
  double end[3] = {0.0, 0.0, 0.0}, end_clearance = 0.0;
  double u[2], v[2];
  u[1] = (points[0] - x0_) / spacing_, v[1] = (points[1] - y0_) / spacing_;
  for (int i0 = 0; i0 + 1 < n; i0 += kChunk) {
    const int i1 = std::min(n - 1, i0 + kChunk);
    for (int i = i0; i < i1; ++i) {
      const Segment seg(points + 3 * i, points + 3 * i + 3, none, none);
      const double start[3] = {seg.a[0] + 0.0 * seg.d[0], seg.a[1] + 0.0 * seg.d[1], seg.a[2] + 0.0 * seg.d[2]};
      const bool shared =
          i > 0 && start[0] == end[0] && start[1] == end[1] && std::memcmp(&start[2], &end[2], sizeof(double)) == 0;
      near_end[i - i0] = shared ? end_clearance : seg.clearance(*this, 0.0);
      for (int c = 0; c < 3; ++c) end[c] = seg.a[c] + 1.0 * seg.d[c];
      far_end[i - i0] = end_clearance = seg.clearance(*this, 1.0);
      lowest = std::min(lowest, std::min(near_end[i - i0], far_end[i - i0]));
    }
    if (flat_) continue;
    for (int i = i0; i < i1; ++i) {
      // Grid units as the plain walk computes them; b's are the next segment's a's.
      const double* b = points + 3 * i + 3;
      u[0] = u[1], v[0] = v[1];
      u[1] = (b[0] - x0_) / spacing_, v[1] = (b[1] - y0_) / spacing_;
      const Segment seg(points + 3 * i, b, u, v);
      if (walk.usable()) walk.interior(seg, near_end[i - i0], far_end[i - i0], crossings, lowest);
      else every_crossing(*this, seg, lowest);
    }
  }
  crossings.flush();
  return lowest;
}

}  // namespace hhpso
