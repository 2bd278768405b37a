// The lead-in (ProblemOptions::lead_in): the turn at the junction joins f5 and g3, an empty
// lead-in changes no bit, bad lead-ins are refused.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/error.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

// Every field of two evaluations, bit for bit (NaN equal to NaN).
void expect_identical(const Evaluation& a, const Evaluation& b) {
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_TRUE(same(a.f1_length, b.f1_length));
  EXPECT_TRUE(same(a.f2_altitude, b.f2_altitude));
  EXPECT_TRUE(same(a.f3_radar, b.f3_radar));
  EXPECT_TRUE(same(a.f4_missile, b.f4_missile));
  EXPECT_TRUE(same(a.f5_smoothness, b.f5_smoothness));
  EXPECT_TRUE(same(a.g1_climb, b.g1_climb));
  EXPECT_TRUE(same(a.g2_glide, b.g2_glide));
  EXPECT_TRUE(same(a.g3_turn, b.g3_turn));
  EXPECT_TRUE(same(a.g4_altitude, b.g4_altitude));
  EXPECT_EQ(a.h1_nfz, b.h1_nfz);
  EXPECT_TRUE(same(a.constraint_value, b.constraint_value));
  EXPECT_TRUE(same(a.objective, b.objective));
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.strict_success, b.strict_success);
  EXPECT_EQ(a.first_segment_in_nfz, b.first_segment_in_nfz);
  EXPECT_TRUE(same(a.min_polyline_clearance, b.min_polyline_clearance));
}

}  // namespace

TEST(Cost, LeadInAddsTheTurnAtTheJunction) {
  // A straight path east; the lead-in comes from the south, so the vehicle turns 90° at the
  // start: g3 sees it (90° − 45°), f5 is its mean over the three turns, the rest is unchanged.
  const Scenario s = flat_world();
  const CostModel model(s);
  const Points w = points({{10, 10, 10}, {20, 10, 10}, {30, 10, 10}, {40, 10, 10}});
  const Evaluation plain = model.evaluate(w);
  EXPECT_NEAR(plain.g3_turn, -deg(45), 1e-12);
  EXPECT_EQ(plain.f5_smoothness, 0.0);
  EXPECT_TRUE(plain.strict_success);
  const Evaluation sharp = model.evaluate(w, points({{10, -10, 10}, {10, 0, 10}, {10, 5, 10}}));
  EXPECT_NEAR(sharp.g3_turn, deg(45), 1e-12);
  EXPECT_NEAR(sharp.f5_smoothness, (kPi / 2) / 3, 1e-12);
  EXPECT_NEAR(sharp.constraint_value, deg(45) * deg(45), 1e-12);
  EXPECT_FALSE(sharp.success);  // CV 0.62 > 0.1
  EXPECT_FALSE(sharp.strict_success);
  EXPECT_EQ(sharp.f1_length, plain.f1_length);
  EXPECT_EQ(sharp.f2_altitude, plain.f2_altitude);
  EXPECT_EQ(sharp.g1_climb, plain.g1_climb);
  EXPECT_EQ(sharp.g4_altitude, plain.g4_altitude);
  EXPECT_NEAR(sharp.objective - plain.objective, s.weights[4] * (kPi / 2) / 3, 1e-12);
  // Only the junction counts: a lead-in with its own sharp turns but arriving along the path
  // changes nothing but f5's count of turns.
  const Evaluation aligned = model.evaluate(w, points({{0, 30, 10}, {0, 10, 10}, {5, 10, 10}}));
  EXPECT_NEAR(aligned.g3_turn, -deg(45), 1e-12);
  EXPECT_EQ(aligned.f5_smoothness, 0.0);
  EXPECT_TRUE(aligned.strict_success);
  // A gentle 30° turn passes; a lead-in ending on the start takes the heading before it.
  const Evaluation gentle =
      model.evaluate(w, points({{10 - 10 * std::cos(deg(30)), 10 - 10 * std::sin(deg(30)), 10}, {10, 10, 10}}));
  EXPECT_NEAR(gentle.g3_turn, deg(30) - deg(45), 1e-12);
  EXPECT_TRUE(gentle.strict_success);
  // A vertical lead-in has no heading: the junction turns by 0.
  const Evaluation vertical = model.evaluate(w, points({{10, 10, 0}, {10, 10, 5}}));
  EXPECT_EQ(vertical.g3_turn, plain.g3_turn);
  // The hot path adds the same turn.
  Evaluation hot;
  model.evaluate(w.data(), 4, hot);
  model.add_lead_in_turn(w.data(), 4, CostModel::lead_in_heading(points({{10, 0, 10}, {10, 5, 10}}), w.row(0)), hot);
  EXPECT_EQ(hot.g3_turn, sharp.g3_turn);
  EXPECT_EQ(hot.objective, sharp.objective);
  EXPECT_FALSE(hot.strict_success);
}

TEST(Cost, EmptyLeadInIsBitIdentical) {
  const CostModel model(paper(4));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(0, 100), z(0, 60);
  for (int trial = 0; trial < 50; ++trial) {
    Points w(35, 3);
    for (int i = 0; i < 35; ++i) w.row(i) << xy(rng), xy(rng), z(rng);
    expect_identical(model.evaluate(w, Points(0, 3)), model.evaluate(w));
  }
}

TEST(Cost, RejectsBadLeadIns) {
  const CostModel model(flat_world());
  const Points w = points({{10, 10, 10}, {20, 10, 10}});
  EXPECT_THROW(model.evaluate(w, points({{1, 2, std::nan("")}})), InvalidInput);
  EXPECT_THROW(model.evaluate(w, points({{1, 2, 3}, {5e3, 2, 3}})), InvalidInput);
  EXPECT_THROW(model.evaluate(w, Points::Constant(Limits::kMaxLeadIn + 1, 3, 5.0)), InvalidInput);
  try {
    model.evaluate(w, points({{1, 2, 3}, {5e3, 2, 3}}));
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("lead_in[1]"), std::string::npos) << e.what();
  }
}
