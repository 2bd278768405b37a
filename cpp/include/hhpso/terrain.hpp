#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <Eigen/Core>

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
    // Grid units; a power-of-two spacing (the usual 1 m) divides exactly as a product.
    double u = exact_inverse_ ? (x - x0_) * inv_spacing_ : (x - x0_) / spacing_;
    double v = exact_inverse_ ? (y - y0_) * inv_spacing_ : (y - y0_) / spacing_;
    // Clamp to the grid: outside points take the border's height. std::max(0.0, u) is
    // (0 < u ? u : 0), so NaN lands on 0 (a border height), never in an out-of-range index;
    // min and max compile to minsd/maxsd, not to branches.
    u = std::min(std::max(0.0, u), umax_);
    v = std::min(std::max(0.0, v), vmax_);
    const Eigen::Index cols = grid_.cols(), rows = grid_.rows();
    const Eigen::Index l = std::min<Eigen::Index>(static_cast<Eigen::Index>(u), cols - 2);
    const Eigen::Index k = std::min<Eigen::Index>(static_cast<Eigen::Index>(v), rows - 2);
    const double a = u - static_cast<double>(l), b = v - static_cast<double>(k);
    const double* col = grid_.data() + l * rows + k;  // column-major: (k, l), then (k + 1, l)
    const double h00 = col[0], h01 = col[1], h10 = col[rows], h11 = col[rows + 1];
    // The diagonal runs from (x_l, y_k) to (x_{l+1}, y_{k+1}): a >= b is the lower-right
    // triangle. Both planes, then a select by bit mask: which triangle is a coin toss along a
    // path, and a mispredicted branch (what the compiler makes of `?:` here) costs more than
    // the three extra operations.
    const double lower_right = h00 + a * (h10 - h00) + b * (h11 - h10);
    const double upper_left = h00 + b * (h01 - h00) + a * (h11 - h01);
    return select(a >= b, lower_right, upper_left);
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

  Source source_ = Source::Flat;
  double x0_ = 0.0, y0_ = 0.0, spacing_ = 1.0;
  Eigen::MatrixXd grid_;  // rows along y, cols along x
  std::vector<PerlinLayer> layers_;
  std::uint64_t seed_ = 0;
  double min_height_ = 0.0, max_height_ = 0.0;
  bool flat_ = true;
  double umax_ = 1.0, vmax_ = 1.0;  // the last node in grid units
  double inv_spacing_ = 1.0;
  bool exact_inverse_ = true;       // spacing is a power of two: * inv_spacing_ == / spacing_
};

}  // namespace hhpso
