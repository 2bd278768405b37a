// Radar and missile probabilities (eq. 1–2) at distances worked out by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "hhpso/threats.hpp"

using namespace hhpso;

namespace {

// Eq. 1 written out directly from the paper, independent of the header's d² form.
double radar_by_hand(double d, double range, double sigma, double zeta1, double zeta2) {
  if (d > range) return 0.0;
  return 1.0 / (1.0 + zeta2 * std::pow(std::pow(d, 4) / sigma, zeta1));
}

}  // namespace

TEST(Threats, DefaultRadarModelIsThePapers) {
  const RadarModel m;
  // −23.8 dBsm = 10^(−2.38) m².
  EXPECT_NEAR(m.sigma, std::pow(10.0, -2.38), 1e-15);
  EXPECT_EQ(m.zeta1, 1.0);
  EXPECT_EQ(m.zeta2, 3.75e-6);
}

TEST(Threats, RadarAtTenMetresIsAboutOneTenth) {
  const RadarModel m;
  // d⁴/σ = 1e4 / 4.1687e-3 = 2.39882e6; ζ2 · that = 8.99558; P = 1 / 9.99558.
  const double p = radar_probability(10.0, 10.0, m);
  EXPECT_NEAR(p, 1.0 / (1.0 + 3.75e-6 * 1.0e4 / m.sigma), 1e-15);
  EXPECT_NEAR(p, 0.10004, 1e-5);
  // Eq. 1 gives 1 at the site and decreases with distance.
  EXPECT_DOUBLE_EQ(radar_probability(0.0, 10.0, m), 1.0);
  double last = 1.0;
  for (double d = 0.5; d <= 10.0; d += 0.5) {
    const double q = radar_probability(d, 10.0, m);
    EXPECT_LT(q, last) << "d = " << d;
    EXPECT_GT(q, 0.0);
    last = q;
  }
}

TEST(Threats, RadarMatchesEquationOneAtChosenDistances) {
  const RadarModel m;
  for (double d : {0.0, 1.0, 2.5, 5.0, 7.0, 9.999, 10.0}) {
    EXPECT_NEAR(radar_probability(d, 10.0, m), radar_by_hand(d, 10.0, m.sigma, 1.0, 3.75e-6), 1e-14) << "d = " << d;
    EXPECT_NEAR(radar_probability_sq(d * d, 10.0, m), radar_probability(d, 10.0, m), 1e-15);
  }
  // P_R(5 m) = 1 / (1 + 3.75e-6 · 625 / σ) = 1 / (1 + 0.562224) = 0.640113.
  EXPECT_NEAR(radar_probability(5.0, 10.0, m), 0.640113, 1e-6);
}

TEST(Threats, RadarWithOtherParameters) {
  RadarModel m;
  m.sigma = 0.5;
  m.zeta1 = 0.7;
  m.zeta2 = 2e-3;
  for (double d : {0.0, 1.0, 3.0, 8.0, 15.0, 19.9}) {
    EXPECT_NEAR(radar_probability(d, 20.0, m), radar_by_hand(d, 20.0, 0.5, 0.7, 2e-3), 1e-13) << "d = " << d;
  }
}

TEST(Threats, RadarIsZeroBeyondRange) {
  const RadarModel m;
  EXPECT_EQ(radar_probability(10.0 + 1e-9, 10.0, m), 0.0);
  EXPECT_EQ(radar_probability(11.0, 10.0, m), 0.0);
  EXPECT_EQ(radar_probability(1e6, 10.0, m), 0.0);
  EXPECT_GT(radar_probability(10.0, 10.0, m), 0.0);  // the boundary is inside (d <= R)
}

TEST(Threats, MissileMatchesEquationTwo) {
  EXPECT_DOUBLE_EQ(missile_probability(0.0, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(missile_probability(10.0, 10.0), 0.5);  // P_M(R) = R⁴ / 2R⁴
  EXPECT_DOUBLE_EQ(missile_probability(20.0, 20.0), 0.5);
  // P_M(5) with R = 10: 1e4 / (1e4 + 625) = 0.941176…
  EXPECT_NEAR(missile_probability(5.0, 10.0), 1e4 / (1e4 + 625.0), 1e-15);
  EXPECT_NEAR(missile_probability(5.0, 10.0), 16.0 / 17.0, 1e-15);
  for (double d : {0.3, 2.0, 6.0, 9.5}) {
    const double r4 = 1e4, d4 = std::pow(d, 4);
    EXPECT_NEAR(missile_probability(d, 10.0), r4 / (r4 + d4), 1e-15) << "d = " << d;
    EXPECT_NEAR(missile_probability_sq(d * d, 10.0), missile_probability(d, 10.0), 1e-15);
  }
}

TEST(Threats, MissileIsZeroBeyondRange) {
  EXPECT_EQ(missile_probability(10.0 + 1e-9, 10.0), 0.0);
  EXPECT_EQ(missile_probability(12.0, 10.0), 0.0);
  EXPECT_EQ(missile_probability_sq(1e12, 10.0), 0.0);
}
