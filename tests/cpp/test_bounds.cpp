// Bounds handling shared by every optimizer: clamp, reflect and random redraw.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/bounds.hpp"
#include "hhpso/error.hpp"

using namespace hhpso;

TEST(BoundsHandling, EveryRuleEndsInsideTheBox) {
  const double lower[3] = {0, -1, 5}, upper[3] = {10, 1, 5};
  std::mt19937_64 rng(1);
  for (BoundsHandling h : {BoundsHandling::Clamp, BoundsHandling::Reflect, BoundsHandling::Random}) {
    for (int t = 0; t < 200; ++t) {
      std::uniform_real_distribution<double> u(-30, 30);
      double x[3] = {u(rng), u(rng), u(rng)}, v[3] = {1, 2, 3};
      const double inside = x[0];
      enforce_bounds(x, v, lower, upper, 3, h, rng);
      for (int d = 0; d < 3; ++d) {
        EXPECT_GE(x[d], lower[d]);
        EXPECT_LE(x[d], upper[d]);
      }
      if (inside >= 0 && inside <= 10) EXPECT_EQ(x[0], inside);  // inside: untouched
    }
  }
  double x[2] = {-2, 13}, v[2] = {-1, 4};
  const double lo[2] = {0, 0}, hi[2] = {10, 10};
  enforce_bounds(x, v, lo, hi, 2, BoundsHandling::Clamp, rng);
  EXPECT_EQ(x[0], 0);
  EXPECT_EQ(x[1], 10);
  EXPECT_EQ(v[0], 0);
  EXPECT_EQ(v[1], 0);
  double y[2] = {-2, 13}, w[2] = {-1, 4};
  enforce_bounds(y, w, lo, hi, 2, BoundsHandling::Reflect, rng);
  EXPECT_EQ(y[0], 2);
  EXPECT_EQ(y[1], 7);
  EXPECT_EQ(w[0], 1);
  EXPECT_EQ(w[1], -4);
  double z[1] = {std::nan("")};
  enforce_bounds(z, nullptr, lo, hi, 1, BoundsHandling::Clamp, rng);
  EXPECT_EQ(z[0], 0);  // a NaN never survives
  EXPECT_EQ(bounds_handling_from_string("reflect"), BoundsHandling::Reflect);
  EXPECT_EQ(to_string(BoundsHandling::Random), "random");
  EXPECT_THROW(bounds_handling_from_string("wrap"), InvalidInput);
}
