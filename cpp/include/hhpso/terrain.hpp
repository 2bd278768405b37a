#pragma once

#include <cstdint>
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

  /// Height at (x, y) by triangle interpolation; allocation-free.
  double height(double x, double y) const {
    if (flat_) return 0.0;
    return interpolate(x, y);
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
  double interpolate(double x, double y) const;
  void finish();  // min/max, flat flag

  Source source_ = Source::Flat;
  double x0_ = 0.0, y0_ = 0.0, spacing_ = 1.0;
  Eigen::MatrixXd grid_;  // rows along y, cols along x
  std::vector<PerlinLayer> layers_;
  std::uint64_t seed_ = 0;
  double min_height_ = 0.0, max_height_ = 0.0;
  bool flat_ = true;
};

}  // namespace hhpso
