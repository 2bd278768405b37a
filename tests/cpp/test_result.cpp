// Result: construction from a decision vector and the JSON round trip.
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"
#include "hhpso/result.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

Result sample_result() {
  const Scenario s = generate_scenario(paper_scenario_options(3));
  PlannerOptions o;
  o.seed = 5;
  o.iterations = 6;
  return plan(s, o);
}

void expect_same(const Result& a, const Result& b) {
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.control_points, b.control_points);
  EXPECT_EQ(a.waypoints, b.waypoints);
  const Evaluation &x = a.evaluation, &y = b.evaluation;
  EXPECT_EQ(x.f1_length, y.f1_length);
  EXPECT_EQ(x.f2_altitude, y.f2_altitude);
  EXPECT_EQ(x.f3_radar, y.f3_radar);
  EXPECT_EQ(x.f4_missile, y.f4_missile);
  EXPECT_EQ(x.f5_smoothness, y.f5_smoothness);
  EXPECT_EQ(x.g1_climb, y.g1_climb);
  EXPECT_EQ(x.g2_glide, y.g2_glide);
  EXPECT_EQ(x.g3_turn, y.g3_turn);
  EXPECT_EQ(x.g4_altitude, y.g4_altitude);
  EXPECT_EQ(x.h1_nfz, y.h1_nfz);
  EXPECT_EQ(x.constraint_value, y.constraint_value);
  EXPECT_EQ(x.objective, y.objective);
  EXPECT_EQ(x.success, y.success);
  EXPECT_EQ(x.strict_success, y.strict_success);
  EXPECT_EQ(x.first_segment_in_nfz, y.first_segment_in_nfz);
  EXPECT_EQ(x.min_polyline_clearance, y.min_polyline_clearance);
  EXPECT_EQ(a.history_fitness, b.history_fitness);
  EXPECT_EQ(a.history_constraint_value, b.history_constraint_value);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.restart, b.restart);
  EXPECT_EQ(a.time_s, b.time_s);
}

}  // namespace

TEST(Result, MakeResultDescribesTheDecisionVector) {
  const Scenario s = generate_scenario(paper_scenario_options(2));
  ProblemOptions po;
  po.control_points = 4;
  po.waypoints = 20;
  const Problem p(s, po);
  Eigen::VectorXd xi(p.dimension());
  for (int j = 0; j < 4; ++j) xi.segment<3>(3 * j) << 20 + 15 * j, 25 + 15 * j, 12;
  const Result r = make_result(p, xi.data(), "hhpso", 9);
  EXPECT_EQ(r.algorithm, "hhpso");
  EXPECT_EQ(r.seed, 9u);
  EXPECT_EQ(r.scenario, s.name);
  ASSERT_EQ(r.control_points.rows(), 6);
  EXPECT_EQ(Vector3(r.control_points.row(0).transpose()), s.start);
  EXPECT_EQ(Vector3(r.control_points.row(5).transpose()), s.goal);
  EXPECT_EQ(Vector3(r.control_points.row(2).transpose()), Vector3(35, 40, 12));
  ASSERT_EQ(r.waypoints.rows(), 20);
  EXPECT_EQ(r.waypoints, p.waypoints(xi));
  const Evaluation e = p.evaluate(xi);
  EXPECT_EQ(r.evaluation.objective, e.objective);
  EXPECT_EQ(r.evaluation.constraint_value, e.constraint_value);
  EXPECT_EQ(r.evaluation.strict_success, e.strict_success);
  EXPECT_DOUBLE_EQ(r.fitness(), e.objective + 10.0 * e.constraint_value);
}

TEST(Result, JsonHasTheIssuesTopLevelKeys) {
  const Result r = sample_result();
  const auto j = nlohmann::json::parse(r.to_json());
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  const std::set<std::string> expected = {"algorithm",      "seed",        "scenario",      "success",
                                          "strict_success", "certified",   "fitness",       "constraint_value",
                                          "objectives",     "constraints", "certification", "waypoints",
                                          "control_points", "evaluations", "time_s",        "history"};
  EXPECT_EQ(keys, expected);
  for (const char* k : {"zone_clearance", "nearest_zone", "terrain_clearance"})
    EXPECT_TRUE(j["certification"].contains(k)) << k;
  for (const char* k : {"f1_length", "f2_altitude", "f3_radar", "f4_missile", "f5_smoothness"})
    EXPECT_TRUE(j["objectives"].contains(k)) << k;
  for (const char* k : {"g1_climb", "g2_glide", "g3_turn", "g4_altitude", "h1_nfz"})
    EXPECT_TRUE(j["constraints"].contains(k)) << k;
  EXPECT_EQ(j["waypoints"].size(), 35u);
  EXPECT_EQ(j["waypoints"][0].size(), 3u);
  EXPECT_EQ(j["history"]["fitness"].size(), static_cast<std::size_t>(r.iterations));
  EXPECT_EQ(j["fitness"].get<double>(), r.fitness());
  EXPECT_EQ(j["success"].get<bool>(), r.success());
}

TEST(Result, JsonRoundTripIsExact) {
  const Result r = sample_result();
  expect_same(Result::from_json(r.to_json()), r);
  expect_same(Result::from_json(r.to_json(-1)), r);  // compact form too
  // Every key the writer writes, the reader reads back (the certification included).
  EXPECT_EQ(Result::from_json(r.to_json()).to_json(), r.to_json());
  Result certified = r;
  certified.certification.certified = true;
  certified.certification.zone_clearance = INFINITY;  // no zone: written as null
  certified.certification.nearest_zone = -1;
  certified.certification.terrain_clearance = 2.5;
  const Result back = Result::from_json(certified.to_json());
  EXPECT_TRUE(back.certified());
  EXPECT_EQ(back.certification.zone_clearance, INFINITY);
  EXPECT_EQ(back.certification.terrain_clearance, 2.5);
  EXPECT_EQ(back.to_json(), certified.to_json());
  // A large seed survives as an unsigned 64-bit integer.
  Result big = r;
  big.seed = 18446744073709551615ull;
  EXPECT_EQ(Result::from_json(big.to_json()).seed, big.seed);
}

TEST(Result, MalformedJsonIsInvalidInput) {
  EXPECT_THROW(Result::from_json("{not json"), InvalidInput);
  EXPECT_THROW(Result::from_json("[1, 2]"), InvalidInput);
  auto j = nlohmann::json::parse(sample_result().to_json());
  j.erase("waypoints");
  try {
    Result::from_json(j.dump());
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("waypoints"), std::string::npos) << e.what();
  }
  j = nlohmann::json::parse(sample_result().to_json());
  j["waypoints"][3] = {1, 2};
  EXPECT_THROW(Result::from_json(j.dump()), InvalidInput);
  j = nlohmann::json::parse(sample_result().to_json());
  j["seed"] = -3;
  EXPECT_THROW(Result::from_json(j.dump()), InvalidInput);
  j = nlohmann::json::parse(sample_result().to_json());
  j["objectives"].erase("f3_radar");
  EXPECT_THROW(Result::from_json(j.dump()), InvalidInput);
}

TEST(Result, DocumentLimitsHoldWithoutExhaustingTheStack) {
  auto message = [](const std::string& text) {
    try {
      Result::from_json(text);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  // 100,000 nested lists would overflow a recursive parser's stack; the limit stops it.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string m = message(deep);
  EXPECT_NE(m.find("result: document nests objects and lists more than 64 deep"), std::string::npos) << m;
  // A control character in the input is never quoted raw: the message stays one line.
  const std::string control = message("{\"algorithm\": \"a\x01\" \"b\"");
  EXPECT_EQ(control.find('\x01'), std::string::npos) << control;
  EXPECT_NE(control.find("malformed JSON"), std::string::npos) << control;
  // A history as long as the planner may run still reads back.
  Result r = sample_result();
  r.history_fitness.assign(20000, 1.0);
  r.history_constraint_value.assign(20000, 0.0);
  r.iterations = 20000;
  EXPECT_EQ(Result::from_json(r.to_json(-1)).history_fitness.size(), 20000u);
}
