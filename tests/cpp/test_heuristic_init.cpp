// Heuristic initialization (paper section 3.2): the rotated frame, the mission space and the
// rules for x^R, y^R and z.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/heuristic_init.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

Problem make_problem(const Scenario& s, int control_points = 6) {
  ProblemOptions o;
  o.control_points = control_points;
  return Problem(s, o);
}

}  // namespace

TEST(HeuristicInit, RotatedFrameOfEq23) {
  Scenario s = flat_world();
  s.start = Vector3(10, 20, 10);
  s.goal = Vector3(70, 100, 10);  // 60 × 80: |ST| = 100, θ = atan2(80, 60)
  const Problem p = make_problem(s, 4);
  const HeuristicInitializer h(p);
  EXPECT_NEAR(h.length(), 100.0, 1e-12);
  EXPECT_NEAR(h.heading(), std::atan2(80.0, 60.0), 1e-12);
  EXPECT_NEAR(h.delta_l(), 100.0 / 5, 1e-12);  // K + 1 = 5 intervals
  const Eigen::Vector2d s_r = h.to_rotated({10, 20}), t_r = h.to_rotated({70, 100});
  EXPECT_NEAR(s_r.norm(), 0.0, 1e-12);
  EXPECT_NEAR(t_r.x(), 100.0, 1e-12);
  EXPECT_NEAR(t_r.y(), 0.0, 1e-12);
  // Eq. 23 written out: x = x^R cos θ − y^R sin θ + x_S, y = x^R sin θ + y^R cos θ + y_S.
  const double c = 0.6, sn = 0.8, xr = 13.0, yr = -7.0;
  const Eigen::Vector2d p_map = h.from_rotated({xr, yr});
  EXPECT_NEAR(p_map.x(), xr * c - yr * sn + 10, 1e-12);
  EXPECT_NEAR(p_map.y(), xr * sn + yr * c + 20, 1e-12);
  EXPECT_NEAR((h.to_rotated(p_map) - Eigen::Vector2d(xr, yr)).norm(), 0.0, 1e-12);
}

TEST(HeuristicInit, MissionSpaceOfEq24And25) {
  Scenario s = flat_world();  // S (5, 5) → T (95, 95): the normal points to (−1, 1)/√2
  Radar left;
  left.position = Vector3(30, 50, 0);  // y^R = (50 − 30)/√2 ≈ 14.14
  left.range = 10;
  Missile right;
  right.position = Vector3(60, 40, 0);  // y^R = (40 − 60)/√2 ≈ −14.14
  right.range = 8;
  s.radars = {left};
  s.missiles = {right};
  s.no_fly_zones = {NoFlyZone::cylinder(50, 50, 3)};  // on the line: y^R = 0 ± 3
  const Problem p = make_problem(s);
  HeuristicInitOptions o;
  o.mission_margin = 2.0;
  const HeuristicInitializer h(p, o);
  const double y = 20.0 / std::sqrt(2.0);
  EXPECT_NEAR(h.y_max(), y + 10 + 2, 1e-9);
  EXPECT_NEAR(h.y_min(), -y - 8 - 2, 1e-9);

  // With every threat on one side, the S–T line (y^R = 0) still bounds the other side.
  s.missiles.clear();
  s.no_fly_zones.clear();
  const Problem q = make_problem(s);
  const HeuristicInitializer g(q, o);
  EXPECT_NEAR(g.y_min(), -2.0, 1e-9);
  EXPECT_NEAR(g.y_max(), y + 10 + 2, 1e-9);
}

class HeuristicInitRules : public ::testing::TestWithParam<int> {};

TEST_P(HeuristicInitRules, SamplesFollowTheRules) {
  const Scenario s = generate_scenario(paper_scenario_options(GetParam()));
  for (const auto& [k, band] :
       {std::pair{2, LateralBand::Clamp}, std::pair{4, LateralBand::Clamp}, std::pair{4, LateralBand::Truncate},
        std::pair{6, LateralBand::Clamp}, std::pair{10, LateralBand::Truncate}}) {
    const Problem p = make_problem(s, k);
    HeuristicInitOptions o;
    o.lateral_band = band;
    const HeuristicInitializer h(p, o);
    const double dl = h.delta_l();
    std::mt19937_64 rng(42 + k);
    Eigen::VectorXd xi(p.dimension());
    for (int trial = 0; trial < 300; ++trial) {
      h.sample(rng, xi.data());
      ASSERT_TRUE(xi.allFinite());
      double prev_xr = 0.0;  // S
      for (int j = 1; j <= k; ++j) {
        const Eigen::Vector3d c = xi.segment<3>(3 * (j - 1));
        const Eigen::Vector2d r = h.to_rotated(c.head<2>());
        // x^R strictly increasing, within [(j−1)Δl, (j+1)Δl] and so inside [0, |ST|].
        EXPECT_GT(r.x(), prev_xr) << "j=" << j;
        EXPECT_GE(r.x(), (j - 1) * dl - 1e-9);
        EXPECT_LE(r.x(), (j + 1) * dl + 1e-9);
        EXPECT_LE(r.x(), h.length() + 1e-9);
        prev_xr = r.x();
        // y^R in the mission space, the point in the box bounds, z above H_safe.
        EXPECT_GE(r.y(), h.y_min() - 1e-9);
        EXPECT_LE(r.y(), h.y_max() + 1e-9);
        for (int d = 0; d < 3; ++d) {
          EXPECT_GE(c[d], p.lower()[3 * (j - 1) + d] - 1e-9);
          EXPECT_LE(c[d], p.upper()[3 * (j - 1) + d] + 1e-9);
        }
        EXPECT_GE(c.z() - s.terrain.height(c.x(), c.y()), s.limits.h_safe - 1e-9);
      }
      // S and T stay fixed: they are not decision variables.
      const Points control = p.control_polygon(xi);
      EXPECT_EQ(control.rows(), k + 2);
      EXPECT_EQ(Vector3(control.row(0).transpose()), s.start);
      EXPECT_EQ(Vector3(control.row(k + 1).transpose()), s.goal);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, HeuristicInitRules, ::testing::Values(1, 2, 3, 4));

TEST(HeuristicInit, XMeansFollowTheExpectedPositions) {
  const Scenario s = generate_scenario(paper_scenario_options(3));
  const Problem p = make_problem(s, 6);
  const HeuristicInitializer h(p);
  std::mt19937_64 rng(7);
  Eigen::VectorXd xi(p.dimension()), sum = Eigen::VectorXd::Zero(6);
  const int n = 4000;
  for (int t = 0; t < n; ++t) {
    h.sample(rng, xi.data());
    for (int j = 0; j < 6; ++j) sum[j] += h.to_rotated(xi.segment<2>(3 * j)).x();
  }
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(sum[j] / n, (j + 1) * h.delta_l(), 0.05 * h.delta_l());
}

TEST(HeuristicInit, SortingAfterTruncationShrinksTheSpreadOnlySlightly) {
  // x^R_j ~ N(jΔl, Δl/3) truncated to ((j−1)Δl, (j+1)Δl) (±3σ: sd 0.329 Δl), then sorted
  // so that x^R increases: the sort swaps neighbours that crossed and narrows the spread to
  // about 0.32 Δl (docs/model.md). Measured per point, K = 4 on scenario 4.
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p = make_problem(s, 4);
  const HeuristicInitializer h(p);
  std::mt19937_64 rng(17);
  Eigen::VectorXd xi(p.dimension());
  const int n = 20000;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(4), sum2 = Eigen::VectorXd::Zero(4);
  for (int t = 0; t < n; ++t) {
    h.sample(rng, xi.data());
    for (int j = 0; j < 4; ++j) {
      const double e = (h.to_rotated(xi.segment<2>(3 * j)).x() - (j + 1) * h.delta_l()) / h.delta_l();
      sum[j] += e;
      sum2[j] += e * e;
    }
  }
  for (int j = 0; j < 4; ++j) {
    const double mean = sum[j] / n, sd = std::sqrt(sum2[j] / n - mean * mean);
    EXPECT_GT(sd, 0.31) << "j=" << j + 1;
    EXPECT_LT(sd, 0.329) << "j=" << j + 1;  // below the truncated normal's own spread
  }
}

TEST(HeuristicInit, ZFollowsTheTerrainOfEq27) {
  // With Δh → 0 the clearance above ground is carried from S to every control point.
  Scenario s = generate_scenario(paper_scenario_options(4));
  s.bounds.z_max = 500;
  const Problem p = make_problem(s, 6);
  HeuristicInitOptions o;
  o.vertical_spread = 1e-12;
  o.clearance_floor = false;
  const HeuristicInitializer h(p, o);
  const double start_clearance = s.start.z() - s.terrain.height(s.start.x(), s.start.y());
  std::mt19937_64 rng(3);
  Eigen::VectorXd xi(p.dimension());
  for (int t = 0; t < 50; ++t) {
    h.sample(rng, xi.data());
    for (int j = 0; j < 6; ++j) {
      const double clearance = xi[3 * j + 2] - s.terrain.height(xi[3 * j], xi[3 * j + 1]);
      EXPECT_NEAR(clearance, start_clearance, 1e-6);
    }
  }
}

TEST(HeuristicInit, YExtrapolationOfEq26KeepsAStraightLineStraight) {
  // With ΔD → 0, y'_1 = 0 and the extrapolation of points on the S–T line stays on it.
  const Scenario s = generate_scenario(paper_scenario_options(2));
  const Problem p = make_problem(s, 8);
  HeuristicInitOptions o;
  o.lateral_spread = 1e-12;
  const HeuristicInitializer h(p, o);
  std::mt19937_64 rng(5);
  Eigen::VectorXd xi(p.dimension());
  h.sample(rng, xi.data());
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(h.to_rotated(xi.segment<2>(3 * j)).y(), 0.0, 1e-6);
}

TEST(HeuristicInit, SameGeneratorStateSameSample) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p = make_problem(s);
  const HeuristicInitializer h(p);
  std::mt19937_64 a(11), b(11);
  Eigen::VectorXd x(p.dimension()), y(p.dimension());
  h.sample(a, x.data());
  h.sample(b, y.data());
  EXPECT_EQ(x, y);
  h.sample(a, x.data());
  EXPECT_NE(x, y);
}

TEST(HeuristicInit, UniformSamplesFillTheBox) {
  const Scenario s = generate_scenario(paper_scenario_options(1));
  const Problem p = make_problem(s, 5);
  std::mt19937_64 rng(1);
  Eigen::VectorXd xi(p.dimension());
  bool decreasing_seen = false;
  for (int t = 0; t < 200; ++t) {
    sample_uniform(p, rng, xi.data());
    for (int d = 0; d < p.dimension(); ++d) {
      EXPECT_GE(xi[d], p.lower()[d]);
      EXPECT_LE(xi[d], p.upper()[d]);
    }
    for (int j = 1; j < 5; ++j)
      if (xi[3 * j] + xi[3 * j + 1] < xi[3 * (j - 1)] + xi[3 * (j - 1) + 1]) decreasing_seen = true;
  }
  EXPECT_TRUE(decreasing_seen);  // no ordering rule: this is the hybrid-PSO start
}

namespace {

// The y^R law of each sample, rebuilt from the sample itself (docs/model.md,
// "Initialization"): y'_j of eq. 26 from the two previous points in O_R (p_0 = S), the
// window [y' − ΔD, y' + ΔD] and the band [y_min, y_max]. Only points whose band is not cut
// by the map are kept, so the band is exactly eq. 24–25's.
struct LateralDraw {
  double y, y_prime, lo, hi, half_width;
};

std::vector<LateralDraw> lateral_draws(const Scenario& s, const Problem& p, const HeuristicInitializer& h, int samples,
                                       std::uint64_t seed) {
  const int k = p.decision_points();
  const double dD = h.options().lateral_spread * h.delta_l();
  const auto in_map = [&](const Eigen::Vector2d& q) {
    return q.x() > s.bounds.x_min && q.x() < s.bounds.x_max && q.y() > s.bounds.y_min && q.y() < s.bounds.y_max;
  };
  std::vector<LateralDraw> out;
  std::mt19937_64 rng(seed);
  Eigen::VectorXd xi(p.dimension());
  for (int t = 0; t < samples; ++t) {
    h.sample(rng, xi.data());
    Eigen::Vector2d prev2(0, 0), prev1(0, 0);  // S in O_R
    for (int j = 1; j <= k; ++j) {
      const Eigen::Vector2d r = h.to_rotated(xi.segment<2>(3 * (j - 1)));
      double yp = 0.0;
      if (j >= 2) yp = (prev1.y() - prev2.y()) / (prev1.x() - prev2.x()) * (r.x() - prev1.x()) + prev1.y();
      if (in_map(h.from_rotated({r.x(), h.y_min()})) && in_map(h.from_rotated({r.x(), h.y_max()})))
        out.push_back({r.y(), yp, h.y_min(), h.y_max(), dD});
      prev2 = prev1;
      prev1 = r;
    }
  }
  return out;
}

bool on_edge(const LateralDraw& d) { return std::abs(d.y - d.lo) < 1e-9 || std::abs(d.y - d.hi) < 1e-9; }

}  // namespace

TEST(HeuristicInit, ClampedBandEdgesCarryExactlyTheMassOutsideTheBand) {
  // Clamping (the default) puts on an edge every draw of U(y' − ΔD, y' + ΔD) that falls
  // outside the band: the edge count must match that mass, sample by sample, and nothing
  // else may sit on an edge.
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p(s);
  HeuristicInitOptions o;
  o.clearance_floor = false;
  ASSERT_EQ(o.lateral_band, LateralBand::Clamp);
  const HeuristicInitializer h(p, o);
  const std::vector<LateralDraw> draws = lateral_draws(s, p, h, 20000, 9);
  ASSERT_GT(draws.size(), 50000u);
  double expected = 0, variance = 0;
  long observed = 0;
  for (const LateralDraw& d : draws) {
    const double outside =
        std::max(0.0, d.lo - (d.y_prime - d.half_width)) + std::max(0.0, d.y_prime + d.half_width - d.hi);
    const double mass = std::min(1.0, outside / (2 * d.half_width));
    expected += mass;
    variance += mass * (1 - mass);
    observed += on_edge(d);
  }
  EXPECT_GT(observed, 0.2 * draws.size());  // the pile-up the option exists to avoid
  EXPECT_NEAR(observed, expected, 5 * std::sqrt(variance) + 1);
}

TEST(HeuristicInit, TruncatedBandHasNoPileUpAndIsUniformOnTheWindowInsideTheBand) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p(s);
  HeuristicInitOptions o;
  o.clearance_floor = false;
  o.lateral_band = LateralBand::Truncate;
  const HeuristicInitializer h(p, o);
  const std::vector<LateralDraw> draws = lateral_draws(s, p, h, 20000, 9);
  ASSERT_GT(draws.size(), 50000u);
  long edges = 0, low_tenth = 0, high_tenth = 0, windowed = 0, recentred = 0;
  for (const LateralDraw& d : draws) {
    edges += on_edge(d);
    ASSERT_GE(d.y, d.lo - 1e-9);
    ASSERT_LE(d.y, d.hi + 1e-9);
    double a = std::max(d.y_prime - d.half_width, d.lo), b = std::min(d.y_prime + d.half_width, d.hi);
    if (a > b) {  // the window misses the band: centred on the nearest edge
      ++recentred;
      const double edge = d.y_prime > d.hi ? d.hi : d.lo;
      a = std::max(edge - d.half_width, d.lo);
      b = std::min(edge + d.half_width, d.hi);
    }
    ASSERT_GE(d.y, a - 1e-7);
    ASSERT_LE(d.y, b + 1e-7);
    if (b - a < 1e-6) continue;
    const double u = (d.y - a) / (b - a);
    ++windowed;
    low_tenth += u < 0.1;
    high_tenth += u > 0.9;
  }
  // A continuous law: an exact edge has probability ~2^-53 a draw.
  EXPECT_EQ(edges, 0);
  // Uniform on [a, b]: each tenth holds 10 % (binomial, 5 standard deviations).
  const double sd = std::sqrt(windowed * 0.1 * 0.9);
  EXPECT_NEAR(low_tenth, 0.1 * windowed, 5 * sd);
  EXPECT_NEAR(high_tenth, 0.1 * windowed, 5 * sd);
  EXPECT_LT(recentred, 0.2 * draws.size());
}

TEST(HeuristicInit, BothBandRulesAreDeterministicAndShareTheDrawsInsideTheBand) {
  // One uniform draw a coordinate in both rules: the generator advances identically, and a
  // draw that Clamp leaves untouched (window inside the band) is the same under Truncate.
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p(s);
  HeuristicInitOptions clamp, trunc;
  trunc.lateral_band = LateralBand::Truncate;
  const HeuristicInitializer hc(p, clamp), ht(p, trunc);
  std::mt19937_64 a(21), b(21), c(21);
  Eigen::VectorXd x(p.dimension()), y(p.dimension()), z(p.dimension());
  int compared = 0;
  for (int t = 0; t < 200; ++t) {
    ht.sample(a, x.data());
    ht.sample(b, y.data());
    EXPECT_EQ(x, y);
    hc.sample(c, z.data());
    // The first control point's window is [−ΔD, ΔD] about the S–T line.
    const Eigen::Vector2d rx = ht.to_rotated(x.segment<2>(0)), rz = hc.to_rotated(z.segment<2>(0));
    EXPECT_NEAR(rx.x(), rz.x(), 1e-9);
    ASSERT_TRUE(-hc.delta_l() > hc.y_min() && hc.delta_l() < hc.y_max());
    const auto in_map = [&](double yr) {
      const Eigen::Vector2d q = hc.from_rotated({rz.x(), yr});
      return q.x() > s.bounds.x_min && q.x() < s.bounds.x_max && q.y() > s.bounds.y_min && q.y() < s.bounds.y_max;
    };
    if (!in_map(-hc.delta_l()) || !in_map(hc.delta_l())) continue;  // the map cuts the window
    EXPECT_NEAR(rx.y(), rz.y(), 1e-9);
    ++compared;
  }
  EXPECT_GT(compared, 50);
  EXPECT_EQ(a(), c());  // same number of engine outputs consumed
}
