#pragma once
// A terrain grid of random heights, for the terrain tests (test_terrain.cpp,
// test_terrain_clearance.cpp).

#include <random>

#include <Eigen/Core>

#include "hhpso/terrain.hpp"

namespace hhpso_test {

/// rows × cols heights drawn uniformly in [0, 20) from `seed`, `spacing` apart from (x0, y0).
inline hhpso::Terrain random_grid(int rows, int cols, double spacing, unsigned seed, double x0 = 0, double y0 = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 20.0);
  Eigen::MatrixXd h(rows, cols);
  for (int k = 0; k < rows; ++k)
    for (int l = 0; l < cols; ++l) h(k, l) = u(rng);
  return hhpso::Terrain::grid(x0, y0, spacing, h);
}

}  // namespace hhpso_test
