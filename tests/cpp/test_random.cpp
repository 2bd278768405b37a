// Portable random draws (hhpso/random.hpp): ranges, moments, quantiles, determinism.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hhpso/random.hpp"

using namespace hhpso;

TEST(Random, Uniform01InHalfOpenUnitInterval) {
  std::mt19937_64 rng(1);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
  EXPECT_NEAR(sum / n, 0.5, 0.005);  // σ of the mean ≈ 0.0009
}

TEST(Random, UniformScalesTheUnitDraw) {
  std::mt19937_64 a(9), b(9);
  for (int i = 0; i < 1000; ++i) {
    const double u = uniform(a, -3.0, 5.0);
    EXPECT_EQ(u, -3.0 + 8.0 * uniform01(b));
    EXPECT_GE(u, -3.0);
    EXPECT_LE(u, 5.0);
  }
}

TEST(Random, FirstUniform01IsTheTop53BitsOfTheEngine) {
  std::mt19937_64 engine(0);
  const double expected = static_cast<double>(engine() >> 11) * std::ldexp(1.0, -53);
  std::mt19937_64 rng(0);
  EXPECT_EQ(uniform01(rng), expected);
}

TEST(Random, StandardNormalMoments) {
  std::mt19937_64 rng(2);
  const int n = 100000;
  double sum = 0.0, sum2 = 0.0;
  int within1 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = standard_normal(rng);
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum2 += z * z;
    if (std::abs(z) < 1.0) ++within1;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.015);  // σ of the mean ≈ 0.0032
  EXPECT_NEAR(var, 1.0, 0.03);    // σ of the variance ≈ 0.0045
  EXPECT_NEAR(static_cast<double>(within1) / n, 0.6827, 0.01);
}

TEST(Random, CauchyMedianAndQuartiles) {
  std::mt19937_64 rng(3);
  const double scale = 2.5;
  const int n = 100001;
  std::vector<double> x(n);
  for (double& v : x) v = cauchy(rng, scale);
  std::sort(x.begin(), x.end());
  // The quartiles of a Cauchy(0, s) are ±s; the sample quantiles' σ is about 0.01·s here.
  EXPECT_NEAR(x[n / 2], 0.0, 0.05 * scale);
  EXPECT_NEAR(x[n / 4], -scale, 0.05 * scale);
  EXPECT_NEAR(x[3 * n / 4], scale, 0.05 * scale);
}

TEST(Random, SameSeedSameDraws) {
  std::mt19937_64 a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double ua = uniform01(a), na = standard_normal(a), ca = cauchy(a, 1.0);
    EXPECT_EQ(ua, uniform01(b));
    EXPECT_EQ(na, standard_normal(b));
    EXPECT_EQ(ca, cauchy(b, 1.0));
    if (ua != uniform01(c)) differs = true;
    standard_normal(c);
    cauchy(c, 1.0);
  }
  EXPECT_TRUE(differs);
}
