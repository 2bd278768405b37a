// Scenario JSON: every bad-input case, each refused with an InvalidInput naming the field.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/scenario_generator.hpp"
#include "scenario_documents.hpp"

using namespace hhpso;
using namespace hhpso_test;
namespace fs = std::filesystem;

TEST(ScenarioBadInput, MalformedJson) {
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, 10])", {"JSON"});
  expect_invalid(R"({"start": [5, 5, 10],, "goal": [95, 95, 10]})", {"JSON"});
  expect_invalid("", {"JSON"});
  expect_invalid("[1, 2, 3]", {"object"});
  expect_invalid("not json", {"JSON"});
}

TEST(ScenarioBadInput, MissingKey) {
  expect_invalid(R"({"goal": [95, 95, 10]})", {"start"});
  expect_invalid(R"({"start": [5, 5, 10]})", {"goal"});
  expect_invalid(with(R"("range": 10)", R"("rang": 10)"), {"radars[0]", "rang"});
  expect_invalid(with(R"("shape": "cylinder", )", ""), {"no_fly_zones[1]", "shape"});
  expect_invalid(with(R"("radius": 3, )", ""), {"no_fly_zones[1]", "radius"});
  expect_invalid(with(R"("position": [30, 20], )", ""), {"radars[0]", "position"});
}

TEST(ScenarioBadInput, MistypedKey) {
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": "5, 5, 10")"), {"start"});
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": [5, 5])"), {"start"});
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": [5, "5", 10])"), {"start[1]"});
  expect_invalid(with(R"("range": 10)", R"("range": "10")"), {"radars[0].range"});
  expect_invalid(with(R"("name": "unit")", R"("name": 7)"), {"name"});
  expect_invalid(with(R"("radars": [)", R"("radars": {"a": 1}, "x": [)"), {"radars"});
  expect_invalid(with(R"("weights": [0.2, 0.1, 0.3, 0.3, 0.1])", R"("weights": [0.2, 0.1])"), {"weights"});
  expect_invalid(with(R"("shape": "box")", R"("shape": "star")"), {"no_fly_zones[0].shape", "star"});
  expect_invalid(with(R"("type": "flat")", R"("type": "hilly")"), {"terrain.type", "hilly"});
  expect_invalid(with(R"("h_safe": 4)", R"("h_safe": true)"), {"vehicle.h_safe"});
  expect_invalid(with(R"("map": {)", R"("map": 5, "x": {)"), {"map"});
}

TEST(ScenarioBadInput, NonFiniteNumbers) {
  // JSON has no NaN or infinity literals; 1e999 overflows a double, NaN is not JSON.
  expect_invalid(with(R"("range": 10)", R"("range": 1e999)"), {"1e999"});
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": [5, 5, 1e999])"), {"1e999"});
  expect_invalid(with(R"("h_safe": 4)", R"("h_safe": -1e999)"), {"1e999"});
  expect_invalid(with(R"("range": 10)", R"("range": NaN)"), {"JSON"});
  expect_invalid(with(R"("h_safe": 4)", R"("h_safe": Infinity)"), {"JSON"});
}

// The message should name the field too, as every InvalidInput does; nlohmann rejects 1e999
// while parsing, before any field is known. Enable when the parser reports the path.
TEST(ScenarioBadInput, NonFiniteNumbersNameTheField) {
  expect_invalid(with(R"("range": 10)", R"("range": 1e999)"), {"radars[0].range"});
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": [5, 5, 1e999])"), {"start[2]"});
  expect_invalid(with(R"("h_safe": 4)", R"("h_safe": -1e999)"), {"vehicle.h_safe"});
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, Infinity]})", {"goal"});
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, 10], "radars": [{"position": [1, NaN]}]})",
                 {"radars[0].position"});
}

TEST(ScenarioBadInput, NegativeRangesAndSizes) {
  expect_invalid(with(R"("range": 10)", R"("range": -2)"), {"radars[0].range", "-2"});
  expect_invalid(with(R"("range": 8)", R"("range": 0)"), {"missiles[0].range"});
  expect_invalid(with(R"("size": [6, 3])", R"("size": [6, -3])"), {"no_fly_zones[0].size"});
  expect_invalid(with(R"("radius": 3)", R"("radius": -1)"), {"no_fly_zones[1].radius"});
  expect_invalid(with(R"("spacing": 2)", R"("spacing": -1)"), {"terrain.spacing"});
  expect_invalid(with(R"("h_safe": 4)", R"("h_safe": -4)"), {"vehicle.h_safe"});
  expect_invalid(with(R"("x_max": 60)", R"("x_max": -60)"), {"map.x_max"});
  expect_invalid(with(R"("zeta2": 3.75e-6)", R"("zeta2": -1)"), {"radar_model.zeta2"});
  expect_invalid(with(R"("weights": [0.2, 0.1)", R"("weights": [-0.2, 0.1)"), {"weights[0]"});
  expect_invalid(with(R"("z_min": 0, "z_max": 20)", R"("z_min": 20, "z_max": 0)"), {"no_fly_zones[1]", "z_"});
}

TEST(ScenarioBadInput, StartOrGoalOutsideTheMap) {
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": [-1, 5, 10])"), {"start", "outside"});
  expect_invalid(with(R"("goal": [55, 35, 12])", R"("goal": [55, 41, 12])"), {"goal", "outside"});
  expect_invalid(with(R"("goal": [55, 35, 12])", R"("goal": [55, 35, 90])"), {"goal", "z_max"});
}

TEST(ScenarioBadInput, StartOrGoalBelowTheTerrain) {
  expect_invalid(with(R"("start": [5, 5, 10])", R"("start": [5, 5, -0.5])"), {"start", "below"});
  const std::string hills =
      R"({"map": {"x_min": 0, "x_max": 2, "y_min": 0, "y_max": 2, "z_max": 50},
          "start": [0.5, 0.5, 11], "goal": [1.5, 1.5, 3],
          "terrain": {"type": "grid", "heights": [[10, 10, 10], [10, 10, 10], [10, 10, 10]]}})";
  expect_invalid(hills, {"goal", "below"});
}

TEST(ScenarioBadInput, StartOrGoalInsideANoFlyZone) {
  expect_invalid(with(R"("center": [40, 10])", R"("center": [5, 5])"), {"start", "no_fly_zones[0]"});
  expect_invalid(with(R"("center": [15, 25])", R"("center": [55, 35])"), {"goal", "no_fly_zones[1]"});
  // A zone that ends below the goal's altitude (12 m) does not hold it.
  std::string low = with(R"("center": [15, 25])", R"("center": [55, 35])");
  low.replace(low.find(R"("z_max": 20)"), 11, R"("z_max": 11)");
  EXPECT_NO_THROW(Scenario::from_json(low));
}

TEST(ScenarioBadInput, StartEqualsGoal) {
  expect_invalid(with(R"("goal": [55, 35, 12])", R"("goal": [5, 5, 10])"), {"start", "goal"});
}

TEST(ScenarioBadInput, BadGrids) {
  const std::string head = R"({"start": [0.5, 0.5, 5], "goal": [1.5, 1.5, 5], "map": {"x_max": 2, "y_max": 2},
                               "terrain": {"type": "grid", "heights": )";
  EXPECT_NO_THROW(Scenario::from_json(head + "[[0, 1, 0], [1, 2, 1], [0, 1, 0]]}}"));
  expect_invalid(head + "[[0, 1, 0], [1, 2], [0, 1, 0]]}}", {"terrain.heights[1]"});
  expect_invalid(head + "[[0, 1, 0]]}}", {"terrain.heights", "2x2"});
  expect_invalid(head + "[[0], [1]]}}", {"terrain.heights", "2x2"});
  expect_invalid(head + "[]}}", {"terrain.heights"});
  expect_invalid(head + "[[0, 1], [1, \"x\"]]}}", {"terrain.heights[1][1]"});
  expect_invalid(head + "5}}", {"terrain.heights"});
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, 10], "terrain": {"type": "grid"}})", {"terrain.heights"});
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, 10],
                     "terrain": {"type": "perlin", "layers": [{"frequency": -1, "amplitude": 3}]}})",
                 {"terrain.layers[0].frequency"});
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, 10],
                     "terrain": {"type": "perlin", "seed": -3, "layers": [{"frequency": 1, "amplitude": 3}]}})",
                 {"terrain.seed"});
}

TEST(ScenarioBadInput, UnknownKeys) {
  expect_invalid(with(R"("name": "unit")", R"("name": "unit", "colour": "red")"), {"colour"});
  expect_invalid(with(R"("range": 10)", R"("range": 10, "power": 5)"), {"radars[0].power"});
  expect_invalid(with(R"("h_safe": 4)", R"("h_safe": 4, "hsafe": 4)"), {"vehicle.hsafe"});
  expect_invalid(with(R"("radius": 3)", R"("radius": 3, "size": [1, 2])"), {"no_fly_zones[1].size"});
  expect_invalid(with(R"("x_min": 0)", R"("x_min": 0, "xmin": 0)"), {"map.xmin"});
  expect_invalid(with(R"("sigma_dbsm": -23.8)", R"("sigma_dbsm": -23.8, "sigma": 1)"), {"sigma"});
  expect_invalid(with(R"("yaw_deg": 30)", R"("yaw_deg": 30, "yaw": 1)"), {"yaw"});
}

TEST(ScenarioBadInput, UnknownKeysSuggestTheLikelyKey) {
  expect_invalid(with(R"("name": "unit")", R"("name": "unit", "radar": [])"),
                 {R"(radar is not a known key (did you mean "radars"?))"});
  // A key the document leaves out is still a candidate.
  expect_invalid(R"({"start": [5, 5, 10], "goal": [95, 95, 10], "misiles": []})", {R"((did you mean "missiles"?))"});
  expect_invalid(with(R"("h_safe": 4)", R"("H_Safe": 4)"),
                 {R"(vehicle.H_Safe is not a known key (did you mean "h_safe"?))"});
  expect_invalid(with(R"("radius": 3)", R"("radius": 3, "z_mx": 1)"), {R"((did you mean "z_max"?))"});
  // No guess where no known key is close: a key of another format is not "corrected".
  try {
    Scenario::from_json(with(R"("name": "unit")", R"("name": "unit", "colour": "red")"));
    ADD_FAILURE() << "accepted an unknown key";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
}

TEST(ScenarioBadInput, BadPolygons) {
  expect_invalid(with(R"([[45, 25], [50, 25], [48, 30]])", R"([[45, 25], [50, 25]])"), {"no_fly_zones[2]"});
  expect_invalid(with(R"([[45, 25], [50, 25], [48, 30]])", R"([[45, 25], [50, 30], [50, 25], [45, 30]])"),
                 {"no_fly_zones[2]", "self-intersecting", "edge 0", "edge 2"});
}

// A non-convex polygon is read as its convex pieces, named in messages by its JSON index, and
// written back as the one polygon the user wrote.
TEST(ScenarioBadInput, ValidateOnHandBuiltScenarios) {
  Scenario s = flat_world();
  EXPECT_NO_THROW(s.validate());
  s.radars.push_back({Vector3(50, 50, 0), -1});
  try {
    s.validate();
    ADD_FAILURE() << "accepted a negative range";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("radars[0].range"), std::string::npos) << e.what();
  }
  s = flat_world();
  s.start.x() = std::nan("");
  EXPECT_THROW(s.validate(), InvalidInput);
  s = flat_world();
  s.weights[2] = -1;
  EXPECT_THROW(s.validate(), InvalidInput);
}
