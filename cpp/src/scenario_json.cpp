// The scenario file format (docs/scenarios.md): Scenario::from_json, load, to_json, save.
// What a scenario must satisfy is Scenario::validate (scenario.cpp).
#include "hhpso/scenario.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hhpso/atomic_file.hpp"
#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "json_document.hpp"
#include "scenario_checks.hpp"

namespace hhpso {
namespace {

using Json = nlohmann::json;

using detail::JsonNode;
using detail::num;
using detail::parse_json_document;
using detail::printable;

Vector3 read_point3(const JsonNode& node) {
  const auto v = node.numbers(3, 3);
  return {v[0], v[1], v[2]};
}

Terrain read_terrain(JsonNode node, const MapBounds& map) {
  node.expect_object();
  const std::string type = node.has("type") ? node.child("type").text() : "flat";
  const double spacing = node.positive("spacing", 1.0);
  Terrain terrain;
  if (type == "flat") {
    terrain = Terrain::flat(map.x_min, map.y_min, map.x_max - map.x_min, map.y_max - map.y_min, spacing);
  } else if (type == "perlin") {
    const std::uint64_t seed = node.has("seed") ? node.child("seed").unsigned_integer() : 0;
    std::vector<PerlinLayer> layers;
    JsonNode list = node.child("layers");
    const std::size_t n = list.expect_array(1);
    if (n > static_cast<std::size_t>(Limits::kMaxPerlinLayers))
      list.fail("must hold at most " + std::to_string(Limits::kMaxPerlinLayers) + " layers, got " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
      JsonNode layer = list.item(i);
      layer.expect_object();
      PerlinLayer l;
      l.frequency = layer.positive("frequency", 0.0);
      l.amplitude = layer.child("amplitude").number();
      if (l.amplitude < 0) throw InvalidInput(layer.path() + ".amplitude must be >= 0, got " + num(l.amplitude));
      layer.finish();
      layers.push_back(l);
    }
    terrain = Terrain::perlin(map.x_min, map.y_min, map.x_max - map.x_min, map.y_max - map.y_min, spacing,
                              std::move(layers), seed);
  } else if (type == "grid") {
    const double x0 = node.number("x0", map.x_min), y0 = node.number("y0", map.y_min);
    JsonNode rows = node.child("heights");
    const std::size_t n_rows = rows.expect_array();
    std::size_t n_cols = 0;
    if (n_rows > 0) n_cols = rows.item(0).expect_array();
    if (n_rows < 2 || n_cols < 2)
      rows.fail("must be at least 2x2, got " + std::to_string(n_rows) + "x" + std::to_string(n_cols));
    if (n_rows > static_cast<std::size_t>(Limits::kMaxGridNodesPerSide) ||
        n_cols > static_cast<std::size_t>(Limits::kMaxGridNodesPerSide))
      rows.fail("must be at most " + std::to_string(Limits::kMaxGridNodesPerSide) + " x " +
                std::to_string(Limits::kMaxGridNodesPerSide) + ", got " + std::to_string(n_rows) + "x" +
                std::to_string(n_cols));
    Eigen::MatrixXd heights(n_rows, n_cols);
    for (std::size_t k = 0; k < n_rows; ++k) {
      JsonNode row = rows.item(k);
      if (row.expect_array() != n_cols)
        row.fail("has " + std::to_string(row.json().size()) + " values but row 0 has " + std::to_string(n_cols) +
                 " (rows must be of equal length)");
      for (std::size_t l = 0; l < n_cols; ++l) heights(k, l) = row.item(l).number();
    }
    terrain = Terrain::grid(x0, y0, spacing, std::move(heights));
  } else {
    throw InvalidInput(node.path() + ".type must be one of flat, perlin, grid, got '" + type + "'");
  }
  node.finish();
  return terrain;
}

template <typename Site>
std::vector<Site> read_sites(JsonNode list, const Terrain& terrain) {
  std::vector<Site> sites;
  const std::size_t n = list.expect_array();
  for (std::size_t i = 0; i < n; ++i) {
    JsonNode node = list.item(i);
    node.expect_object();
    const auto p = node.child("position").numbers(2, 3);
    Site site;
    // A 2-D position is a ground site: it sits on the terrain surface.
    site.position = {p[0], p[1], p.size() == 3 ? p[2] : terrain.height(p[0], p[1])};
    site.range = node.positive("range", 10.0);
    node.finish();
    sites.push_back(site);
  }
  return sites;
}

/// One zone of the JSON list: one NoFlyZone, or a non-convex polygon's convex pieces.
std::vector<NoFlyZone> read_zone(JsonNode node) {
  node.expect_object();
  const std::string shape = node.child("shape").text();
  const double z_min = node.number("z_min", NoFlyZone::kDefaultZMin);
  const double z_max = node.number("z_max", NoFlyZone::kDefaultZMax);
  if (!(z_max > z_min))
    throw InvalidInput(node.path() + ".z_max must be > z_min, got " + num(z_max) + " <= " + num(z_min));
  auto wrap = [&](auto&& make) {
    try {
      return make();
    } catch (const InvalidInput& e) {
      throw InvalidInput(node.path() + ": " + e.what());
    }
  };
  std::vector<NoFlyZone> zone(1);
  if (shape == "box") {
    const auto c = node.child("center").numbers(2, 2);
    const auto size = node.child("size").numbers(2, 2);
    for (int d = 0; d < 2; ++d)
      if (!(size[d] > 0))
        throw InvalidInput(node.path() + ".size[" + std::to_string(d) + "] must be > 0, got " + num(size[d]));
    const double yaw = node.angle("yaw", 0.0);
    zone[0] = wrap([&] { return NoFlyZone::box(c[0], c[1], size[0], size[1], yaw, z_min, z_max); });
  } else if (shape == "cylinder") {
    const auto c = node.child("center").numbers(2, 2);
    const double radius = node.positive("radius", 0.0);
    zone[0] = wrap([&] { return NoFlyZone::cylinder(c[0], c[1], radius, z_min, z_max); });
  } else if (shape == "polygon") {
    JsonNode list = node.child("vertices");
    const std::size_t n = list.expect_array(3);
    Eigen::MatrixX2d v(n, 2);
    for (std::size_t i = 0; i < n; ++i) {
      const auto xy = list.item(i).numbers(2, 2);
      v(i, 0) = xy[0];
      v(i, 1) = xy[1];
    }
    zone = wrap([&] { return NoFlyZone::polygon_pieces(v, z_min, z_max); });
  } else {
    throw InvalidInput(node.path() + ".shape must be one of box, cylinder, polygon, got '" + shape + "'");
  }
  node.finish();
  return zone;
}

Json point_json(const Vector3& p) { return Json::array({p.x(), p.y(), p.z()}); }

Json zone_json(const NoFlyZone& z) {
  Json j;
  switch (z.shape()) {
    case NoFlyZone::Shape::Box:
      j = {{"shape", "box"},
           {"center", {z.center().x(), z.center().y()}},
           {"size", {z.length(), z.width()}},
           {"yaw", z.yaw()}};
      break;
    case NoFlyZone::Shape::Cylinder:
      j = {{"shape", "cylinder"}, {"center", {z.center().x(), z.center().y()}}, {"radius", z.radius()}};
      break;
    case NoFlyZone::Shape::Polygon: {
      Json v = Json::array();
      const Eigen::MatrixX2d& w = z.whole_vertices();  // a piece writes its whole polygon
      for (Eigen::Index i = 0; i < w.rows(); ++i) v.push_back({w(i, 0), w(i, 1)});
      j = {{"shape", "polygon"}, {"vertices", v}};
      break;
    }
  }
  if (z.z_min() != NoFlyZone::kDefaultZMin) j["z_min"] = z.z_min();
  if (z.z_max() != NoFlyZone::kDefaultZMax) j["z_max"] = z.z_max();
  return j;
}

}  // namespace

Scenario Scenario::from_json(const std::string& text) {
  try {
    return parse(text);
  } catch (const InvalidInput& e) {
    throw InvalidInput(printable(e.what()));
  }
}

Scenario Scenario::parse(const std::string& text) {
  const Json doc = parse_json_document(text, "scenario document");
  JsonNode root(doc, "", "scenario");
  root.expect_object();
  Scenario s;
  if (root.has("name")) s.name = root.child("name").text();
  if (root.has("map")) {
    JsonNode map = root.child("map");
    map.expect_object();
    s.bounds.x_min = map.number("x_min", s.bounds.x_min);
    s.bounds.x_max = map.number("x_max", s.bounds.x_max);
    s.bounds.y_min = map.number("y_min", s.bounds.y_min);
    s.bounds.y_max = map.number("y_max", s.bounds.y_max);
    s.bounds.z_max = map.number("z_max", s.bounds.z_max);
    map.finish();
  }
  detail::check_map(s.bounds);  // the terrain is laid over the map: check it first
  s.start = read_point3(root.child("start"));
  s.goal = read_point3(root.child("goal"));
  if (root.has("terrain")) {
    s.terrain = read_terrain(root.child("terrain"), s.bounds);
  } else {
    s.terrain = Terrain::flat(s.bounds.x_min, s.bounds.y_min, s.bounds.x_max - s.bounds.x_min,
                              s.bounds.y_max - s.bounds.y_min, 1.0);
  }
  if (root.has("radars")) s.radars = read_sites<Radar>(root.child("radars"), s.terrain);
  if (root.has("missiles")) s.missiles = read_sites<Missile>(root.child("missiles"), s.terrain);
  if (root.has("no_fly_zones")) {
    JsonNode list = root.child("no_fly_zones");
    const std::size_t n = list.expect_array();
    for (std::size_t i = 0; i < n; ++i)
      for (NoFlyZone& z : read_zone(list.item(i))) s.no_fly_zones.push_back(std::move(z));
  }
  if (root.has("vehicle")) {
    JsonNode v = root.child("vehicle");
    v.expect_object();
    s.limits.h_safe = v.number("h_safe", s.limits.h_safe);
    s.limits.theta_max = v.angle("theta_max", s.limits.theta_max);
    s.limits.collision_radius = v.number("collision_radius", s.limits.collision_radius);
    for (const char* key : {"climb", "glide"}) {
      if (!v.has(key)) continue;
      const auto c = v.child(key).numbers(3, 3);
      auto& target = std::string(key) == "climb" ? s.limits.climb : s.limits.glide;
      for (int i = 0; i < 3; ++i) target[i] = c[i];
    }
    v.finish();
  }
  if (root.has("radar_model")) {
    JsonNode r = root.child("radar_model");
    r.expect_object();
    if (r.has("sigma") && r.has("sigma_dbsm")) r.fail("gives both sigma and sigma_dbsm");
    if (r.has("sigma_dbsm")) s.radar_model.sigma = std::pow(10.0, r.child("sigma_dbsm").number() / 10.0);
    s.radar_model.sigma = r.number("sigma", s.radar_model.sigma);
    s.radar_model.zeta1 = r.number("zeta1", s.radar_model.zeta1);
    s.radar_model.zeta2 = r.number("zeta2", s.radar_model.zeta2);
    r.finish();
  }
  if (root.has("weights")) {
    const auto w = root.child("weights").numbers(5, 5);
    for (int i = 0; i < 5; ++i) s.weights[i] = w[i];
  }
  // The geographic frame of an imported world (docs/real-worlds.md): kept as it is, for
  // pyhhpso.geo, which writes and reads its fields.
  if (root.has("geo")) {
    JsonNode geo = root.child("geo");
    geo.expect_object();
    s.geo = geo.json().dump();
  }
  root.finish();
  s.validate();
  return s;
}

Scenario Scenario::load(const std::string& path) {
  const std::string text = detail::read_document_file(path, "scenario file");
  try {
    return from_json(text);
  } catch (const InvalidInput& e) {
    throw InvalidInput(printable(path) + ": " + e.what());
  }
}

std::string Scenario::to_json(bool frozen, int indent) const {
  Json j;
  j["name"] = name;
  j["map"] = {{"x_min", bounds.x_min},
              {"x_max", bounds.x_max},
              {"y_min", bounds.y_min},
              {"y_max", bounds.y_max},
              {"z_max", bounds.z_max}};
  j["start"] = point_json(start);
  j["goal"] = point_json(goal);
  // A flat or Perlin spec is written only when reading it back (over the map, as from_json
  // builds it) gives the same grid: same origin and node counts. Otherwise the grid is written.
  auto nodes = [&](double extent) {
    return static_cast<Eigen::Index>(std::ceil(extent / terrain.spacing() - 1e-9)) + 1;
  };
  const bool covers_map = terrain.x0() == bounds.x_min && terrain.y0() == bounds.y_min &&
                          terrain.cols() == nodes(bounds.x_max - bounds.x_min) &&
                          terrain.rows() == nodes(bounds.y_max - bounds.y_min);
  if (!frozen && covers_map && terrain.source() == Terrain::Source::Flat) {
    j["terrain"] = {{"type", "flat"}, {"spacing", terrain.spacing()}};
  } else if (!frozen && covers_map && terrain.source() == Terrain::Source::Perlin) {
    Json layers = Json::array();
    for (const auto& l : terrain.layers()) layers.push_back({{"frequency", l.frequency}, {"amplitude", l.amplitude}});
    j["terrain"] = {{"type", "perlin"}, {"spacing", terrain.spacing()}, {"seed", terrain.seed()}, {"layers", layers}};
  } else {
    Json rows = Json::array();
    for (Eigen::Index k = 0; k < terrain.rows(); ++k) {
      Json row = Json::array();
      for (Eigen::Index l = 0; l < terrain.cols(); ++l) row.push_back(terrain.grid()(k, l));
      rows.push_back(std::move(row));
    }
    j["terrain"] = {{"type", "grid"},
                    {"x0", terrain.x0()},
                    {"y0", terrain.y0()},
                    {"spacing", terrain.spacing()},
                    {"heights", rows}};
  }
  auto sites = [](const auto& list) {
    Json out = Json::array();
    for (const auto& s : list) out.push_back({{"position", point_json(s.position)}, {"range", s.range}});
    return out;
  };
  j["radars"] = sites(radars);
  j["missiles"] = sites(missiles);
  Json zones = Json::array();
  for (std::size_t i = 0; i < no_fly_zones.size(); ++i)
    if (i == 0 || !no_fly_zones[i].same_whole(no_fly_zones[i - 1])) zones.push_back(zone_json(no_fly_zones[i]));
  j["no_fly_zones"] = zones;
  j["vehicle"] = {
      {"h_safe", limits.h_safe}, {"theta_max", limits.theta_max}, {"climb", limits.climb}, {"glide", limits.glide}};
  // Written only when set: a point vehicle's files stay as they were.
  if (limits.collision_radius != 0.0) j["vehicle"]["collision_radius"] = limits.collision_radius;
  j["radar_model"] = {{"sigma", radar_model.sigma}, {"zeta1", radar_model.zeta1}, {"zeta2", radar_model.zeta2}};
  j["weights"] = weights;
  if (!geo.empty()) j["geo"] = Json::parse(geo);
  // nlohmann writes doubles with 17 significant digits: they read back bit for bit.
  return j.dump(indent) + "\n";
}

void Scenario::save(const std::string& path, bool frozen) const { write_file_atomically(path, to_json(frozen)); }

}  // namespace hhpso
