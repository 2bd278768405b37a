#include "hhpso/scenario.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

using Json = nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// A view of one JSON value with its path ("radars[3].range"), so that every error names
/// the field. Reading a key marks it used; finish() rejects keys nobody read (typos).
class Node {
 public:
  Node(const Json& value, std::string path) : value_(value), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  const Json& json() const { return value_; }
  bool has(const std::string& key) const { return value_.contains(key); }

  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput((path_.empty() ? std::string("scenario") : path_) + " " + what);
  }

  Node child(const std::string& key) {
    used_.insert(key);
    if (!value_.contains(key)) throw InvalidInput(join(key) + " is required");
    return Node(value_.at(key), join(key));
  }
  Node item(std::size_t i) const { return Node(value_.at(i), path_ + "[" + std::to_string(i) + "]"); }

  void expect_object() const {
    if (!value_.is_object()) fail("must be an object, got " + type_name());
  }
  std::size_t expect_array(std::size_t min_size = 0) const {
    if (!value_.is_array()) fail("must be a list, got " + type_name());
    if (value_.size() < min_size) fail("must hold at least " + std::to_string(min_size) + " items, got " + std::to_string(value_.size()));
    return value_.size();
  }

  double number() const {
    if (!value_.is_number()) fail("must be a number, got " + type_name());
    const double v = value_.get<double>();
    if (!std::isfinite(v)) fail("must be finite, got " + num(v));
    return v;
  }
  double number(const std::string& key, double fallback) {
    return has(key) ? child(key).number() : (used_.insert(key), fallback);
  }
  double positive(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v > 0)) throw InvalidInput(join(key) + " must be > 0, got " + num(v));
    return v;
  }
  std::string text() const {
    if (!value_.is_string()) fail("must be a string, got " + type_name());
    return value_.get<std::string>();
  }
  std::uint64_t unsigned_integer() const {
    if (!value_.is_number_integer() || (value_.is_number_integer() && !value_.is_number_unsigned() && value_.get<long long>() < 0))
      fail("must be a non-negative integer, got " + value_.dump());
    return value_.get<std::uint64_t>();
  }
  /// A list of `min_size`..`max_size` numbers.
  std::vector<double> numbers(std::size_t min_size, std::size_t max_size) const {
    const std::size_t n = expect_array();
    if (n < min_size || n > max_size)
      fail(min_size == max_size ? "must hold " + std::to_string(min_size) + " numbers, got " + std::to_string(n)
                                : "must hold " + std::to_string(min_size) + " to " + std::to_string(max_size) +
                                      " numbers, got " + std::to_string(n));
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(item(i).number());
    return out;
  }
  /// Angle from `key` (radians) or `key_deg` (degrees), not both.
  double angle(const std::string& key, double fallback) {
    const bool rad = has(key), deg = has(key + "_deg");
    if (rad && deg) throw InvalidInput(path_ + " gives both " + key + " and " + key + "_deg");
    if (deg) return child(key + "_deg").number() * kDeg;
    used_.insert(key + "_deg");
    return number(key, fallback);
  }
  void finish() const {
    for (auto it = value_.begin(); it != value_.end(); ++it)
      if (!used_.count(it.key())) throw InvalidInput(join(it.key()) + " is not a known key");
  }

 private:
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string type_name() const { return std::string(value_.type_name()); }

  const Json& value_;
  std::string path_;
  std::set<std::string> used_;
};

Vector3 read_point3(const Node& node) {
  const auto v = node.numbers(3, 3);
  return {v[0], v[1], v[2]};
}

Terrain read_terrain(Node node, const MapBounds& map) {
  node.expect_object();
  const std::string type = node.has("type") ? node.child("type").text() : "flat";
  const double spacing = node.positive("spacing", 1.0);
  Terrain terrain;
  if (type == "flat") {
    terrain = Terrain::flat(map.x_min, map.y_min, map.x_max - map.x_min, map.y_max - map.y_min, spacing);
  } else if (type == "perlin") {
    const std::uint64_t seed = node.has("seed") ? node.child("seed").unsigned_integer() : 0;
    std::vector<PerlinLayer> layers;
    Node list = node.child("layers");
    const std::size_t n = list.expect_array(1);
    for (std::size_t i = 0; i < n; ++i) {
      Node layer = list.item(i);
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
    Node rows = node.child("heights");
    const std::size_t n_rows = rows.expect_array();
    std::size_t n_cols = 0;
    if (n_rows > 0) n_cols = rows.item(0).expect_array();
    if (n_rows < 2 || n_cols < 2)
      rows.fail("must be at least 2x2, got " + std::to_string(n_rows) + "x" + std::to_string(n_cols));
    Eigen::MatrixXd heights(n_rows, n_cols);
    for (std::size_t k = 0; k < n_rows; ++k) {
      Node row = rows.item(k);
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
std::vector<Site> read_sites(Node list, const Terrain& terrain) {
  std::vector<Site> sites;
  const std::size_t n = list.expect_array();
  for (std::size_t i = 0; i < n; ++i) {
    Node node = list.item(i);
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

NoFlyZone read_zone(Node node) {
  node.expect_object();
  const std::string shape = node.child("shape").text();
  const double z_min = node.number("z_min", NoFlyZone::kDefaultZMin);
  const double z_max = node.number("z_max", NoFlyZone::kDefaultZMax);
  if (!(z_max > z_min)) throw InvalidInput(node.path() + ".z_max must be > z_min, got " + num(z_max) + " <= " + num(z_min));
  auto wrap = [&](auto&& make) {
    try {
      return make();
    } catch (const InvalidInput& e) {
      throw InvalidInput(node.path() + ": " + e.what());
    }
  };
  NoFlyZone zone;
  if (shape == "box") {
    const auto c = node.child("center").numbers(2, 2);
    const auto size = node.child("size").numbers(2, 2);
    for (int d = 0; d < 2; ++d)
      if (!(size[d] > 0)) throw InvalidInput(node.path() + ".size[" + std::to_string(d) + "] must be > 0, got " + num(size[d]));
    const double yaw = node.angle("yaw", 0.0);
    zone = wrap([&] { return NoFlyZone::box(c[0], c[1], size[0], size[1], yaw, z_min, z_max); });
  } else if (shape == "cylinder") {
    const auto c = node.child("center").numbers(2, 2);
    const double radius = node.positive("radius", 0.0);
    zone = wrap([&] { return NoFlyZone::cylinder(c[0], c[1], radius, z_min, z_max); });
  } else if (shape == "polygon") {
    Node list = node.child("vertices");
    const std::size_t n = list.expect_array(3);
    Eigen::MatrixX2d v(n, 2);
    for (std::size_t i = 0; i < n; ++i) {
      const auto xy = list.item(i).numbers(2, 2);
      v(i, 0) = xy[0];
      v(i, 1) = xy[1];
    }
    zone = wrap([&] { return NoFlyZone::polygon(v, z_min, z_max); });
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
      j = {{"shape", "box"}, {"center", {z.center().x(), z.center().y()}}, {"size", {z.length(), z.width()}}, {"yaw", z.yaw()}};
      break;
    case NoFlyZone::Shape::Cylinder:
      j = {{"shape", "cylinder"}, {"center", {z.center().x(), z.center().y()}}, {"radius", z.radius()}};
      break;
    case NoFlyZone::Shape::Polygon: {
      Json v = Json::array();
      for (Eigen::Index i = 0; i < z.vertices().rows(); ++i) v.push_back({z.vertices()(i, 0), z.vertices()(i, 1)});
      j = {{"shape", "polygon"}, {"vertices", v}};
      break;
    }
  }
  if (z.z_min() != NoFlyZone::kDefaultZMin) j["z_min"] = z.z_min();
  if (z.z_max() != NoFlyZone::kDefaultZMax) j["z_max"] = z.z_max();
  return j;
}

std::string where(const char* name, const Vector3& p) {
  return std::string(name) + " (" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")";
}

/// Builds the document like nlohmann's own DOM parser but records where parsing failed
/// (syntax errors, NaN/Infinity tokens, numbers that overflow to infinity) instead of throwing.
struct SaxBuilder : nlohmann::detail::json_sax_dom_parser<Json> {
  explicit SaxBuilder(Json& root) : nlohmann::detail::json_sax_dom_parser<Json>(root, false) {}
  template <class Exception>
  bool parse_error(std::size_t pos, const std::string& /*token*/, const Exception& ex) {
    failed = true;
    position = pos;
    // nlohmann's message carries the line and column; drop its "[json.exception...] " prefix.
    message = ex.what();
    const auto cut = message.find("] ");
    if (cut != std::string::npos) message = message.substr(cut + 2);
    return false;
  }
  bool failed = false;
  std::size_t position = 0;
  std::string message;
};

/// The field path ("radars[0].range") of the value being read at byte `end` of `text`, so
/// that a parse error names its field like every other error does.
std::string path_at(const std::string& text, std::size_t end) {
  struct Frame {
    bool object;
    bool expecting_key;
    std::string key;
    std::size_t index;
  };
  std::vector<Frame> stack;
  end = std::min(end, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    const char c = text[i];
    if (c == '"') {
      std::string s;
      for (++i; i < end && text[i] != '"'; ++i) {
        if (text[i] == '\\' && i + 1 < end) ++i;
        s += text[i];
      }
      if (!stack.empty() && stack.back().object && stack.back().expecting_key) stack.back().key = s;
    } else if (c == '{') {
      stack.push_back({true, true, "", 0});
    } else if (c == '[') {
      stack.push_back({false, false, "", 0});
    } else if ((c == '}' || c == ']') && !stack.empty()) {
      stack.pop_back();
    } else if (c == ',' && !stack.empty()) {
      if (stack.back().object) {
        stack.back().expecting_key = true;
        stack.back().key.clear();
      } else {
        ++stack.back().index;
      }
    } else if (c == ':' && !stack.empty()) {
      stack.back().expecting_key = false;
    }
  }
  std::string path;
  for (const Frame& f : stack) {
    if (f.object) {
      if (f.key.empty()) break;
      path += (path.empty() ? "" : ".") + f.key;
    } else {
      path += "[" + std::to_string(f.index) + "]";
    }
  }
  return path;
}

}  // namespace

void Scenario::validate() const {
  const MapBounds& b = bounds;
  for (double v : {b.x_min, b.x_max, b.y_min, b.y_max, b.z_max})
    if (!std::isfinite(v)) throw InvalidInput("map bounds must be finite");
  if (!(b.x_max > b.x_min)) throw InvalidInput("map.x_max must be > map.x_min, got " + num(b.x_max) + " <= " + num(b.x_min));
  if (!(b.y_max > b.y_min)) throw InvalidInput("map.y_max must be > map.y_min, got " + num(b.y_max) + " <= " + num(b.y_min));
  if (!(b.z_max > terrain.max_height()))
    throw InvalidInput("map.z_max must be above the highest terrain (" + num(terrain.max_height()) + "), got " + num(b.z_max));
  auto check_endpoint = [&](const char* name, const Vector3& p) {
    if (!p.allFinite()) throw InvalidInput(std::string(name) + " must be finite");
    if (p.x() < b.x_min || p.x() > b.x_max || p.y() < b.y_min || p.y() > b.y_max)
      throw InvalidInput(where(name, p) + " is outside the map [" + num(b.x_min) + ", " + num(b.x_max) + "] x [" +
                         num(b.y_min) + ", " + num(b.y_max) + "]");
    const double ground = terrain.height(p.x(), p.y());
    if (p.z() < ground)
      throw InvalidInput(where(name, p) + " is below the terrain (height " + num(ground) + " there)");
    if (p.z() > b.z_max) throw InvalidInput(where(name, p) + " is above map.z_max " + num(b.z_max));
    for (std::size_t i = 0; i < no_fly_zones.size(); ++i)
      if (no_fly_zones[i].contains(p))
        throw InvalidInput(where(name, p) + " is inside no_fly_zones[" + std::to_string(i) + "]");
  };
  check_endpoint("start", start);
  check_endpoint("goal", goal);
  if ((start - goal).norm() < 1e-9) throw InvalidInput("start and goal must differ, both are " + where("", start));
  auto check_sites = [&](const char* name, const auto& sites) {
    for (std::size_t i = 0; i < sites.size(); ++i) {
      const std::string field = std::string(name) + "[" + std::to_string(i) + "]";
      if (!sites[i].position.allFinite()) throw InvalidInput(field + ".position must be finite");
      if (!(sites[i].range > 0) || !std::isfinite(sites[i].range))
        throw InvalidInput(field + ".range must be > 0, got " + num(sites[i].range));
    }
  };
  check_sites("radars", radars);
  check_sites("missiles", missiles);
  const VehicleLimits& v = limits;
  if (!(v.h_safe >= 0) || !std::isfinite(v.h_safe)) throw InvalidInput("vehicle.h_safe must be >= 0, got " + num(v.h_safe));
  if (!(v.theta_max > 0 && v.theta_max <= M_PI))
    throw InvalidInput("vehicle.theta_max must be in (0, 180] degrees, got " + num(v.theta_max / kDeg) + " degrees");
  for (double c : v.climb) if (!std::isfinite(c)) throw InvalidInput("vehicle.climb must be finite");
  for (double c : v.glide) if (!std::isfinite(c)) throw InvalidInput("vehicle.glide must be finite");
  const RadarModel& r = radar_model;
  if (!(r.sigma > 0) || !std::isfinite(r.sigma)) throw InvalidInput("radar_model.sigma must be > 0, got " + num(r.sigma));
  if (!(r.zeta1 > 0) || !std::isfinite(r.zeta1)) throw InvalidInput("radar_model.zeta1 must be > 0, got " + num(r.zeta1));
  if (!(r.zeta2 >= 0) || !std::isfinite(r.zeta2)) throw InvalidInput("radar_model.zeta2 must be >= 0, got " + num(r.zeta2));
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(weights[i] >= 0) || !std::isfinite(weights[i]))
      throw InvalidInput("weights[" + std::to_string(i) + "] must be >= 0, got " + num(weights[i]));
}

Scenario Scenario::from_json(const std::string& text) {
  Json doc;
  SaxBuilder sax(doc);
  if (!Json::sax_parse(text, &sax) || sax.failed) {
    const std::string field = path_at(text, sax.position);
    throw InvalidInput("malformed JSON" + (field.empty() ? std::string() : " at " + field) + ": " + sax.message);
  }
  Node root(doc, "");
  root.expect_object();
  Scenario s;
  if (root.has("name")) s.name = root.child("name").text();
  if (root.has("map")) {
    Node map = root.child("map");
    map.expect_object();
    s.bounds.x_min = map.number("x_min", s.bounds.x_min);
    s.bounds.x_max = map.number("x_max", s.bounds.x_max);
    s.bounds.y_min = map.number("y_min", s.bounds.y_min);
    s.bounds.y_max = map.number("y_max", s.bounds.y_max);
    s.bounds.z_max = map.number("z_max", s.bounds.z_max);
    map.finish();
  }
  if (!(s.bounds.x_max > s.bounds.x_min)) throw InvalidInput("map.x_max must be > map.x_min, got " + num(s.bounds.x_max) + " <= " + num(s.bounds.x_min));
  if (!(s.bounds.y_max > s.bounds.y_min)) throw InvalidInput("map.y_max must be > map.y_min, got " + num(s.bounds.y_max) + " <= " + num(s.bounds.y_min));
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
    Node list = root.child("no_fly_zones");
    const std::size_t n = list.expect_array();
    for (std::size_t i = 0; i < n; ++i) s.no_fly_zones.push_back(read_zone(list.item(i)));
  }
  if (root.has("vehicle")) {
    Node v = root.child("vehicle");
    v.expect_object();
    s.limits.h_safe = v.number("h_safe", s.limits.h_safe);
    s.limits.theta_max = v.angle("theta_max", s.limits.theta_max);
    for (const char* key : {"climb", "glide"}) {
      if (!v.has(key)) continue;
      const auto c = v.child(key).numbers(3, 3);
      auto& target = std::string(key) == "climb" ? s.limits.climb : s.limits.glide;
      for (int i = 0; i < 3; ++i) target[i] = c[i];
    }
    v.finish();
  }
  if (root.has("radar_model")) {
    Node r = root.child("radar_model");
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
  root.finish();
  s.validate();
  return s;
}

Scenario Scenario::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("cannot read scenario file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return from_json(buffer.str());
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  }
}

std::string Scenario::to_json(bool frozen, int indent) const {
  Json j;
  j["name"] = name;
  j["map"] = {{"x_min", bounds.x_min}, {"x_max", bounds.x_max}, {"y_min", bounds.y_min},
              {"y_max", bounds.y_max}, {"z_max", bounds.z_max}};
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
    j["terrain"] = {{"type", "grid"}, {"x0", terrain.x0()}, {"y0", terrain.y0()}, {"spacing", terrain.spacing()},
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
  for (const auto& z : no_fly_zones) zones.push_back(zone_json(z));
  j["no_fly_zones"] = zones;
  j["vehicle"] = {{"h_safe", limits.h_safe}, {"theta_max", limits.theta_max},
                  {"climb", limits.climb}, {"glide", limits.glide}};
  j["radar_model"] = {{"sigma", radar_model.sigma}, {"zeta1", radar_model.zeta1}, {"zeta2", radar_model.zeta2}};
  j["weights"] = weights;
  // nlohmann writes doubles with 17 significant digits: they read back bit for bit.
  return j.dump(indent) + "\n";
}

void Scenario::save(const std::string& path, bool frozen) const { write_file_atomically(path, to_json(frozen)); }

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-hhpso";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InvalidInput("cannot write '" + path + "'");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InvalidInput("cannot write '" + path + "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InvalidInput("cannot write '" + path + "'");
  }
}

}  // namespace hhpso
