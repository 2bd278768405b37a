// Terrain: the minimum clearance along segments (Terrain::min_clearance_along), its pruned walk
// against the plain one to the bit, and the steepest rises its bounds use.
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

TEST(Terrain, MinClearanceAlongAgreesWithDenseSampling) {
  const Terrain t = Terrain::perlin(0, 0, 50, 40, 1.0, {{0.05, 15.0}, {0.2, 3.0}}, 3);
  // Steepest terrain slope bounds how far dense sampling can overshoot the true minimum.
  double max_slope = 0;
  const Eigen::MatrixXd& g = t.grid();
  for (int k = 0; k + 1 < g.rows(); ++k)
    for (int l = 0; l + 1 < g.cols(); ++l)
      max_slope = std::max({max_slope, std::abs(g(k, l + 1) - g(k, l)), std::abs(g(k + 1, l) - g(k, l)),
                            std::abs(g(k + 1, l + 1) - g(k, l))});
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ux(-5, 55), uy(-5, 45), uz(0, 25);
  const int samples = 20000;
  for (int trial = 0; trial < 200; ++trial) {
    Vector3 a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
    if (trial % 10 == 0) b.head<2>() = a.head<2>();       // vertical segment
    if (trial % 10 == 1) b = a + Vector3(3.0, 0.0, 0.5);  // along a grid row
    if (trial % 10 == 2) b = a + Vector3(4.0, 4.0, 0.0);  // along the diagonals
    if (trial % 10 == 3) {
      a.x() = 10.0;
      b.x() = 10.0;
    }  // on a grid line
    double dense = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= samples; ++i) {
      const Vector3 p = a + (b - a) * (double(i) / samples);
      dense = std::min(dense, p.z() - t.height(p.x(), p.y()));
    }
    const double exact = t.min_clearance_along(a, b);
    const double step = (b - a).head<2>().norm() / samples;
    const double slack = 2 * max_slope * step + std::abs(b.z() - a.z()) / samples + 1e-9;
    ASSERT_LE(exact, dense + 1e-9) << "trial " << trial;
    ASSERT_GE(exact, dense - slack) << "trial " << trial << " a=" << a.transpose() << " b=" << b.transpose();
    // The ends are part of the segment.
    ASSERT_LE(exact, a.z() - t.height(a.x(), a.y()) + 1e-9);
    ASSERT_LE(exact, b.z() - t.height(b.x(), b.y()) + 1e-9);
  }
}

TEST(Terrain, MinClearanceFindsASpikeBetweenSamples) {
  // A single 8 m spike at (5, 5) on flat ground; a level segment at 10 m passing over it
  // has clearance 2 m though both ends have 10 m.
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(11, 11);
  h(5, 5) = 8.0;
  const Terrain t = Terrain::grid(0, 0, 1, h);
  EXPECT_NEAR(t.min_clearance_along(Vector3(1, 5, 10), Vector3(9, 5, 10)), 2.0, 1e-12);
  EXPECT_NEAR(t.min_clearance_along(Vector3(1, 1, 10), Vector3(9, 9, 10)), 2.0, 1e-12);
  EXPECT_NEAR(t.min_clearance_along(Vector3(1, 2, 10), Vector3(9, 2, 10)), 10.0, 1e-12);
  EXPECT_NEAR(t.min_clearance_along(Vector3(5, 5, 12), Vector3(5, 5, 30)), 4.0, 1e-12);
  EXPECT_NEAR(t.min_clearance_along(Vector3(2, 5, 3), Vector3(2, 5, 3)), 3.0, 1e-12);
}

TEST(Terrain, ClearanceWalkIsBoundedForFarPoints) {
  const hhpso::Terrain t = hhpso::Terrain::perlin(0, 0, 100, 100, 1.0, {{0.03, 10}}, 3);
  for (double far : {1e6, 1e9, 1e10}) {
    const double c = t.min_clearance_along({-far, 50, 30}, {far, 50, 30});
    EXPECT_TRUE(std::isfinite(c));
    EXPECT_NEAR(c, t.min_clearance_along({0, 50, 30}, {100, 50, 30}), 1e-6 * far / 1e6 + 1e-9);
  }
  // Diagonal far off the map on both ends, and a NaN: finite or NaN-free, and quick.
  EXPECT_TRUE(std::isfinite(t.min_clearance_along({-1e10, -1e10, 5}, {1e10, 1e10, 5})));
  EXPECT_TRUE(std::isfinite(t.height(std::nan(""), 50)));
  EXPECT_TRUE(std::isfinite(t.height(1e300, -1e300)));
}

namespace {

// The plain clearance walk: every crossing of a grid line or cell diagonal, evaluated as
// p = a + t (b − a) with t = (g − s0) / (s1 − s0). min_clearance_along prunes crossings by
// bounds but must return this very number.
double plain_walk(const Terrain& t, const Vector3& a, const Vector3& b) {
  auto clearance = [&](double s) {
    const Vector3 p = a + s * (b - a);
    return p.z() - t.height(p.x(), p.y());
  };
  double best = std::min(clearance(0.0), clearance(1.0));
  if (t.is_flat()) return best;
  const double ua = (a.x() - t.x0()) / t.spacing(), va = (a.y() - t.y0()) / t.spacing();
  const double ub = (b.x() - t.x0()) / t.spacing(), vb = (b.y() - t.y0()) / t.spacing();
  const double umax = static_cast<double>(t.cols() - 1), vmax = static_cast<double>(t.rows() - 1);
  auto crossings = [&](double s0, double s1, double g_min, double g_max) {
    if (s0 == s1) return;
    const double lo = std::max(std::min(s0, s1), g_min), hi = std::min(std::max(s0, s1), g_max);
    for (double g = std::ceil(lo); g <= hi; g += 1.0) {
      const double s = (g - s0) / (s1 - s0);
      if (s > 0.0 && s < 1.0) best = std::min(best, clearance(s));
    }
  };
  crossings(ua, ub, 0.0, umax);
  crossings(va, vb, 0.0, vmax);
  crossings(ua - va, ub - vb, -vmax, umax);
  return best;
}

double plain_walk(const Terrain& t, const std::vector<double>& w) {
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 5 < w.size(); i += 3)
    lowest = std::min(lowest, plain_walk(t, Vector3(w[i], w[i + 1], w[i + 2]), Vector3(w[i + 3], w[i + 4], w[i + 5])));
  return lowest;
}

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

}  // namespace

// The pruned walk skips crossings only where a bound shows they cannot be the minimum: on
// terrains of every kind (Perlin, sparse spikes, negative heights, tiny grids, spacings that
// are and are not powers of two, origins off zero), for segments far above, grazing,
// touching nodes exactly, along grid lines and diagonals, long ones (many pieces) and far
// off the map, alone and as polylines, it returns the plain walk's number to the bit.
TEST(Terrain, PrunedClearanceWalkEqualsThePlainWalkToTheBit) {
  const Isa before = active_isa();
  std::vector<Isa> levels = {Isa::Baseline};
  if (best_isa() == Isa::Avx2) levels.push_back(Isa::Avx2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int compared = 0;
  for (int world = 0; world < 14; ++world) {
    const double spacing = world % 4 == 0 ? 1.0 : world % 4 == 1 ? 0.7 : world % 4 == 2 ? 2.5 : 0.125;
    const double x0 = world % 3 == 0 ? 0.0 : -37.3 + 10 * uniform(rng), y0 = world % 5 == 0 ? 0.0 : 12.9 * uniform(rng);
    const int cells = 20 + (world * 7) % 60;
    Terrain t;
    if (world % 5 == 4) {
      Eigen::MatrixXd h = Eigen::MatrixXd::Zero(cells + 1, cells / 2 + 3);
      for (int k = 0; k < h.rows(); ++k)
        for (int l = 0; l < h.cols(); ++l) h(k, l) = (uniform(rng) < 0.1 ? 30 * uniform(rng) : 0) - (world % 2 ? 5 : 0);
      t = Terrain::grid(x0, y0, spacing, h);
    } else if (world == 6) {
      t = random_grid(2, 3, spacing, 11, x0, y0);  // fewer nodes than a bound's window
    } else if (world == 13) {
      t = random_grid(5, 40, spacing, 12, x0, y0);
    } else {
      t = Terrain::perlin(x0, y0, cells * spacing, cells * spacing * 0.8, spacing,
                          {{0.05 / spacing, 15.0}, {0.2 / spacing, 3.0}}, world);
    }
    const double w = t.width(), d = t.depth(), top = t.max_height();
    auto point = [&](int mode) {
      Vector3 p;
      if (mode == 0) {  // anywhere over and around the map
        p = Vector3(t.x0() - 0.2 * w + 1.4 * w * uniform(rng), t.y0() - 0.2 * d + 1.4 * d * uniform(rng),
                    -2 + (top + 10) * uniform(rng));
      } else if (mode == 1) {  // on grid nodes or lines, often touching the ground
        p = Vector3(t.x0() + spacing * std::floor(uniform(rng) * t.cols()),
                    t.y0() + spacing * std::floor(uniform(rng) * t.rows()), 0);
        if (uniform(rng) < 0.5) p.x() += spacing * uniform(rng);
        p.z() = t.height(p.x(), p.y()) + (uniform(rng) < 0.3 ? 0.0 : 3 * uniform(rng));
      } else {  // close to the ground
        p = Vector3(t.x0() + w * uniform(rng), t.y0() + d * uniform(rng), 0);
        p.z() = t.height(p.x(), p.y()) + 4 * uniform(rng) - 1;
      }
      return p;
    };
    for (int trial = 0; trial < 1200; ++trial) {
      const int mode = trial % 3;
      Vector3 a = point(mode), b;
      switch (trial % 8) {
        case 0: b = point(mode); break;
        case 1:
          b = a + Vector3(spacing * (uniform(rng) * 10 - 5), spacing * (uniform(rng) * 10 - 5), uniform(rng) * 4 - 2);
          break;
        case 2: b = a + Vector3(spacing * 3, spacing * 3, 0.5); break;  // along the diagonals
        case 3: b = a + Vector3(0, 0, 5); break;                        // vertical
        case 4: b = a + Vector3(spacing * 7, 0, -1); break;             // along a grid row
        case 5: b = Vector3(a.x() + (uniform(rng) < 0.5 ? -1 : 1) * 1e6, a.y() + 3e5 * uniform(rng), a.z()); break;
        case 6:  // both ends on the ground
          b = point(mode);
          b.z() = t.height(b.x(), b.y());
          a.z() = t.height(a.x(), a.y());
          break;
        default: b = a + Vector3(spacing * 0.3, spacing * 0.2, 0.1); break;
      }
      const double plain = plain_walk(t, a, b), pruned = t.min_clearance_along(a, b);
      ASSERT_TRUE(same_bits(plain, pruned))
          << "world " << world << " trial " << trial << ": " << plain << " vs " << pruned;
      ++compared;
    }
    for (int trial = 0; trial < 400; ++trial) {
      // Up to 41 points, and every tenth path longer than the walk's chunk of 128 segments.
      const int n = trial % 10 == 9 ? 100 + 3 * trial % 200 : 2 + trial % 40, mode = trial % 3;
      std::vector<double> path(3 * n);
      Vector3 p = point(mode);
      for (int i = 0; i < n; ++i) {
        if (trial % 2) p = point(mode);
        else p += Vector3(spacing * (uniform(rng) * 6 - 3), spacing * (uniform(rng) * 6 - 3), uniform(rng) * 2 - 1);
        for (int c = 0; c < 3; ++c) path[3 * i + c] = p[c];
      }
      const double plain = plain_walk(t, path);
      // The crossings kept are evaluated by the batch kernels, on every instruction set.
      for (const Isa isa : levels) {
        set_active_isa(isa);
        const double pruned = t.min_clearance_along(path.data(), n);
        ASSERT_TRUE(same_bits(plain, pruned))
            << "world " << world << " path " << trial << " " << isa_name(isa) << ": " << plain << " vs " << pruned;
      }
      ++compared;
    }
    // Non-finite and huge coordinates take the plain walk.
    const std::vector<double> with_nan = {1, 2, 3, std::nan(""), 2, 3, 5, 5, 5};
    EXPECT_TRUE(std::isnan(t.min_clearance_along(with_nan.data(), 3)) == std::isnan(plain_walk(t, with_nan)));
    for (const std::vector<double>& far :
         {std::vector<double>{-1e10, -1e10, 5, 1e10, 1e10, 5}, std::vector<double>{-1e300, 5, 5, 1e300, 7, -1e299}})
      EXPECT_TRUE(same_bits(t.min_clearance_along(far.data(), 2), plain_walk(t, far)));
  }
  set_active_isa(before);
  EXPECT_EQ(compared, 14 * 1600);
}

// The steepest rise between neighbouring nodes, along x and along y, which bounds how fast
// the clearance along a segment can change.
TEST(Terrain, MaxRiseIsTheSteepestStepBetweenNeighbours) {
  Eigen::MatrixXd h(3, 4);  // rows along y, columns along x
  h << 0, 1, -2, 0, 4, 1, 0, 0.5, 4, 1, 0, 0;
  const Terrain t = Terrain::grid(0, 0, 2.0, h);
  EXPECT_EQ(t.max_rise_x(), 3.0);  // 1 → −2 in the first row
  EXPECT_EQ(t.max_rise_y(), 4.0);  // 0 → 4 in the first column
  EXPECT_EQ(Terrain::flat(0, 0, 10, 10).max_rise_x(), 0.0);
}

// A bound never hides the minimum where it is exactly reached: a level segment at the height
// of a lone spike touches it (clearance exactly 0), in every direction over the spike, in
// one piece or among many; just above it, the clearance is the gap. Over two cells the
// bound from the segment's ends and the steepest rise is exact (the clearance falls at the
// steepest rate to the spike and rises again), so among lower segments it is what decides.
TEST(Terrain, PrunedClearanceWalkFindsAGrazedSpike) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Constant(201, 201, 1.0);
  h(100, 100) = 8.0;
  const Terrain t = Terrain::grid(0, 0, 1, h);
  for (const double reach : {1.0, 2.0, 30.0, 99.0}) {
    for (const Vector3& dir : {Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 1, 0), Vector3(1, -1, 0)}) {
      const Vector3 over(100, 100, 8.0);
      EXPECT_EQ(t.min_clearance_along(over - reach * dir, over + reach * dir), 0.0) << reach;
      EXPECT_EQ(
          t.min_clearance_along(over - reach * dir + Vector3(0, 0, 0.25), over + reach * dir + Vector3(0, 0, 0.25)),
          0.25)
          << reach;
      // As the middle segment of a polyline whose other segments are much lower.
      const std::vector<double> path = {0,
                                        200,
                                        3.5,
                                        1,
                                        199,
                                        3.5,
                                        (over - reach * dir).x(),
                                        (over - reach * dir).y(),
                                        8.0,
                                        (over + reach * dir).x(),
                                        (over + reach * dir).y(),
                                        8.0};
      EXPECT_EQ(t.min_clearance_along(path.data(), 4), 0.0) << reach;
    }
  }
}
