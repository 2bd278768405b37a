// Terrain: triangle interpolation (docs/model.md "Terrain"), clamping, Perlin; the clearance
// along segments is test_terrain_clearance.cpp's.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/terrain.hpp"
#include "terrain_grids.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

// A grid sampled from the plane a + b x + c y.
Terrain plane_grid(double x0, double y0, double spacing, int rows, int cols, double a, double b, double c) {
  Eigen::MatrixXd h(rows, cols);
  for (int k = 0; k < rows; ++k)
    for (int l = 0; l < cols; ++l) h(k, l) = a + b * (x0 + l * spacing) + c * (y0 + k * spacing);
  return Terrain::grid(x0, y0, spacing, h);
}

// Independent triangle interpolation: the cell [x_l, x_l+1] × [y_k, y_k+1] is split by the
// diagonal (x_l, y_k)–(x_l+1, y_k+1); the lower-right triangle (fx >= fy) holds the (l+1, k)
// corner, the upper-left one the (l, k+1) corner.
double reference_height(const Eigen::MatrixXd& h, double x0, double y0, double s, double x, double y) {
  const double gx = std::clamp((x - x0) / s, 0.0, double(h.cols() - 1));
  const double gy = std::clamp((y - y0) / s, 0.0, double(h.rows() - 1));
  int l = std::min(int(std::floor(gx)), int(h.cols()) - 2);
  int k = std::min(int(std::floor(gy)), int(h.rows()) - 2);
  const double fx = gx - l, fy = gy - k;
  const double h00 = h(k, l), h10 = h(k, l + 1), h01 = h(k + 1, l), h11 = h(k + 1, l + 1);
  if (fx >= fy) return h00 + fx * (h10 - h00) + fy * (h11 - h10);
  return h00 + fy * (h01 - h00) + fx * (h11 - h01);
}

}  // namespace

TEST(Terrain, FlatIsZeroEverywhere) {
  const Terrain t = Terrain::flat(0, 0, 100, 100);
  EXPECT_TRUE(t.is_flat());
  EXPECT_EQ(t.source(), Terrain::Source::Flat);
  EXPECT_EQ(t.cols(), 101);
  EXPECT_EQ(t.rows(), 101);
  EXPECT_DOUBLE_EQ(t.width(), 100.0);
  EXPECT_DOUBLE_EQ(t.depth(), 100.0);
  EXPECT_EQ(t.min_height(), 0.0);
  EXPECT_EQ(t.max_height(), 0.0);
  for (double x : {-10.0, 0.0, 33.3, 100.0, 250.0})
    for (double y : {-5.0, 0.0, 71.2, 100.0}) EXPECT_EQ(t.height(x, y), 0.0);
  const Terrain d;  // default: flat
  EXPECT_TRUE(d.is_flat());
  EXPECT_EQ(d.height(0.5, 0.5), 0.0);
}

TEST(Terrain, ExactOnPlanes) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    const double a = 10 * coef(rng), b = coef(rng), c = coef(rng);
    const double x0 = 10 * coef(rng), y0 = 10 * coef(rng);
    const double s = 0.5 + trial * 0.75;
    const int rows = 7 + 3 * trial, cols = 5 + 4 * trial;
    const Terrain t = plane_grid(x0, y0, s, rows, cols, a, b, c);
    EXPECT_FALSE(t.is_flat());
    EXPECT_EQ(t.source(), Terrain::Source::Grid);
    std::uniform_real_distribution<double> ux(x0, x0 + s * (cols - 1));
    std::uniform_real_distribution<double> uy(y0, y0 + s * (rows - 1));
    for (int i = 0; i < 2000; ++i) {
      const double x = ux(rng), y = uy(rng);
      ASSERT_NEAR(t.height(x, y), a + b * x + c * y, 1e-9) << "x=" << x << " y=" << y;
    }
  }
}

TEST(Terrain, ExactAtGridNodes) {
  const double x0 = -3.0, y0 = 12.0, s = 2.5;
  const Terrain t = random_grid(9, 13, s, 5, x0, y0);
  for (int k = 0; k < t.rows(); ++k)
    for (int l = 0; l < t.cols(); ++l)
      EXPECT_NEAR(t.height(x0 + l * s, y0 + k * s), t.grid()(k, l), 1e-12) << k << "," << l;
  EXPECT_DOUBLE_EQ(t.min_height(), t.grid().minCoeff());
  EXPECT_DOUBLE_EQ(t.max_height(), t.grid().maxCoeff());
}

TEST(Terrain, DiagonalSplit) {
  // One cell over the unit square, only the (x=1, y=0) corner raised: heights(k=0, l=1) = 1.
  // The diagonal runs from (0,0) to (1,1): the lower-right triangle (x > y) is the plane
  // z = x − y, the upper-left triangle (y > x) is flat at 0. The other diagonal would
  // give z = 1 − ... on a triangle holding (0,1) and (1,0) instead.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2, 2);
  h(0, 1) = 1.0;
  const Terrain t = Terrain::grid(0, 0, 1, h);
  EXPECT_NEAR(t.height(1.0, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(t.height(0.7, 0.2), 0.5, 1e-12);
  EXPECT_NEAR(t.height(0.9, 0.1), 0.8, 1e-12);
  EXPECT_NEAR(t.height(0.5, 0.0), 0.5, 1e-12);
  EXPECT_NEAR(t.height(1.0, 0.5), 0.5, 1e-12);
  EXPECT_NEAR(t.height(0.2, 0.7), 0.0, 1e-12);
  EXPECT_NEAR(t.height(0.1, 0.9), 0.0, 1e-12);
  EXPECT_NEAR(t.height(0.5, 0.5), 0.0, 1e-12);  // on the diagonal
  EXPECT_NEAR(t.height(0.3, 0.3), 0.0, 1e-12);
  // With the other diagonal (1,0)–(0,1) the centre would be 0.5.
  // Same check with the (x=0, y=1) corner raised: the upper-left triangle is z = y − x.
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(2, 2);
  g(1, 0) = 1.0;
  const Terrain u = Terrain::grid(0, 0, 1, g);
  EXPECT_NEAR(u.height(0.2, 0.7), 0.5, 1e-12);
  EXPECT_NEAR(u.height(0.7, 0.2), 0.0, 1e-12);
  EXPECT_NEAR(u.height(0.5, 0.5), 0.0, 1e-12);
}

TEST(Terrain, MatchesReferenceInterpolationOnRandomGrid) {
  const double x0 = 4.0, y0 = -7.0, s = 1.5;
  const Terrain t = random_grid(11, 8, s, 21, x0, y0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(x0 - 5, x0 + s * 7 + 5), uy(y0 - 5, y0 + s * 10 + 5);
  for (int i = 0; i < 5000; ++i) {
    const double x = ux(rng), y = uy(rng);
    ASSERT_NEAR(t.height(x, y), reference_height(t.grid(), x0, y0, s, x, y), 1e-9) << "x=" << x << " y=" << y;
  }
}

TEST(Terrain, ClampsOutsideTheGrid) {
  const Terrain t = random_grid(6, 5, 2.0, 9);  // x in [0, 8], y in [0, 10]
  for (double y : {0.0, 1.3, 5.0, 9.9}) {
    EXPECT_NEAR(t.height(-3.0, y), t.height(0.0, y), 1e-12) << y;
    EXPECT_NEAR(t.height(-1e6, y), t.height(0.0, y), 1e-12) << y;
    EXPECT_NEAR(t.height(8.5, y), t.height(8.0, y), 1e-12) << y;
    EXPECT_NEAR(t.height(1e6, y), t.height(8.0, y), 1e-12) << y;
  }
  for (double x : {0.0, 2.7, 7.9}) {
    EXPECT_NEAR(t.height(x, -0.1), t.height(x, 0.0), 1e-12) << x;
    EXPECT_NEAR(t.height(x, 42.0), t.height(x, 10.0), 1e-12) << x;
  }
  EXPECT_NEAR(t.height(-5, -5), t.grid()(0, 0), 1e-12);
  EXPECT_NEAR(t.height(50, 50), t.grid()(5, 4), 1e-12);
  EXPECT_NEAR(t.height(50, -50), t.grid()(0, 4), 1e-12);
  EXPECT_NEAR(t.height(-50, 50), t.grid()(5, 0), 1e-12);
}

TEST(Terrain, VectorizedHeightsMatchScalar) {
  const Terrain t = random_grid(10, 10, 1.0, 77);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-2, 11);
  Points p(500, 3);
  for (int i = 0; i < p.rows(); ++i) p.row(i) << u(rng), u(rng), u(rng);
  const Eigen::VectorXd h = t.heights(p);
  ASSERT_EQ(h.size(), p.rows());
  for (int i = 0; i < p.rows(); ++i) EXPECT_EQ(h(i), t.height(p(i, 0), p(i, 1)));
}

TEST(Terrain, PerlinIsDeterministicForASeed) {
  const std::vector<PerlinLayer> layers = {{0.02, 20.0}, {0.08, 5.0}};
  const Terrain a = Terrain::perlin(0, 0, 100, 100, 1.0, layers, 42);
  const Terrain b = Terrain::perlin(0, 0, 100, 100, 1.0, layers, 42);
  const Terrain c = Terrain::perlin(0, 0, 100, 100, 1.0, layers, 43);
  EXPECT_EQ(a.source(), Terrain::Source::Perlin);
  EXPECT_FALSE(a.is_flat());
  EXPECT_EQ(a.seed(), 42u);
  ASSERT_EQ(a.layers().size(), 2u);
  EXPECT_EQ(a.layers()[1].frequency, 0.08);
  EXPECT_EQ(a.layers()[1].amplitude, 5.0);
  ASSERT_EQ(a.rows(), 101);
  ASSERT_EQ(a.cols(), 101);
  EXPECT_TRUE(a.grid() == b.grid());
  EXPECT_FALSE(a.grid() == c.grid());
  // Shifted so the lowest node is at 0; hills of some metres.
  EXPECT_EQ(a.min_height(), 0.0);
  EXPECT_NEAR(a.grid().minCoeff(), 0.0, 1e-12);
  EXPECT_GT(a.max_height(), 1.0);
  EXPECT_LT(a.max_height(), 2 * (20.0 + 5.0) + 1e-9);
  EXPECT_TRUE(a.grid().allFinite());
  EXPECT_EQ(a.height(37.25, 61.5), b.height(37.25, 61.5));
}

TEST(Terrain, PerlinIsSmooth) {
  // Perlin noise at 0.02 cycles/m changes little between neighbouring 1 m nodes.
  const Terrain a = Terrain::perlin(0, 0, 100, 100, 1.0, {{0.02, 20.0}}, 7);
  const Eigen::MatrixXd& g = a.grid();
  double worst = 0;
  for (int k = 0; k + 1 < g.rows(); ++k)
    for (int l = 0; l + 1 < g.cols(); ++l)
      worst = std::max({worst, std::abs(g(k, l + 1) - g(k, l)), std::abs(g(k + 1, l) - g(k, l))});
  EXPECT_LT(worst, 20.0 * 0.02 * 2 * 2.0);  // a few times amplitude × frequency
  EXPECT_GT(worst, 0.0);
}

TEST(Terrain, RejectsBadGrids) {
  EXPECT_THROW(Terrain::grid(0, 0, 1, Eigen::MatrixXd::Zero(1, 5)), InvalidInput);
  EXPECT_THROW(Terrain::grid(0, 0, 1, Eigen::MatrixXd::Zero(5, 1)), InvalidInput);
  EXPECT_THROW(Terrain::grid(0, 0, 0.0, Eigen::MatrixXd::Zero(3, 3)), InvalidInput);
  EXPECT_THROW(Terrain::grid(0, 0, -1.0, Eigen::MatrixXd::Zero(3, 3)), InvalidInput);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 3);
  bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Terrain::grid(0, 0, 1, bad), InvalidInput);
  EXPECT_THROW(Terrain::flat(0, 0, -10, 10), InvalidInput);
}

// The clearance walk visits only the grid lines inside the grid: far points (off the map,
// or at the coordinate limit) cost no more than a segment across the grid, and give the
// same minimum as the segment clipped to where the kinks are.
