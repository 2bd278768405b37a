// Scenario JSON: round trip, frozen export, files; every bad-input case is in
// test_scenario_bad_input.cpp.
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

namespace {

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.bounds.x_min, b.bounds.x_min);
  EXPECT_EQ(a.bounds.x_max, b.bounds.x_max);
  EXPECT_EQ(a.bounds.y_min, b.bounds.y_min);
  EXPECT_EQ(a.bounds.y_max, b.bounds.y_max);
  EXPECT_EQ(a.bounds.z_max, b.bounds.z_max);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.terrain.source(), b.terrain.source());
  EXPECT_EQ(a.terrain.x0(), b.terrain.x0());
  EXPECT_EQ(a.terrain.y0(), b.terrain.y0());
  EXPECT_EQ(a.terrain.spacing(), b.terrain.spacing());
  EXPECT_TRUE(a.terrain.grid() == b.terrain.grid());
  EXPECT_EQ(a.terrain.seed(), b.terrain.seed());
  ASSERT_EQ(a.terrain.layers().size(), b.terrain.layers().size());
  for (std::size_t i = 0; i < a.terrain.layers().size(); ++i) {
    EXPECT_EQ(a.terrain.layers()[i].frequency, b.terrain.layers()[i].frequency);
    EXPECT_EQ(a.terrain.layers()[i].amplitude, b.terrain.layers()[i].amplitude);
  }
  ASSERT_EQ(a.radars.size(), b.radars.size());
  for (std::size_t i = 0; i < a.radars.size(); ++i) {
    EXPECT_EQ(a.radars[i].position, b.radars[i].position);
    EXPECT_EQ(a.radars[i].range, b.radars[i].range);
  }
  ASSERT_EQ(a.missiles.size(), b.missiles.size());
  for (std::size_t i = 0; i < a.missiles.size(); ++i) {
    EXPECT_EQ(a.missiles[i].position, b.missiles[i].position);
    EXPECT_EQ(a.missiles[i].range, b.missiles[i].range);
  }
  ASSERT_EQ(a.no_fly_zones.size(), b.no_fly_zones.size());
  for (std::size_t i = 0; i < a.no_fly_zones.size(); ++i) {
    const NoFlyZone &p = a.no_fly_zones[i], &q = b.no_fly_zones[i];
    EXPECT_EQ(p.shape(), q.shape());
    EXPECT_EQ(p.center(), q.center());
    EXPECT_EQ(p.length(), q.length());
    EXPECT_EQ(p.width(), q.width());
    EXPECT_EQ(p.yaw(), q.yaw());
    EXPECT_EQ(p.radius(), q.radius());
    EXPECT_EQ(p.z_min(), q.z_min());
    EXPECT_EQ(p.z_max(), q.z_max());
    EXPECT_TRUE(p.vertices() == q.vertices());
  }
  EXPECT_EQ(a.limits.h_safe, b.limits.h_safe);
  EXPECT_EQ(a.limits.theta_max, b.limits.theta_max);
  EXPECT_EQ(a.limits.climb, b.limits.climb);
  EXPECT_EQ(a.limits.glide, b.limits.glide);
  EXPECT_EQ(a.radar_model.sigma, b.radar_model.sigma);
  EXPECT_EQ(a.radar_model.zeta1, b.radar_model.zeta1);
  EXPECT_EQ(a.radar_model.zeta2, b.radar_model.zeta2);
  EXPECT_EQ(a.weights, b.weights);
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("hhpso-test-" + std::to_string(std::random_device{}()) + "-" +
                                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Scenario, ParsesEveryKey) {
  const Scenario s = Scenario::from_json(kValid);
  EXPECT_EQ(s.name, "unit");
  EXPECT_EQ(s.bounds.x_max, 60.0);
  EXPECT_EQ(s.bounds.y_max, 40.0);
  EXPECT_EQ(s.bounds.z_max, 80.0);
  EXPECT_EQ(s.start, Vector3(5, 5, 10));
  EXPECT_EQ(s.goal, Vector3(55, 35, 12));
  EXPECT_EQ(s.terrain.source(), Terrain::Source::Flat);
  EXPECT_EQ(s.terrain.spacing(), 2.0);
  EXPECT_DOUBLE_EQ(s.terrain.width(), 60.0);
  EXPECT_DOUBLE_EQ(s.terrain.depth(), 40.0);
  ASSERT_EQ(s.radars.size(), 1u);
  EXPECT_EQ(s.radars[0].position, Vector3(30, 20, 0));  // a 2-D position sits on the terrain
  EXPECT_EQ(s.radars[0].range, 10.0);
  ASSERT_EQ(s.missiles.size(), 1u);
  EXPECT_EQ(s.missiles[0].position, Vector3(20, 30, 1.5));
  EXPECT_EQ(s.missiles[0].range, 8.0);
  ASSERT_EQ(s.no_fly_zones.size(), 3u);
  EXPECT_EQ(s.no_fly_zones[0].shape(), NoFlyZone::Shape::Box);
  EXPECT_NEAR(s.no_fly_zones[0].yaw(), deg(30), 1e-15);
  EXPECT_EQ(s.no_fly_zones[0].length(), 6.0);
  EXPECT_EQ(s.no_fly_zones[0].width(), 3.0);
  EXPECT_EQ(s.no_fly_zones[1].shape(), NoFlyZone::Shape::Cylinder);
  EXPECT_EQ(s.no_fly_zones[1].z_max(), 20.0);
  EXPECT_EQ(s.no_fly_zones[1].z_min(), 0.0);
  EXPECT_EQ(s.no_fly_zones[2].shape(), NoFlyZone::Shape::Polygon);
  EXPECT_EQ(s.no_fly_zones[2].z_min(), NoFlyZone::kDefaultZMin);
  EXPECT_EQ(s.limits.h_safe, 4.0);
  EXPECT_NEAR(s.limits.theta_max, deg(60), 1e-15);
  EXPECT_EQ(s.limits.climb[2], 0.5);
  EXPECT_EQ(s.limits.glide[2], -0.4);
  EXPECT_NEAR(s.radar_model.sigma, std::pow(10.0, -2.38), 1e-15);
}

TEST(Scenario, DefaultsForOmittedKeys) {
  const Scenario s = Scenario::from_json(R"({"start": [5, 5, 10], "goal": [95, 95, 10]})");
  const Scenario d;
  EXPECT_EQ(s.name, "custom");
  EXPECT_EQ(s.bounds.x_min, 0.0);
  EXPECT_EQ(s.bounds.x_max, 100.0);
  EXPECT_EQ(s.bounds.z_max, 100.0);
  EXPECT_EQ(s.terrain.source(), Terrain::Source::Flat);
  EXPECT_DOUBLE_EQ(s.terrain.width(), 100.0);
  EXPECT_TRUE(s.radars.empty());
  EXPECT_TRUE(s.no_fly_zones.empty());
  EXPECT_EQ(s.limits.h_safe, 5.0);
  EXPECT_NEAR(s.limits.theta_max, deg(45), 1e-15);
  EXPECT_EQ(s.limits.climb, d.limits.climb);
  EXPECT_EQ(s.limits.glide, d.limits.glide);
  EXPECT_EQ(s.radar_model.sigma, d.radar_model.sigma);
  EXPECT_EQ(s.radar_model.zeta2, 3.75e-6);
  EXPECT_EQ(s.weights, (std::array<double, 5>{0.2, 0.1, 0.3, 0.3, 0.1}));
  // Radians without _deg; sigma in m².
  const Scenario r = Scenario::from_json(
      R"({"start": [5, 5, 10], "goal": [95, 95, 10], "vehicle": {"theta_max": 0.5},
          "radar_model": {"sigma": 0.01},
          "no_fly_zones": [{"shape": "box", "center": [50, 50], "size": [4, 2], "yaw": 0.25}]})");
  EXPECT_EQ(r.limits.theta_max, 0.5);
  EXPECT_EQ(r.radar_model.sigma, 0.01);
  EXPECT_EQ(r.no_fly_zones[0].yaw(), 0.25);
}

TEST(Scenario, JsonRoundTrip) {
  for (const Scenario& s : {Scenario::from_json(kValid), generate_scenario(paper_scenario_options(2)),
                            generate_scenario(paper_scenario_options(4))}) {
    const std::string text = s.to_json();
    const Scenario back = Scenario::from_json(text);
    expect_same(s, back);
    // A second trip writes the same text.
    EXPECT_EQ(back.to_json(), text);
  }
}

TEST(Scenario, GridTerrainRoundTrip) {
  Scenario s = flat_world();
  Eigen::MatrixXd h(3, 4);
  h << 0, 1, 2, 3, 0.5, 1.5, 2.5, 3.5, 0.25, 0.125, 1e-7, 4.0 / 3.0;
  s.terrain = Terrain::grid(-10, -20, 50, h);  // covers the map with coarse cells
  const Scenario back = Scenario::from_json(s.to_json());
  expect_same(s, back);
}

TEST(Scenario, TerrainNotCoveringTheMapRoundTrips) {
  // Terrains built in C++ over other extents than the map must read back with the same
  // heights (a Perlin terrain is shifted by its own lowest node, so its extent matters).
  for (const Terrain& t : {Terrain::perlin(0, 0, 50, 60, 1.0, {{0.05, 10.0}}, 4),
                           Terrain::perlin(0, 0, 100, 100, 2.0, {{0.05, 10.0}}, 4), Terrain::flat(0, 0, 40, 40, 1.0)}) {
    Scenario s = flat_world();
    s.terrain = t;
    s.start.z() = t.height(5, 5) + 10;
    s.goal.z() = t.height(95, 95) + 10;
    const Scenario back = Scenario::from_json(s.to_json());
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(0, 100);
    for (int i = 0; i < 2000; ++i) {
      const double x = u(rng), y = u(rng);
      ASSERT_EQ(back.terrain.height(x, y), s.terrain.height(x, y)) << x << ", " << y;
    }
  }
}

TEST(Scenario, FrozenExportGivesIdenticalHeights) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  ASSERT_EQ(s.terrain.source(), Terrain::Source::Perlin);
  const Scenario frozen = Scenario::from_json(s.to_json(true));
  EXPECT_EQ(frozen.terrain.source(), Terrain::Source::Grid);
  EXPECT_TRUE(frozen.terrain.grid() == s.terrain.grid());
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-5, 105);
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng), y = u(rng);
    ASSERT_EQ(frozen.terrain.height(x, y), s.terrain.height(x, y)) << x << ", " << y;
  }
  // Everything else is unchanged, and a frozen file re-exports the same.
  EXPECT_EQ(frozen.radars.size(), s.radars.size());
  EXPECT_EQ(frozen.radars[3].position, s.radars[3].position);
  EXPECT_EQ(frozen.to_json(true), s.to_json(true));
  EXPECT_EQ(frozen.to_json(false), s.to_json(true));
}

TEST(Scenario, SaveAndLoadFiles) {
  const fs::path dir = temp_dir();
  const Scenario s = Scenario::from_json(kValid);
  const std::string path = (dir / "s.json").string();
  s.save(path);
  expect_same(s, Scenario::load(path));
  s.save(path, true);  // overwrite whole
  const Scenario f = Scenario::load(path);
  EXPECT_EQ(f.terrain.source(), Terrain::Source::Grid);
  // No temporary file is left beside it.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
  // Errors name the file.
  try {
    Scenario::load((dir / "missing.json").string());
    ADD_FAILURE() << "loaded a missing file";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "bad.json") << R"({"start": [5, 5, 10]})";
  try {
    Scenario::load((dir / "bad.json").string());
    ADD_FAILURE() << "loaded a file without goal";
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
    EXPECT_NE(what.find("goal"), std::string::npos) << what;
  }
  // An unwritable place throws and leaves nothing behind.
  EXPECT_THROW(s.save((dir / "no" / "such" / "dir.json").string()), InvalidInput);
  EXPECT_THROW(write_file_atomically((dir / "nodir" / "x.txt").string(), "text"), InvalidInput);
  fs::remove_all(dir);
}

TEST(Scenario, WriteFileAtomicallyReplacesWhole) {
  const fs::path dir = temp_dir();
  const std::string path = (dir / "out.txt").string();
  write_file_atomically(path, std::string(10000, 'a'));
  write_file_atomically(path, "short");
  std::ifstream in(path);
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(content, "short");
  fs::remove_all(dir);
}

// ---- Bad input: each case throws InvalidInput naming the field.

TEST(Scenario, NonConvexPolygonRoundTrip) {
  const std::string doc =
      with(R"({"shape": "polygon", "vertices": [[45, 25], [50, 25], [48, 30]]})",
           R"({"shape": "polygon", "vertices": [[40, 20], [56, 20], [56, 24], [44, 24], [44, 34], [40, 34]]},
                                  {"shape": "cylinder", "center": [52, 32], "radius": 1})");
  const Scenario s = Scenario::from_json(doc);
  ASSERT_EQ(s.no_fly_zones.size(), 5u);  // box, cylinder, two pieces of the L, cylinder
  EXPECT_EQ(zone_sources(s.no_fly_zones), (std::vector<int>{0, 1, 2, 2, 3}));
  EXPECT_TRUE(s.no_fly_zones[2].is_piece());
  auto in_l = [&](double x, double y) {
    return s.no_fly_zones[2].contains(Vector3(x, y, 5)) || s.no_fly_zones[3].contains(Vector3(x, y, 5));
  };
  EXPECT_TRUE(in_l(42, 30));
  EXPECT_TRUE(in_l(54, 22));
  EXPECT_FALSE(in_l(50, 30));  // the notch of the L
  const std::string out = s.to_json();
  const Scenario back = Scenario::from_json(out);
  EXPECT_EQ(back.to_json(), out);
  EXPECT_EQ(zone_sources(back.no_fly_zones), zone_sources(s.no_fly_zones));
  EXPECT_NE(out.find("56"), std::string::npos);
  // The goal inside the L's second piece is named by the L's index.
  std::string inside = doc;
  inside.replace(inside.find(R"("goal": [55, 35, 12])"), 20, R"("goal": [42, 30, 12])");
  expect_invalid(inside, {"goal", "no_fly_zones[2]"});
}

TEST(Scenario, GeoBlockIsKept) {
  const std::string doc =
      with(R"("name": "unit")", R"("name": "unit", "geo": {"crs": "EPSG:32632", "origin": [1, 2]})");
  const Scenario s = Scenario::from_json(doc);
  EXPECT_NE(s.geo.find("EPSG:32632"), std::string::npos);
  const Scenario back = Scenario::from_json(s.to_json());
  EXPECT_EQ(back.geo, s.geo);
  EXPECT_EQ(Scenario::from_json(kValid).to_json().find("\"geo\""), std::string::npos);
  expect_invalid(with(R"("name": "unit")", R"("name": "unit", "geo": [1])"), {"geo", "object"});
  Scenario bad = s;
  bad.geo = "{not json";
  EXPECT_THROW(bad.validate(), InvalidInput);
}
