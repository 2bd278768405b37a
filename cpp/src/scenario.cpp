#include "hhpso/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "scenario_checks.hpp"

namespace hhpso {
namespace {

constexpr double kDeg = M_PI / 180.0;

using detail::num;

std::string where(const char* name, const Vector3& p) {
  return std::string(name) + " (" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")";
}

}  // namespace

namespace detail {

void check_map(const MapBounds& b) {
  const std::pair<const char*, double> map_fields[] = {
      {"x_min", b.x_min}, {"x_max", b.x_max}, {"y_min", b.y_min}, {"y_max", b.y_max}, {"z_max", b.z_max}};
  for (const auto& [key, v] : map_fields)
    if (!std::isfinite(v) || std::abs(v) > Limits::kMaxMapCoordinate)
      throw InvalidInput(std::string("map.") + key + " must be finite and within +-" + num(Limits::kMaxMapCoordinate) +
                         " m, got " + num(v));
  if (!(b.x_max - b.x_min >= Limits::kMinMapExtent))
    throw InvalidInput("map.x_max must be > map.x_min (by at least " + num(Limits::kMinMapExtent) + " m), got " +
                       num(b.x_max) + " <= " + num(b.x_min));
  if (!(b.y_max - b.y_min >= Limits::kMinMapExtent))
    throw InvalidInput("map.y_max must be > map.y_min (by at least " + num(Limits::kMinMapExtent) + " m), got " +
                       num(b.y_max) + " <= " + num(b.y_min));
}

}  // namespace detail

WorldBox MapBounds::world() const {
  const double extent = std::max({x_max - x_min, y_max - y_min, std::abs(z_max), Limits::kMinMapExtent});
  const double m = Limits::kWorldMargin * extent;
  return WorldBox{x_min - m, x_max + m, y_min - m, y_max + m, std::min(0.0, z_max) - m, z_max + m};
}

std::string WorldBox::describe() const {
  return "[" + num(x_min) + ", " + num(x_max) + "] x [" + num(y_min) + ", " + num(y_max) + "] x [" + num(z_min) + ", " +
         num(z_max) + "]";
}

double WorldBox::extent() const { return std::max({x_max - x_min, y_max - y_min, z_max - z_min}); }

void Scenario::validate() const {
  const MapBounds& b = bounds;
  detail::check_map(b);
  const WorldBox world = b.world();
  // The terrain's grid lies in the world box (its heights too).
  const double tx1 = terrain.x0() + terrain.width(), ty1 = terrain.y0() + terrain.depth();
  if (!world.contains_xy(terrain.x0(), terrain.y0()) || !world.contains_xy(tx1, ty1))
    throw InvalidInput("terrain grid [" + num(terrain.x0()) + ", " + num(tx1) + "] x [" + num(terrain.y0()) + ", " +
                       num(ty1) + "] reaches outside the world box " + world.describe() + " (the map grown by " +
                       num(Limits::kWorldMargin) + " map extents)");
  if (terrain.min_height() < world.z_min || terrain.max_height() > world.z_max)
    throw InvalidInput("terrain heights " + num(terrain.min_height()) + ".." + num(terrain.max_height()) +
                       " reach outside the world box z range [" + num(world.z_min) + ", " + num(world.z_max) + "]");
  if (!(b.z_max > terrain.max_height()))
    throw InvalidInput("map.z_max must be above the highest terrain (" + num(terrain.max_height()) + "), got " +
                       num(b.z_max));
  const std::vector<int> sources = zone_sources(no_fly_zones);
  auto check_endpoint = [&](const char* name, const Vector3& p) {
    if (!p.allFinite()) throw InvalidInput(std::string(name) + " must be finite");
    if (p.x() < b.x_min || p.x() > b.x_max || p.y() < b.y_min || p.y() > b.y_max)
      throw InvalidInput(where(name, p) + " is outside the map [" + num(b.x_min) + ", " + num(b.x_max) + "] x [" +
                         num(b.y_min) + ", " + num(b.y_max) + "]");
    const double ground = terrain.height(p.x(), p.y());
    if (p.z() < ground) throw InvalidInput(where(name, p) + " is below the terrain (height " + num(ground) + " there)");
    if (p.z() > b.z_max) throw InvalidInput(where(name, p) + " is above map.z_max " + num(b.z_max));
    for (std::size_t i = 0; i < no_fly_zones.size(); ++i)
      if (no_fly_zones[i].contains(p))
        throw InvalidInput(where(name, p) + " is inside no_fly_zones[" + std::to_string(sources[i]) + "]");
  };
  // Zones before the end points, which are checked against them. The limit counts convex
  // pieces (what the checks work on); messages name the zone as the JSON has it (sources).
  if (no_fly_zones.size() > static_cast<std::size_t>(Limits::kMaxNoFlyZones))
    throw InvalidInput("no_fly_zones holds " + std::to_string(no_fly_zones.size()) +
                       " zones (non-convex polygons count their convex pieces), more than the limit " +
                       std::to_string(Limits::kMaxNoFlyZones));
  for (std::size_t i = 0; i < no_fly_zones.size(); ++i) {
    const NoFlyZone& z = no_fly_zones[i];
    const std::string field = "no_fly_zones[" + std::to_string(sources[i]) + "]";
    if (!world.contains_xy(z.lower().x(), z.lower().y()) || !world.contains_xy(z.upper().x(), z.upper().y()))
      throw InvalidInput(field + " footprint [" + num(z.lower().x()) + ", " + num(z.upper().x()) + "] x [" +
                         num(z.lower().y()) + ", " + num(z.upper().y()) + "] reaches outside the world box " +
                         world.describe());
    // A z range beyond the world box is fine (it is clipped there), but it must meet it.
    if (z.z_min() > world.z_max || z.z_max() < world.z_min)
      throw InvalidInput(field + " z range [" + num(z.z_min()) + ", " + num(z.z_max()) +
                         "] lies outside the world box z range [" + num(world.z_min) + ", " + num(world.z_max) + "]");
  }
  check_endpoint("start", start);
  check_endpoint("goal", goal);
  if ((start - goal).norm() < 1e-9) throw InvalidInput("start and goal must differ, both are " + where("", start));
  auto check_sites = [&](const char* name, const auto& sites, int limit) {
    if (sites.size() > static_cast<std::size_t>(limit))
      throw InvalidInput(std::string(name) + " holds " + std::to_string(sites.size()) + " sites, more than the limit " +
                         std::to_string(limit));
    for (std::size_t i = 0; i < sites.size(); ++i) {
      const std::string field = std::string(name) + "[" + std::to_string(i) + "]";
      const Vector3& p = sites[i].position;
      if (!p.allFinite()) throw InvalidInput(field + ".position must be finite");
      if (!world.contains(p.x(), p.y(), p.z()))
        throw InvalidInput(field + ".position (" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) +
                           ") is outside the world box " + world.describe());
      if (!(sites[i].range > 0) || !std::isfinite(sites[i].range))
        throw InvalidInput(field + ".range must be > 0, got " + num(sites[i].range));
      if (sites[i].range > world.extent())
        throw InvalidInput(field + ".range must be at most the world box size " + num(world.extent()) + " m, got " +
                           num(sites[i].range));
    }
  };
  if (!geo.empty()) {
    const nlohmann::json g = nlohmann::json::parse(geo, nullptr, false);
    if (!g.is_object())
      throw InvalidInput("geo must be a JSON object (docs/real-worlds.md), got '" + geo.substr(0, 40) + "'");
  }
  check_sites("radars", radars, Limits::kMaxRadars);
  check_sites("missiles", missiles, Limits::kMaxMissiles);
  const VehicleLimits& v = limits;
  if (!(v.h_safe >= 0) || !(v.h_safe <= world.extent()))
    throw InvalidInput("vehicle.h_safe must be in [0, " + num(world.extent()) + "] m, got " + num(v.h_safe));
  if (!(v.collision_radius >= 0) || !(v.collision_radius <= world.extent()))
    throw InvalidInput("vehicle.collision_radius must be in [0, " + num(world.extent()) + "] m, got " +
                       num(v.collision_radius));
  if (!(v.theta_max > 0 && v.theta_max <= M_PI))
    throw InvalidInput("vehicle.theta_max must be in (0, 180] degrees, got " + num(v.theta_max / kDeg) + " degrees");
  for (const char* key : {"climb", "glide"}) {
    const auto& c = std::string(key) == "climb" ? v.climb : v.glide;
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(c[i]) <= Limits::kMaxSlopeCoefficient))
        throw InvalidInput(std::string("vehicle.") + key + "[" + std::to_string(i) + "] must be finite and within +-" +
                           num(Limits::kMaxSlopeCoefficient) + ", got " + num(c[i]));
  }
  const RadarModel& r = radar_model;
  if (!(r.sigma >= Limits::kMinSigma && r.sigma <= Limits::kMaxSigma))
    throw InvalidInput("radar_model.sigma must be in [" + num(Limits::kMinSigma) + ", " + num(Limits::kMaxSigma) +
                       "] m^2, got " + num(r.sigma));
  if (!(r.zeta1 > 0 && r.zeta1 <= Limits::kMaxZeta1))
    throw InvalidInput("radar_model.zeta1 must be in (0, " + num(Limits::kMaxZeta1) + "], got " + num(r.zeta1));
  if (!(r.zeta2 >= 0 && r.zeta2 <= Limits::kMaxZeta2))
    throw InvalidInput("radar_model.zeta2 must be in [0, " + num(Limits::kMaxZeta2) + "], got " + num(r.zeta2));
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(weights[i] >= 0 && weights[i] <= Limits::kMaxWeight))
      throw InvalidInput("weights[" + std::to_string(i) + "] must be in [0, " + num(Limits::kMaxWeight) + "], got " +
                         num(weights[i]));
}

}  // namespace hhpso
