#include "hhpso/terrain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

/// Ken Perlin's improved noise in 2-D with a permutation drawn from a seed; range ≈ [−1, 1].
class PerlinNoise {
 public:
  explicit PerlinNoise(std::uint64_t seed) {
    std::array<int, 256> p;
    std::iota(p.begin(), p.end(), 0);
    std::mt19937_64 rng(seed);
    // Fisher–Yates with our own index draw: std::shuffle's algorithm is unspecified, and the
    // terrain must be the same on every standard library.
    for (int i = 255; i > 0; --i) {
      const int j = static_cast<int>(rng() % static_cast<std::uint64_t>(i + 1));
      std::swap(p[i], p[j]);
    }
    for (int i = 0; i < 512; ++i) perm_[i] = p[i & 255];
  }

  double operator()(double x, double y) const {
    const double fx = std::floor(x), fy = std::floor(y);
    const int xi = static_cast<int>(static_cast<long long>(fx) & 255);
    const int yi = static_cast<int>(static_cast<long long>(fy) & 255);
    const double dx = x - fx, dy = y - fy;
    const double u = fade(dx), v = fade(dy);
    const int aa = perm_[perm_[xi] + yi], ab = perm_[perm_[xi] + yi + 1];
    const int ba = perm_[perm_[xi + 1] + yi], bb = perm_[perm_[xi + 1] + yi + 1];
    const double x1 = lerp(grad(aa, dx, dy), grad(ba, dx - 1, dy), u);
    const double x2 = lerp(grad(ab, dx, dy - 1), grad(bb, dx - 1, dy - 1), u);
    return lerp(x1, x2, v);
  }

 private:
  static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  static double lerp(double a, double b, double t) { return a + t * (b - a); }
  static double grad(int hash, double x, double y) {
    // Eight gradient directions; scaled so the noise stays within about [−1, 1].
    switch (hash & 7) {
      case 0: return x + y;
      case 1: return -x + y;
      case 2: return x - y;
      case 3: return -x - y;
      case 4: return x;
      case 5: return -x;
      case 6: return y;
      default: return -y;
    }
  }
  std::array<int, 512> perm_{};
};

int nodes_for(double extent, double spacing, const char* what) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw InvalidInput(std::string("terrain.spacing must be > 0, got ") + std::to_string(spacing));
  if (!(extent > 0) || !std::isfinite(extent))
    throw InvalidInput(std::string("terrain ") + what + " must be > 0, got " + std::to_string(extent));
  const double cells = std::ceil(extent / spacing - 1e-9);
  if (cells > 1e4)
    throw InvalidInput(std::string("terrain grid too fine: ") + what + " / spacing = " +
                       std::to_string(cells) + " cells (max 10000)");
  return static_cast<int>(cells) + 1;
}

}  // namespace

Terrain::Terrain() : grid_(Eigen::MatrixXd::Zero(2, 2)) { finish(); }

Terrain Terrain::flat(double x0, double y0, double width, double depth, double spacing) {
  Terrain t;
  t.source_ = Source::Flat;
  t.x0_ = x0;
  t.y0_ = y0;
  t.spacing_ = spacing;
  t.grid_ = Eigen::MatrixXd::Zero(nodes_for(depth, spacing, "depth"), nodes_for(width, spacing, "width"));
  t.finish();
  return t;
}

Terrain Terrain::perlin(double x0, double y0, double width, double depth, double spacing,
                        std::vector<PerlinLayer> layers, std::uint64_t seed) {
  Terrain t;
  t.source_ = Source::Perlin;
  t.x0_ = x0;
  t.y0_ = y0;
  t.spacing_ = spacing;
  t.seed_ = seed;
  const int rows = nodes_for(depth, spacing, "depth"), cols = nodes_for(width, spacing, "width");
  t.grid_ = Eigen::MatrixXd::Zero(rows, cols);
  for (std::size_t li = 0; li < layers.size(); ++li) {
    const PerlinLayer& layer = layers[li];
    if (!std::isfinite(layer.frequency) || layer.frequency <= 0)
      throw InvalidInput("terrain.layers[" + std::to_string(li) + "].frequency must be > 0, got " +
                         std::to_string(layer.frequency));
    if (!std::isfinite(layer.amplitude) || layer.amplitude < 0)
      throw InvalidInput("terrain.layers[" + std::to_string(li) + "].amplitude must be >= 0, got " +
                         std::to_string(layer.amplitude));
    // Each layer its own permutation; a golden-ratio stride keeps the layer seeds apart.
    const PerlinNoise noise(seed + 0x9E3779B97F4A7C15ULL * (li + 1));
    for (int k = 0; k < rows; ++k)
      for (int l = 0; l < cols; ++l)
        t.grid_(k, l) += layer.amplitude * noise(l * spacing * layer.frequency + 0.5,
                                                 k * spacing * layer.frequency + 0.5);
  }
  t.grid_.array() -= t.grid_.minCoeff();
  t.layers_ = std::move(layers);
  t.finish();
  return t;
}

Terrain Terrain::grid(double x0, double y0, double spacing, Eigen::MatrixXd heights) {
  if (!std::isfinite(x0)) throw InvalidInput("terrain.x0 must be finite, got " + std::to_string(x0));
  if (!std::isfinite(y0)) throw InvalidInput("terrain.y0 must be finite, got " + std::to_string(y0));
  if (!(spacing > 0) || !std::isfinite(spacing))
    throw InvalidInput("terrain.spacing must be > 0, got " + std::to_string(spacing));
  if (heights.rows() < 2 || heights.cols() < 2)
    throw InvalidInput("terrain.heights must be at least 2x2, got " + std::to_string(heights.rows()) +
                       "x" + std::to_string(heights.cols()));
  if (!heights.allFinite()) throw InvalidInput("terrain.heights must be finite numbers");
  Terrain t;
  t.source_ = Source::Grid;
  t.x0_ = x0;
  t.y0_ = y0;
  t.spacing_ = spacing;
  t.grid_ = std::move(heights);
  t.finish();
  return t;
}

void Terrain::finish() {
  min_height_ = grid_.minCoeff();
  max_height_ = grid_.maxCoeff();
  flat_ = min_height_ == 0.0 && max_height_ == 0.0;
}

double Terrain::interpolate(double x, double y) const {
  const Eigen::Index cols = grid_.cols(), rows = grid_.rows();
  double u = (x - x0_) / spacing_, v = (y - y0_) / spacing_;
  // Clamp to the grid: outside points take the border's height.
  u = std::min(std::max(u, 0.0), static_cast<double>(cols - 1));
  v = std::min(std::max(v, 0.0), static_cast<double>(rows - 1));
  Eigen::Index l = std::min<Eigen::Index>(static_cast<Eigen::Index>(u), cols - 2);
  Eigen::Index k = std::min<Eigen::Index>(static_cast<Eigen::Index>(v), rows - 2);
  const double a = u - static_cast<double>(l), b = v - static_cast<double>(k);
  const double h00 = grid_(k, l), h10 = grid_(k, l + 1), h01 = grid_(k + 1, l), h11 = grid_(k + 1, l + 1);
  // The diagonal runs from (x_l, y_k) to (x_{l+1}, y_{k+1}): a >= b is the lower-right triangle.
  if (a >= b) return h00 + a * (h10 - h00) + b * (h11 - h10);
  return h00 + b * (h01 - h00) + a * (h11 - h01);
}

Eigen::VectorXd Terrain::heights(const Points& points) const {
  Eigen::VectorXd out(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) out[i] = height(points(i, 0), points(i, 1));
  return out;
}

double Terrain::min_clearance_along(const Vector3& a, const Vector3& b) const {
  auto clearance = [&](double t) {
    const Vector3 p = a + t * (b - a);
    return p.z() - height(p.x(), p.y());
  };
  double best = std::min(clearance(0.0), clearance(1.0));
  if (flat_) return best;
  // Breakpoints: crossings of x = const and y = const grid lines and of the diagonals
  // u − v = const, in grid units. Between breakpoints the clearance is linear.
  const double ua = (a.x() - x0_) / spacing_, va = (a.y() - y0_) / spacing_;
  const double ub = (b.x() - x0_) / spacing_, vb = (b.y() - y0_) / spacing_;
  auto crossings = [&](double s0, double s1) {
    if (s0 == s1) return;
    const double lo = std::min(s0, s1), hi = std::max(s0, s1);
    for (double g = std::ceil(lo); g <= hi; g += 1.0) {
      const double t = (g - s0) / (s1 - s0);
      if (t > 0.0 && t < 1.0) best = std::min(best, clearance(t));
    }
  };
  crossings(ua, ub);
  crossings(va, vb);
  crossings(ua - va, ub - vb);  // outside the grid the clamp adds no kinks but these
  return best;
}

double Terrain::min_clearance_along(const double* points, int n) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < n; ++i)
    lowest = std::min(lowest, min_clearance_along(Eigen::Map<const Vector3>(points + 3 * i),
                                                  Eigen::Map<const Vector3>(points + 3 * i + 3)));
  return lowest;
}

}  // namespace hhpso
