// The documented limits (hhpso/limits.hpp): every one is checked at load, before any large
// allocation or long computation, with an InvalidInput naming the field; nothing beyond them
// crashes, hangs or yields a non-finite number.
#include <chrono>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/scenario.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

/// A document with `extra` spliced in after the start and goal (",\"key\": value, ...").
std::string doc(const std::string& extra) { return R"({"start": [5, 5, 10], "goal": [95, 95, 10])" + extra + "}"; }

/// from_json must throw InvalidInput whose message holds `fragment`.
void expect_rejected(const std::string& text, const std::string& fragment) {
  try {
    Scenario::from_json(text);
    FAIL() << "accepted; expected an error naming " << fragment;
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  out.reserve(s.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

}  // namespace

TEST(Limits, DeepNestingIsRejectedNotAStackOverflow) {
  const int depth = 100000;
  expect_rejected(doc(R"(, "terrain": {"type": "perlin", "seed": )" + repeat("[", depth) + repeat("]", depth) + "}"),
                  "deep");
  expect_rejected(repeat("[", depth), "deep");
  expect_rejected(repeat("{\"a\":", depth) + "1" + repeat("}", depth), "deep");
}

TEST(Limits, LongListsStopWhileParsing) {
  std::string radars = R"(, "radars": [)";
  for (std::size_t i = 0; i <= Limits::kMaxJsonArrayItems; ++i)
    radars += std::string(i ? "," : "") + R"({"position": [50, 50], "range": 1})";
  expect_rejected(doc(radars + "]"), "radars holds more than 10000 items");
  expect_rejected(doc(R"(, "terrain": {"type": "perlin", "layers": [)" +
                      repeat(R"({"frequency": 1, "amplitude": 1},)", 20) + R"({"frequency": 1, "amplitude": 1}]})"),
                  "terrain.layers must hold at most 16");
}

TEST(Limits, DocumentsThatAreNotUtf8JsonAreRejected) {
  const std::string valid = doc("");
  EXPECT_NO_THROW(Scenario::from_json(valid));
  expect_rejected(valid + std::string(1, '\0'), "NUL byte");
  expect_rejected(valid + std::string(1, '\0') + "garbage", "NUL byte");
  expect_rejected("\xFF\xFE{\0\"\0", "UTF-16");
  expect_rejected(R"({"name": "caf)"
                  "\xC3\x28"
                  R"(", "start": [5, 5, 10], "goal": [95, 95, 10]})",
                  "not UTF-8");
  expect_rejected("\x89PNG\r\n\x1a\n", "not UTF-8");
  // A UTF-8 byte-order mark is fine, and so is UTF-8 text in a string.
  EXPECT_NO_THROW(Scenario::from_json("\xEF\xBB\xBF" + valid));
  EXPECT_NO_THROW(Scenario::from_json(R"({"name": "Zürich", "start": [5, 5, 10], "goal": [95, 95, 10]})"));
  expect_rejected(doc(R"(, "weights": [1, 1, 1, 1, 1)" + repeat("0", 400) + "]"), "weights");
}

TEST(Limits, MapAndTerrainSizesAreCheckedBeforeAllocating) {
  const auto t0 = std::chrono::steady_clock::now();
  expect_rejected(doc(R"(, "map": {"x_max": 1e12})"), "map.x_max");
  expect_rejected(doc(R"(, "map": {"x_min": 0, "x_max": 1e7, "y_max": 1e7})"), "terrain.spacing 1 is too fine");
  expect_rejected(doc(R"(, "terrain": {"type": "flat", "spacing": 1e-9})"), "terrain.spacing");
  expect_rejected(
      doc(R"(, "terrain": {"type": "perlin", "spacing": 0.01, "layers": [)" +
          repeat(R"({"frequency": 0.05, "amplitude": 2},)", 9) + R"({"frequency": 0.05, "amplitude": 2}]})"),
      "terrain.spacing");
  expect_rejected(
      doc(R"(, "terrain": {"type": "perlin", "spacing": 0.05, "layers": [)" +
          repeat(R"({"frequency": 0.05, "amplitude": 2},)", 9) + R"({"frequency": 0.05, "amplitude": 2}]})"),
      "noise values, more than the limit");
  expect_rejected(doc(R"(, "terrain": {"type": "grid", "spacing": 1e12, "heights": [[0, 0], [0, 0]]})"), "terrain");
  expect_rejected(doc(R"(, "terrain": {"type": "perlin", "layers": [{"frequency": 1e300, "amplitude": 1}]})"),
                  "terrain.layers[0].frequency");
  // All of that without building a single large grid.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(Limits, CoordinatesMustLieInTheWorldBox) {
  expect_rejected(doc(R"(, "no_fly_zones": [{"shape": "box", "center": [1e308, 50], "size": [4, 4]}])"),
                  "no_fly_zones[0]");
  expect_rejected(doc(R"(, "no_fly_zones": [{"shape": "cylinder", "center": [5000, 50], "radius": 4}])"),
                  "no_fly_zones[0] footprint");
  expect_rejected(
      doc(R"(, "no_fly_zones": [{"shape": "box", "center": [50, 50], "size": [4, 4], "z_min": 1e300, "z_max": 1e301}])"),
      "no_fly_zones[0] z range");
  expect_rejected(doc(R"(, "radars": [{"position": [50, 50, 1e12], "range": 10}])"), "radars[0].position");
  expect_rejected(doc(R"(, "missiles": [{"position": [50, 50], "range": 1e77}])"), "missiles[0].range");
  expect_rejected(doc(R"(, "radars": [{"position": [50, 50], "range": 1e308}])"), "radars[0].range");
  // The world box is the map grown by kWorldMargin map extents: a site just inside is fine.
  EXPECT_NO_THROW(Scenario::from_json(doc(R"(, "radars": [{"position": [-900, 50, 0], "range": 10}])")));
}

TEST(Limits, ModelParametersStayInRange) {
  expect_rejected(doc(R"(, "weights": [1e308, 0.1, 0.3, 0.3, 0.1])"), "weights[0]");
  expect_rejected(doc(R"(, "vehicle": {"glide": [1e308, 0, -0.3]})"), "vehicle.glide[0]");
  expect_rejected(doc(R"(, "vehicle": {"climb": [0, 0, 1e9]})"), "vehicle.climb[2]");
  expect_rejected(doc(R"(, "vehicle": {"h_safe": 1e300})"), "vehicle.h_safe");
  expect_rejected(doc(R"(, "radar_model": {"sigma": 1e-300})"), "radar_model.sigma");
  expect_rejected(doc(R"(, "radar_model": {"zeta1": 1e300})"), "radar_model.zeta1");
  expect_rejected(doc(R"(, "radar_model": {"zeta2": 1e300})"), "radar_model.zeta2");
}

TEST(Limits, ScenariosBuiltInCodeGetTheSameChecks) {
  Scenario s = flat_world();
  s.missiles.push_back(Missile{Vector3(50, 50, 0), 1e77});
  EXPECT_THROW(CostModel{s}, InvalidInput);
  s = flat_world();
  s.weights[2] = 1e308;
  EXPECT_THROW(CostModel{s}, InvalidInput);
  EXPECT_THROW(NoFlyZone::box(1e308, 0, 1, 1, 0), InvalidInput);
  EXPECT_THROW(NoFlyZone::cylinder(0, 0, 1e300), InvalidInput);
  EXPECT_THROW(Terrain::flat(0, 0, 1e12, 1e12, 1.0), InvalidInput);
  EXPECT_THROW(Terrain::perlin(0, 0, 100, 100, 1.0, std::vector<PerlinLayer>(17, PerlinLayer{0.1, 1}), 0),
               InvalidInput);
  EXPECT_THROW(Problem(flat_world(), ProblemOptions{1000000, 4}), InvalidInput);
  EXPECT_THROW(Problem(flat_world(), ProblemOptions{35, 1000}), InvalidInput);
}

TEST(Limits, EvaluatedPathsMustLieInTheWorldBox) {
  const CostModel model(flat_world());
  for (double far : {1e9, 1e12, 1e300}) {
    const Points w = points({{5, 5, 10}, {50, 50, far}, {95, 95, 10}});
    EXPECT_THROW(model.evaluate(w), InvalidInput) << far;
    const Points v = points({{5, 5, 10}, {far, 50, 10}, {95, 95, 10}});
    EXPECT_THROW(model.evaluate(v), InvalidInput) << far;
  }
  EXPECT_THROW(model.evaluate(Points::Zero(Limits::kMaxWaypoints + 1, 3)), InvalidInput);
}

TEST(Limits, EverythingInsideTheLimitsIsFinite) {
  // The largest values the limits allow, all at once: every number of the breakdown is finite.
  Scenario s = flat_world();
  const WorldBox world = s.bounds.world();
  s.radars.push_back(Radar{Vector3(50, 50, 0), world.extent()});
  s.missiles.push_back(Missile{Vector3(50, 50, 0), world.extent()});
  s.radar_model = RadarModel{Limits::kMinSigma, Limits::kMaxZeta1, Limits::kMaxZeta2};
  s.weights = {Limits::kMaxWeight, Limits::kMaxWeight, Limits::kMaxWeight, Limits::kMaxWeight, Limits::kMaxWeight};
  s.limits.climb = {Limits::kMaxSlopeCoefficient, -Limits::kMaxSlopeCoefficient, Limits::kMaxSlopeCoefficient};
  s.limits.glide = {-Limits::kMaxSlopeCoefficient, Limits::kMaxSlopeCoefficient, -Limits::kMaxSlopeCoefficient};
  const CostModel model(s);
  const Points w = points({{5, 5, 10},
                           {world.x_max, world.y_min, world.z_max},
                           {world.x_min, world.y_max, world.z_min},
                           {world.x_min, world.y_max, world.z_min},
                           {95, 95, 10}});
  const Evaluation e = model.evaluate(w);
  for (double v :
       {e.f1_length, e.f2_altitude, e.f3_radar, e.f4_missile, e.f5_smoothness, e.g1_climb, e.g2_glide, e.g3_turn,
        e.g4_altitude, e.constraint_value, e.objective, e.min_polyline_clearance, e.fitness(Limits::kMaxPenalty)})
    EXPECT_TRUE(std::isfinite(v)) << v;
}

// The worst finding: a path straight through a zone whose z range is huge got strict
// success. Box, cylinder and polygon, z range up to the largest doubles.
TEST(Limits, PathThroughAHugeZoneNeverGetsStrictSuccess) {
  for (const char* zr : {"1e4", "1e300", "1e308", "1.7976931348623157e308"}) {
    for (const std::string shape :
         {std::string(R"("shape": "box", "center": [50, 50], "size": [4, 4])"),
          std::string(R"("shape": "cylinder", "center": [50, 50], "radius": 2)"),
          std::string(R"("shape": "polygon", "vertices": [[48, 48], [52, 48], [52, 52], [48, 52]])")}) {
      const Scenario s = Scenario::from_json(R"({"start": [5, 50, 10], "goal": [95, 50, 10], "no_fly_zones": [{)" +
                                             shape + R"(, "z_min": -)" + zr + R"(, "z_max": )" + zr + "}]}");
      const CostModel model(s);
      const Evaluation e = model.evaluate(points({{5, 50, 10}, {95, 50, 10}}));
      EXPECT_FALSE(e.strict_success) << shape << " " << zr;
      EXPECT_EQ(e.first_segment_in_nfz, 0) << shape << " " << zr;
    }
  }
}
