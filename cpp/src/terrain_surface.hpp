// The terrain's surface as FCL measures it for the certification (certification.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "hhpso/scenario.hpp"
#include "hhpso/terrain.hpp"
#include "hhpso/types.hpp"

namespace hhpso::detail {

/// The height grid's triangles, two a cell split as Terrain::height interpolates, and beyond
/// the grid flat skirts out to the world box (the lookup clamps to the border): one grid of
/// nodes, the skirts its outer rows and columns. FCL measures the distance from a capsule to
/// each triangle (its GJK capsule–triangle distance, the leaf test of its BVH distance
/// query); a pyramid of the highest node over blocks of cells skips, exactly, every block
/// that cannot come nearer than the least distance found so far. Building it reads each
/// node once: no mesh, no BVH. Immutable; safe to query from several threads.
class TerrainSurface {
 public:
  TerrainSurface(const Terrain& terrain, const WorldBox& box);

  const Terrain& terrain() const { return terrain_; }
  /// Triangles of the surface (grid and skirts).
  std::size_t triangles() const {
    return 2 * static_cast<std::size_t>(rows_ - 1) * static_cast<std::size_t>(cols_ - 1);
  }
  /// The least of FCL's distances from the capsule of radius `radius` (> 0) along a→b to the
  /// triangles, 0 in contact, when it is below `cutoff`; otherwise a value >= cutoff. (A
  /// triangle is skipped only when a bound puts it farther than cutoff, or than a nearer
  /// triangle, by kBoundSlack.)
  double capsule_distance(const Vector3& a, const Vector3& b, double radius, double cutoff = INFINITY) const;

 private:
  struct Query;
  /// The height of node (k, l): the grid's, clamped to its border in the skirts.
  double height(int k, int l) const;
  /// Block (bx, by) of pyramid level `level` covers the cells [first, last) on each axis.
  int first_cell(int level, int b) const { return b * (kBlock << level); }

  /// Cells a side of a block of the pyramid's finest level.
  static constexpr int kBlock = 4;
  Terrain terrain_;
  bool flat_ = false;
  int row_offset_ = 0, col_offset_ = 0;  // 1 where a skirt lies before the grid
  int rows_ = 0, cols_ = 0;              // nodes, skirts included
  std::vector<double> xs_, ys_;          // the nodes' coordinates
  struct Level {
    int nx = 0, ny = 0;
    std::vector<double> highest;  // per block, row-major (by · nx + bx)
  };
  std::vector<Level> levels_;  // finest first
};

}  // namespace hhpso::detail
