#include "hhpso/scenario_generator.hpp"

#include <cmath>
#include <random>
#include <string>

#include "hhpso/error.hpp"
#include "hhpso/random.hpp"  // uniform(): the same draws on every standard library

namespace hhpso {
namespace {

constexpr double kMapSize = 100.0;
constexpr double kBandStart = 0.15, kBandEnd = 0.85, kBandHalfWidth = 15.0;
constexpr double kKeepOut = 10.0;  // nothing within this of start or goal
constexpr double kMinZoneArea = 10.0, kMaxZoneArea = 30.0, kMaxAspect = 2.0;

/// Hills of a few tens of metres whose slopes stay mostly within the climb limit.
std::vector<PerlinLayer> rugged_layers() { return {{0.01, 25.0}, {0.03, 6.0}, {0.07, 1.5}}; }

}  // namespace

GeneratorOptions paper_scenario_options(int k) {
  static const int counts[] = {1, 4, 10, 20};
  if (k < 1 || k > 4) throw InvalidInput("paper scenario must be 1..4, got " + std::to_string(k));
  GeneratorOptions o;
  o.radars = o.missiles = o.no_fly_zones = counts[k - 1];
  o.rugged = k == 4;
  o.seed = 2024 + static_cast<std::uint64_t>(k);
  o.name = "scenario" + std::to_string(k);
  return o;
}

Scenario generate_scenario(const GeneratorOptions& o) {
  if (o.radars < 0) throw InvalidInput("radars must be >= 0, got " + std::to_string(o.radars));
  if (o.missiles < 0) throw InvalidInput("missiles must be >= 0, got " + std::to_string(o.missiles));
  if (o.no_fly_zones < 0) throw InvalidInput("no_fly_zones must be >= 0, got " + std::to_string(o.no_fly_zones));
  if (o.radars > 1000 || o.missiles > 1000 || o.no_fly_zones > 1000)
    throw InvalidInput("at most 1000 radars, missiles and no-fly zones each");
  if (!(o.threat_range > 0) || !std::isfinite(o.threat_range))
    throw InvalidInput("threat_range must be > 0, got " + std::to_string(o.threat_range));
  if (!(o.start_goal_clearance >= 0) || !std::isfinite(o.start_goal_clearance))
    throw InvalidInput("start_goal_clearance must be >= 0, got " + std::to_string(o.start_goal_clearance));

  std::mt19937_64 rng(o.seed);
  Scenario s;
  s.name = o.name;
  s.bounds = MapBounds{0.0, kMapSize, 0.0, kMapSize, 100.0};
  s.terrain = o.rugged ? Terrain::perlin(0, 0, kMapSize, kMapSize, 1.0, rugged_layers(), rng())
                       : Terrain::flat(0, 0, kMapSize, kMapSize, 1.0);
  const Eigen::Vector2d start(5, 5), goal(95, 95);
  s.start = {start.x(), start.y(), s.terrain.height(start.x(), start.y()) + o.start_goal_clearance};
  s.goal = {goal.x(), goal.y(), s.terrain.height(goal.x(), goal.y()) + o.start_goal_clearance};
  s.bounds.z_max = std::max(100.0, s.terrain.max_height() + 50.0);

  const Eigen::Vector2d along = (goal - start).normalized(), across(-along.y(), along.x());
  const double length = (goal - start).norm();
  // A point in the band around the start–goal line, `clearance` clear of start and goal.
  auto band_point = [&](double clearance) {
    for (;;) {
      const Eigen::Vector2d p = start + uniform(rng, kBandStart, kBandEnd) * length * along +
                                uniform(rng, -kBandHalfWidth, kBandHalfWidth) * across;
      if ((p - start).norm() >= clearance && (p - goal).norm() >= clearance) return p;
    }
  };
  for (int i = 0; i < o.radars; ++i) {
    const Eigen::Vector2d p = band_point(kKeepOut);
    s.radars.push_back({Vector3(p.x(), p.y(), s.terrain.height(p.x(), p.y())), o.threat_range});
  }
  for (int i = 0; i < o.missiles; ++i) {
    const Eigen::Vector2d p = band_point(kKeepOut);
    s.missiles.push_back({Vector3(p.x(), p.y(), s.terrain.height(p.x(), p.y())), o.threat_range});
  }
  for (int i = 0; i < o.no_fly_zones; ++i) {
    const double area = uniform(rng, kMinZoneArea, kMaxZoneArea);
    const double aspect = uniform(rng, 1.0, kMaxAspect);
    const double len = std::sqrt(area * aspect), wid = std::sqrt(area / aspect);
    const double yaw = uniform(rng, 0.0, M_PI);
    // The whole footprint stays kKeepOut away: the centre keeps out by that plus its reach.
    const Eigen::Vector2d c = band_point(kKeepOut + 0.5 * std::hypot(len, wid));
    s.no_fly_zones.push_back(NoFlyZone::box(c.x(), c.y(), len, wid, yaw));
  }
  s.validate();
  return s;
}

}  // namespace hhpso
