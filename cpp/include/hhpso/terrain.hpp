#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "hhpso/isa.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// One octave of Perlin noise: `frequency` in cycles per metre, `amplitude` in metres.
struct PerlinLayer {
  double frequency = 0.0;
  double amplitude = 0.0;
};

/// A height grid over the map, read with linear interpolation on triangles.
///
/// Node (k, l) sits at x = x0 + l·spacing, y = y0 + k·spacing. Each cell is split by the
/// diagonal from (x_l, y_k) to (x_{l+1}, y_{k+1}); points outside the grid are clamped to
/// its border. The grid comes from one of three sources, kept so that a scenario file can
/// be written back as it was given: flat (all zeros), Perlin layers from a seed, or explicit.
class Terrain {
 public:
  enum class Source { Flat, Perlin, Grid };

  /// Flat ground at z = 0 covering [x0, x0 + width] × [y0, y0 + depth].
  static Terrain flat(double x0, double y0, double width, double depth, double spacing = 1.0);
  /// Sum of Perlin layers (each layer its own permutation drawn from `seed`), shifted so the
  /// lowest node is at z = 0.
  static Terrain perlin(double x0, double y0, double width, double depth, double spacing,
                        std::vector<PerlinLayer> layers, std::uint64_t seed);
  /// An explicit grid: heights(k, l) at y = y0 + k·spacing, x = x0 + l·spacing.
  static Terrain grid(double x0, double y0, double spacing, Eigen::MatrixXd heights);

  Terrain();  // flat 2×2 grid over the unit square

  /// Height at (x, y) by triangle interpolation; allocation-free and inline (the hot path
  /// reads it at every waypoint).
  double height(double x, double y) const {
    if (flat_) return 0.0;
    // A power-of-two spacing (the usual 1 m) divides exactly as a product.
    const Lookup g = lookup();
    return exact_inverse_ ? g.height<true>(x, y) : g.height<false>(x, y);
  }
  /// out[p] = height(x[p], y[p]) for p < count: the same values, in a loop without branches
  /// (it vectorizes, with gathers, where the caller is built for AVX2).
  HHPSO_ALWAYS_INLINE inline void heights(const double* x, const double* y, int count, double* out) const {
    // The constants copied out first: stores to out[] might otherwise overwrite them.
    const Lookup g = lookup();
    if (flat_) {
      for (int p = 0; p < count; ++p) out[p] = 0.0;
    } else if (exact_inverse_) {
      for (int p = 0; p < count; ++p) out[p] = g.height<true>(x[p], y[p]);
    } else {
      for (int p = 0; p < count; ++p) out[p] = g.height<false>(x[p], y[p]);
    }
  }
  /// `pick ? x : y` without a branch.
  static double select(bool pick, double x, double y) {
    std::uint64_t bx, by;
    std::memcpy(&bx, &x, sizeof bx);
    std::memcpy(&by, &y, sizeof by);
    const std::uint64_t mask = 0 - static_cast<std::uint64_t>(pick);
    const std::uint64_t bits = (bx & mask) | (by & ~mask);
    double out;
    std::memcpy(&out, &bits, sizeof out);
    return out;
  }
  /// Heights of many points (only x and y are read).
  Eigen::VectorXd heights(const Points& points) const;

  Source source() const { return source_; }
  bool is_flat() const { return flat_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  double spacing() const { return spacing_; }
  double width() const { return spacing_ * static_cast<double>(cols() - 1); }
  double depth() const { return spacing_ * static_cast<double>(rows() - 1); }
  Eigen::Index rows() const { return grid_.rows(); }  ///< nodes along y
  Eigen::Index cols() const { return grid_.cols(); }  ///< nodes along x
  const Eigen::MatrixXd& grid() const { return grid_; }
  double min_height() const { return min_height_; }
  double max_height() const { return max_height_; }
  /// The largest height difference between neighbouring nodes along x (a row's columns) and
  /// along y: no triangle's plane rises faster than these per grid unit on that axis.
  double max_rise_x() const { return max_rise_x_; }
  double max_rise_y() const { return max_rise_y_; }
  const std::vector<PerlinLayer>& layers() const { return layers_; }
  std::uint64_t seed() const { return seed_; }

  /// Lowest clearance (z − height) along the straight segment a→b, exact for the piecewise
  /// linear terrain: the clearance is linear between the points where the segment crosses
  /// grid lines or cell diagonals, so its minimum is at one of those points.
  double min_clearance_along(const Vector3& a, const Vector3& b) const;
  /// The same over every segment of a polyline of n points (row-major n × 3).
  double min_clearance_along(const double* points, int n) const;

 private:
  void finish();  // min/max, flat flag, the lookup's constants
  /// What the height lookup of a terrain that is not flat reads.
  struct Lookup {
    double x0, y0, inv_spacing, spacing, umax, vmax;
    const double* grid;
    int rows, cols;  // a grid has at most 4096² nodes: 32-bit indices, whose conversions
                     // vectorize (64-bit ones need AVX-512)
    /// x and y scaled to grid units by a product (kExactInverse) or a division.
    template <bool kExactInverse>
    HHPSO_ALWAYS_INLINE inline double height(double x, double y) const {
      double u = kExactInverse ? (x - x0) * inv_spacing : (x - x0) / spacing;
      double v = kExactInverse ? (y - y0) * inv_spacing : (y - y0) / spacing;
      // Clamp to the grid: outside points take the border's height. std::max(0.0, u) is
      // (0 < u ? u : 0), so NaN lands on 0 (a border height), never in an out-of-range
      // index; min and max compile to minsd/maxsd, not to branches.
      u = std::min(std::max(0.0, u), umax);
      v = std::min(std::max(0.0, v), vmax);
      const int l = std::min(static_cast<int>(u), cols - 2);
      const int k = std::min(static_cast<int>(v), rows - 2);
      const double a = u - static_cast<double>(l), b = v - static_cast<double>(k);
      // Column-major: (k, l), then (k + 1, l). One index each, so the loads vectorize as gathers.
      const int i00 = l * rows + k, i01 = i00 + 1, i10 = i00 + rows, i11 = i10 + 1;
      const double h00 = grid[i00], h01 = grid[i01], h10 = grid[i10], h11 = grid[i11];
      // The diagonal runs from (x_l, y_k) to (x_{l+1}, y_{k+1}): a >= b is the lower-right
      // triangle. Both planes, then a select by bit mask: which triangle is a coin toss
      // along a path, and a mispredicted branch (what the compiler makes of `?:` here)
      // costs more than the three extra operations.
      const double lower_right = h00 + a * (h10 - h00) + b * (h11 - h10);
      const double upper_left = h00 + b * (h01 - h00) + a * (h11 - h01);
      return select(a >= b, lower_right, upper_left);
    }
  };
  Lookup lookup() const {
    return {x0_,
            y0_,
            inv_spacing_,
            spacing_,
            umax_,
            vmax_,
            grid_.data(),
            static_cast<int>(grid_.rows()),
            static_cast<int>(grid_.cols())};
  }

  Source source_ = Source::Flat;
  double x0_ = 0.0, y0_ = 0.0, spacing_ = 1.0;
  Eigen::MatrixXd grid_;  // rows along y, cols along x
  std::vector<PerlinLayer> layers_;
  std::uint64_t seed_ = 0;
  double min_height_ = 0.0, max_height_ = 0.0;
  double max_rise_x_ = 0.0, max_rise_y_ = 0.0;
  bool flat_ = true;
  double umax_ = 1.0, vmax_ = 1.0;  // the last node in grid units
  double inv_spacing_ = 1.0;
  bool exact_inverse_ = true;  // spacing is a power of two: * inv_spacing_ == / spacing_
};

}  // namespace hhpso
