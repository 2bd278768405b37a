// The terrain's surface for the certification (terrain_surface.hpp): the grid of nodes with
// its skirts, the pyramid of block heights, and the search for the nearest triangle.
#include "terrain_surface.hpp"

#include <algorithm>
#include <array>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>

#include "fcl_distance.hpp"
#include "segment_bounds.hpp"

namespace hhpso::detail {
namespace {

int blocks(int cells, int size) { return (cells + size - 1) / size; }

}  // namespace

TerrainSurface::TerrainSurface(const Terrain& terrain, const WorldBox& box)
    : terrain_(terrain), flat_(terrain.is_flat()) {
  // Flat ground is one cell over the grid's extent.
  const int grid_rows = flat_ ? 2 : static_cast<int>(terrain.rows());
  const int grid_cols = flat_ ? 2 : static_cast<int>(terrain.cols());
  const double sx = flat_ ? terrain.width() : terrain.spacing(), sy = flat_ ? terrain.depth() : terrain.spacing();
  const double gx0 = terrain.x0(), gy0 = terrain.y0();
  const auto axis = [](double lo, double hi, double g0, double step, double g1, int nodes, std::vector<double>& out) {
    const bool before = lo < g0;
    out.reserve(static_cast<std::size_t>(nodes) + 2);
    if (before) out.push_back(lo);
    for (int i = 0; i + 1 < nodes; ++i) out.push_back(g0 + static_cast<double>(i) * step);
    out.push_back(g1);
    if (hi > g1) out.push_back(hi);
    return static_cast<int>(before);
  };
  col_offset_ = axis(box.x_min, box.x_max, gx0, sx, gx0 + terrain.width(), grid_cols, xs_);
  row_offset_ = axis(box.y_min, box.y_max, gy0, sy, gy0 + terrain.depth(), grid_rows, ys_);
  cols_ = static_cast<int>(xs_.size());
  rows_ = static_cast<int>(ys_.size());
  // The finest level: a block's highest node. The skirts' nodes repeat the border's, so a
  // block's nodes are the grid's over its index range clamped to the grid.
  const int cells_x = cols_ - 1, cells_y = rows_ - 1;
  Level fine;
  fine.nx = blocks(cells_x, kBlock);
  fine.ny = blocks(cells_y, kBlock);
  fine.highest.assign(static_cast<std::size_t>(fine.nx) * static_cast<std::size_t>(fine.ny), 0.0);
  if (!flat_) {
    const Eigen::MatrixXd& g = terrain_.grid();
    const auto grid_index = [](int node, int offset, Eigen::Index n) {
      return std::clamp<Eigen::Index>(node - offset, 0, n - 1);
    };
    for (int by = 0; by < fine.ny; ++by) {
      const Eigen::Index k0 = grid_index(by * kBlock, row_offset_, g.rows());
      const Eigen::Index k1 = grid_index(std::min((by + 1) * kBlock, cells_y), row_offset_, g.rows());
      for (int bx = 0; bx < fine.nx; ++bx) {
        const Eigen::Index l0 = grid_index(bx * kBlock, col_offset_, g.cols());
        const Eigen::Index l1 = grid_index(std::min((bx + 1) * kBlock, cells_x), col_offset_, g.cols());
        fine.highest[static_cast<std::size_t>(by * fine.nx + bx)] =
            g.block(k0, l0, k1 - k0 + 1, l1 - l0 + 1).maxCoeff();
      }
    }
  }
  levels_.push_back(std::move(fine));
  while (levels_.back().nx > 1 || levels_.back().ny > 1) {
    const Level& below = levels_.back();
    Level up;
    up.nx = blocks(below.nx, 2);
    up.ny = blocks(below.ny, 2);
    up.highest.assign(static_cast<std::size_t>(up.nx) * static_cast<std::size_t>(up.ny), -INFINITY);
    for (int by = 0; by < below.ny; ++by)
      for (int bx = 0; bx < below.nx; ++bx) {
        double& top = up.highest[static_cast<std::size_t>((by / 2) * up.nx + bx / 2)];
        top = std::max(top, below.highest[static_cast<std::size_t>(by * below.nx + bx)]);
      }
    levels_.push_back(std::move(up));
  }
}

double TerrainSurface::height(int k, int l) const {
  if (flat_) return 0.0;
  const Eigen::MatrixXd& g = terrain_.grid();
  return g(std::clamp<Eigen::Index>(k - row_offset_, 0, g.rows() - 1),
           std::clamp<Eigen::Index>(l - col_offset_, 0, g.cols() - 1));
}

/// One capsule's search: the blocks in the order of their bounds, nearest first, each block
/// skipped when its bound is no nearer than the least distance so far (`best`).
struct TerrainSurface::Query {
  const TerrainSurface& s;
  Vector3 a, d;  // the segment a + t·d, t in [0, 1]
  double radius;
  double best;
  fcl::detail::GJKSolver_libccd<double> solver;
  fcl::Capsuled capsule;
  fcl::Sphered sphere;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  bool point;

  Query(const TerrainSurface& surface, const Vector3& from, const Vector3& to, double r, double cutoff)
      : s(surface), a(from), d(to - from), radius(r), best(cutoff), capsule(r, d.norm()), sphere(r) {
    solver.distance_tolerance = fcl_distance_request().distance_tolerance;  // as fcl::distance sets it
    const double length = d.norm();
    point = length < 1e-12;
    pose.translation() = point ? a : Vector3(a + d / 2);
    if (!point)  // FCL's capsule lies along its local z axis, centred at the origin
      pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
  }

  bool done() const { return best <= 0; }  // in contact: nothing is nearer

  /// A lower bound on the capsule's distance to anything over [x0, x1] × [y0, y1] no higher
  /// than `top`: for p on the segment and q there, |p − q|² >= dxy² + (p_z − q_z)², dxy the
  /// segment's horizontal distance to the rectangle; a p horizontally farther than best + r
  /// from it is too far to matter, the others are at least as high as the lowest of them.
  double bound(double x0, double x1, double y0, double y1, double top) const {
    double t0 = 0, t1 = 1;
    if (!within_reach(x0, x1, y0, y1, t0, t1)) return INFINITY;
    const double low = std::min(a.z() + t0 * d.z(), a.z() + t1 * d.z());
    const double rise = std::max(low - top, 0.0);
    const double dxy = segment_rect_distance(a.x(), a.y(), d.x(), d.y(), x0, x1, y0, y1);
    return norm2(dxy, rise) - radius;
  }
  /// The part [t0, t1] of the segment horizontally within best + r of [x0, x1] × [y0, y1] (a
  /// square about it, holding the disc); false when none is.
  bool within_reach(double x0, double x1, double y0, double y1, double& t0, double& t1) const {
    const double reach = best + radius;
    return clip_to_slab(x0 - reach, x1 + reach, a.x(), d.x(), t0, t1) &&
           clip_to_slab(y0 - reach, y1 + reach, a.y(), d.y(), t0, t1);
  }
  bool skipped(double b) const { return b - kBoundSlack >= best; }

  /// FCL's distance to the triangle, unless the part [t0, t1] of the segment that matters
  /// lies above the triangle's plane by no less than best (the triangle is in the plane).
  void triangle(const Vector3& p1, const Vector3& p2, const Vector3& p3, double t0, double t1) {
    const Vector3 up = (p2 - p1).cross(p3 - p1).normalized();  // counter-clockwise seen from above
    const double above = std::min(up.dot(a + t0 * d - p1), up.dot(a + t1 * d - p1));
    if (skipped(above - radius)) return;
    double dist = 0;
    const bool apart = point ? s_distance(sphere, p1, p2, p3, dist) : s_distance(capsule, p1, p2, p3, dist);
    best = std::min(best, apart ? std::max(dist, 0.0) : 0.0);
  }
  template <class Shape>
  bool s_distance(const Shape& shape, const Vector3& p1, const Vector3& p2, const Vector3& p3, double& dist) const {
    return solver.shapeTriangleDistance(shape, pose, p1, p2, p3, &dist);
  }

  void cell(int k, int l) {
    const double h00 = s.height(k, l), h01 = s.height(k, l + 1), h10 = s.height(k + 1, l), h11 = s.height(k + 1, l + 1);
    const double x0 = s.xs_[static_cast<std::size_t>(l)], x1 = s.xs_[static_cast<std::size_t>(l) + 1];
    const double y0 = s.ys_[static_cast<std::size_t>(k)], y1 = s.ys_[static_cast<std::size_t>(k) + 1];
    if (skipped(bound(x0, x1, y0, y1, std::max({h00, h01, h10, h11})))) return;
    double t0 = 0, t1 = 1;
    within_reach(x0, x1, y0, y1, t0, t1);  // the bound found some
    const Vector3 p00(x0, y0, h00), p01(x1, y0, h01), p10(x0, y1, h10), p11(x1, y1, h11);
    triangle(p00, p01, p11, t0, t1);               // lower right
    if (!done()) triangle(p00, p11, p10, t0, t1);  // upper left
  }

  /// Block (bx, by) of `level`, whose bound was below best.
  void block(int level, int bx, int by) {
    const int cells_x = s.cols_ - 1, cells_y = s.rows_ - 1;
    if (level == 0) {
      const int k1 = std::min(s.first_cell(0, by + 1), cells_y), l1 = std::min(s.first_cell(0, bx + 1), cells_x);
      for (int k = s.first_cell(0, by); k < k1 && !done(); ++k)
        for (int l = s.first_cell(0, bx); l < l1 && !done(); ++l) cell(k, l);
      return;
    }
    const Level& below = s.levels_[static_cast<std::size_t>(level - 1)];
    std::array<std::pair<double, int>, 4> children;
    int n = 0;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const int cx = 2 * bx + i, cy = 2 * by + j;
        if (cx >= below.nx || cy >= below.ny) continue;
        const double b = block_bound(level - 1, cx, cy);
        if (!skipped(b)) children[static_cast<std::size_t>(n++)] = {b, cy * below.nx + cx};
      }
    for (int c = 1; c < n; ++c)  // nearest first (insertion sort of at most four)
      for (int j = c; j > 0 && children[static_cast<std::size_t>(j)] < children[static_cast<std::size_t>(j - 1)]; --j)
        std::swap(children[static_cast<std::size_t>(j)], children[static_cast<std::size_t>(j - 1)]);
    for (int c = 0; c < n && !done(); ++c)
      if (!skipped(children[static_cast<std::size_t>(c)].first))
        block(level - 1, children[static_cast<std::size_t>(c)].second % below.nx,
              children[static_cast<std::size_t>(c)].second / below.nx);
  }

  double block_bound(int level, int bx, int by) const {
    const Level& at = s.levels_[static_cast<std::size_t>(level)];
    const int l0 = s.first_cell(level, bx), l1 = std::min(s.first_cell(level, bx + 1), s.cols_ - 1);
    const int k0 = s.first_cell(level, by), k1 = std::min(s.first_cell(level, by + 1), s.rows_ - 1);
    return bound(s.xs_[static_cast<std::size_t>(l0)], s.xs_[static_cast<std::size_t>(l1)],
                 s.ys_[static_cast<std::size_t>(k0)], s.ys_[static_cast<std::size_t>(k1)],
                 at.highest[static_cast<std::size_t>(by * at.nx + bx)]);
  }
};

double TerrainSurface::capsule_distance(const Vector3& a, const Vector3& b, double radius, double cutoff) const {
  Query q(*this, a, b, radius, cutoff);
  const int top = static_cast<int>(levels_.size()) - 1;
  if (!q.skipped(q.block_bound(top, 0, 0))) q.block(top, 0, 0);
  return q.best;
}

}  // namespace hhpso::detail
