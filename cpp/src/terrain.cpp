#include "hhpso/terrain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/limits.hpp"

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

using detail::num;

/// Grid nodes along one side, checked against the limit before anything is allocated.
int nodes_for(double extent, double spacing, const char* what) {
  if (!(spacing > 0) || !std::isfinite(spacing)) throw InvalidInput("terrain.spacing must be > 0, got " + num(spacing));
  if (!(extent > 0) || !std::isfinite(extent) || extent > 2 * Limits::kMaxCoordinate)
    throw InvalidInput(std::string("terrain ") + what + " must be > 0 and at most " + num(2 * Limits::kMaxCoordinate) +
                       " m, got " + num(extent));
  const double cells = std::ceil(extent / spacing - 1e-9);
  if (!(cells + 1 <= static_cast<double>(Limits::kMaxGridNodesPerSide)))
    throw InvalidInput(std::string("terrain.spacing ") + num(spacing) + " is too fine: the " + what + " " +
                       num(extent) + " m would need " + num(cells + 1) + " grid nodes, more than the limit " +
                       std::to_string(Limits::kMaxGridNodesPerSide) + " a side");
  return static_cast<int>(cells) + 1;
}

void check_origin(double x0, double y0) {
  if (!std::isfinite(x0) || std::abs(x0) > Limits::kMaxCoordinate)
    throw InvalidInput("terrain.x0 must be finite and within +-" + num(Limits::kMaxCoordinate) + ", got " + num(x0));
  if (!std::isfinite(y0) || std::abs(y0) > Limits::kMaxCoordinate)
    throw InvalidInput("terrain.y0 must be finite and within +-" + num(Limits::kMaxCoordinate) + ", got " + num(y0));
}

}  // namespace

Terrain::Terrain() : grid_(Eigen::MatrixXd::Zero(2, 2)) { finish(); }

Terrain Terrain::flat(double x0, double y0, double width, double depth, double spacing) {
  check_origin(x0, y0);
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
  check_origin(x0, y0);
  const int rows = nodes_for(depth, spacing, "depth"), cols = nodes_for(width, spacing, "width");
  if (layers.size() > static_cast<std::size_t>(Limits::kMaxPerlinLayers))
    throw InvalidInput("terrain.layers must hold at most " + std::to_string(Limits::kMaxPerlinLayers) +
                       " layers, got " + std::to_string(layers.size()));
  const std::int64_t work = static_cast<std::int64_t>(rows) * cols * static_cast<std::int64_t>(layers.size());
  if (work > Limits::kMaxPerlinNodeLayers)
    throw InvalidInput("terrain: " + std::to_string(rows) + " x " + std::to_string(cols) + " nodes x " +
                       std::to_string(layers.size()) + " layers = " + std::to_string(work) +
                       " noise values, more than the limit " + std::to_string(Limits::kMaxPerlinNodeLayers) +
                       " (coarser terrain.spacing or fewer layers)");
  // The noise lattice coordinate (node position × frequency) must stay an exact integer
  // range; beyond that the noise is meaningless anyway (far above the grid's Nyquist rate).
  const double reach = std::max(width, depth) + spacing;
  for (std::size_t li = 0; li < layers.size(); ++li) {
    const PerlinLayer& layer = layers[li];
    const std::string field = "terrain.layers[" + std::to_string(li) + "]";
    if (!std::isfinite(layer.frequency) || layer.frequency <= 0)
      throw InvalidInput(field + ".frequency must be > 0, got " + num(layer.frequency));
    if (!(layer.frequency * reach <= 1e12))
      throw InvalidInput(field + ".frequency must be at most 1e12 cycles over the map, got " + num(layer.frequency) +
                         " /m over " + num(reach) + " m");
    if (!std::isfinite(layer.amplitude) || layer.amplitude < 0 || layer.amplitude > Limits::kMaxMapCoordinate)
      throw InvalidInput(field + ".amplitude must be in [0, " + num(Limits::kMaxMapCoordinate) + "] m, got " +
                         num(layer.amplitude));
  }
  t.grid_ = Eigen::MatrixXd::Zero(rows, cols);
  for (std::size_t li = 0; li < layers.size(); ++li) {
    const PerlinLayer& layer = layers[li];
    // Each layer its own permutation; a golden-ratio stride keeps the layer seeds apart.
    const PerlinNoise noise(seed + 0x9E3779B97F4A7C15ULL * (li + 1));
    for (int k = 0; k < rows; ++k)
      for (int l = 0; l < cols; ++l)
        t.grid_(k, l) +=
            layer.amplitude * noise(l * spacing * layer.frequency + 0.5, k * spacing * layer.frequency + 0.5);
  }
  t.grid_.array() -= t.grid_.minCoeff();
  t.layers_ = std::move(layers);
  t.finish();
  return t;
}

Terrain Terrain::grid(double x0, double y0, double spacing, Eigen::MatrixXd heights) {
  check_origin(x0, y0);
  if (!(spacing > 0) || !std::isfinite(spacing)) throw InvalidInput("terrain.spacing must be > 0, got " + num(spacing));
  if (heights.rows() < 2 || heights.cols() < 2)
    throw InvalidInput("terrain.heights must be at least 2x2, got " + std::to_string(heights.rows()) + "x" +
                       std::to_string(heights.cols()));
  if (heights.rows() > Limits::kMaxGridNodesPerSide || heights.cols() > Limits::kMaxGridNodesPerSide)
    throw InvalidInput("terrain.heights must be at most " + std::to_string(Limits::kMaxGridNodesPerSide) + " x " +
                       std::to_string(Limits::kMaxGridNodesPerSide) + ", got " + std::to_string(heights.rows()) + "x" +
                       std::to_string(heights.cols()));
  const double span = spacing * static_cast<double>(std::max(heights.rows(), heights.cols()) - 1);
  if (!(span <= 2 * Limits::kMaxCoordinate))
    throw InvalidInput("terrain.spacing " + num(spacing) + " makes the grid " + num(span) +
                       " m across, more than the limit " + num(2 * Limits::kMaxCoordinate));
  if (!heights.allFinite()) throw InvalidInput("terrain.heights must be finite numbers");
  if (heights.cwiseAbs().maxCoeff() > Limits::kMaxCoordinate)
    throw InvalidInput("terrain.heights must be within +-" + num(Limits::kMaxCoordinate) + " m");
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
  const Eigen::Index rows = grid_.rows(), cols = grid_.cols();
  max_rise_x_ = (grid_.rightCols(cols - 1) - grid_.leftCols(cols - 1)).cwiseAbs().maxCoeff();
  max_rise_y_ = (grid_.bottomRows(rows - 1) - grid_.topRows(rows - 1)).cwiseAbs().maxCoeff();
  umax_ = static_cast<double>(grid_.cols() - 1);
  vmax_ = static_cast<double>(grid_.rows() - 1);
  int exponent = 0;
  exact_inverse_ = std::frexp(spacing_, &exponent) == 0.5;  // spacing = 2^(exponent - 1)
  inv_spacing_ = 1.0 / spacing_;
}

Eigen::VectorXd Terrain::heights(const Points& points) const {
  Eigen::VectorXd out(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) out[i] = height(points(i, 0), points(i, 1));
  return out;
}

}  // namespace hhpso
