// FCL's certification of a plan (hhpso/certification.hpp, docs/model.md "Certification"):
// the flown segments as capsules of the vehicle's collision radius against the zones
// (CollisionWorld) and against the terrain's triangles (TerrainSurface).
#include "hhpso/certification.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hhpso/collision.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/scenario.hpp"
#include "terrain_surface.hpp"

namespace hhpso {

namespace {

/// The radius of the probe for "the segment itself".
constexpr double kProbeRadius = 1e-9;

/// The least distance from a polyline's segments to one kind of obstacle.
struct Least {
  double distance = INFINITY;
  int at = -1;        // the obstacle's index (zones), −1 for none
  bool clear = true;  // every segment's capsule of the vehicle's radius is clear of it
};

/// `measure(a, b, radius, cutoff, &at)` is FCL's distance from the capsule along a→b to the
/// obstacle (0 in contact) when it is below cutoff, else a value >= cutoff. The segments go
/// nearest first by `order`; each is measured only for what could lower the least so far:
/// the capsule of the vehicle's radius while all are clear (its distance plus the radius is
/// the segment's), the segment itself once one touches.
template <class Measure>
Least least_distance(const Points& polyline, const std::vector<Eigen::Index>& order, double vehicle,
                     const Measure& measure) {
  Least out;
  for (const Eigen::Index i : order) {
    const Vector3 a = polyline.row(i).transpose(), b = polyline.row(i + 1).transpose();
    int at = -1;
    if (out.clear) {
      const double d = measure(a, b, vehicle, out.distance - vehicle, &at);
      if (d > 0) {
        if (d + vehicle < out.distance) out.distance = d + vehicle, out.at = at;
        continue;
      }
      out.clear = false;
    }
    if (!(out.distance > kProbeRadius)) break;  // touching: nothing is nearer
    const double d = measure(a, b, kProbeRadius, out.distance - kProbeRadius, &at);
    const double segment = d > 0 ? d + kProbeRadius : 0.0;
    if (segment < out.distance) out.distance = segment, out.at = at;
  }
  return out;
}

/// The scenario, validated (InvalidInput otherwise).
const Scenario& validated(const Scenario& s) {
  s.validate();
  return s;
}

}  // namespace

struct Certifier::Impl {
  WorldBox box;
  CollisionWorld zones;
  std::vector<int> sources;
  double radius;
  detail::TerrainSurface surface;

  explicit Impl(const Scenario& s)
      : box(validated(s).bounds.world()),
        zones(s.no_fly_zones),
        sources(zone_sources(s.no_fly_zones)),
        radius(s.limits.collision_radius),
        surface(s.terrain, box) {}

  /// FCL's distance from the capsule (radius r) to the zones below cutoff; `zone` its index
  /// in the scenario file.
  double zone_capsule_distance(const Vector3& a, const Vector3& b, double r, double cutoff, int* zone) const {
    int piece = -1;
    const double d = zones.capsule_distance(a, b, r, &piece, cutoff);
    if (zone) *zone = piece >= 0 ? sources[static_cast<std::size_t>(piece)] : -1;
    return d;
  }
  /// FCL's distance from the capsule (radius r) to the terrain's surface below cutoff; 0 in
  /// contact. The surface is a sheet: a capsule wholly below it touches nothing, so a
  /// segment is measured from the side of its first end (the height lookup).
  double terrain_capsule_distance(const Vector3& a, const Vector3& b, double r, double cutoff) const {
    if (!(a.z() > surface.terrain().height(a.x(), a.y()))) return 0.0;
    return surface.capsule_distance(a, b, r, cutoff);
  }
};

Certifier::Certifier(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
Certifier::~Certifier() = default;
Certifier::Certifier(Certifier&&) noexcept = default;
Certifier& Certifier::operator=(Certifier&&) noexcept = default;

std::size_t Certifier::terrain_triangles() const { return impl_->surface.triangles(); }

double Certifier::zone_distance(const Vector3& a, const Vector3& b, int* zone) const {
  const double d = impl_->zone_capsule_distance(a, b, kProbeRadius, INFINITY, zone);
  return d > 0 && std::isfinite(d) ? d + kProbeRadius : d;
}

double Certifier::terrain_distance(const Vector3& a, const Vector3& b) const {
  const double d = impl_->terrain_capsule_distance(a, b, kProbeRadius, INFINITY);
  return d > 0 ? d + kProbeRadius : d;
}

// A collision query is a distance query that needs no distance: any positive cutoff answers.
bool Certifier::capsule_hits_zone(const Vector3& a, const Vector3& b, double r) const {
  return !(impl_->zone_capsule_distance(a, b, std::max(r, kProbeRadius), kProbeRadius, nullptr) > 0);
}

bool Certifier::capsule_hits_terrain(const Vector3& a, const Vector3& b, double r) const {
  return !(impl_->terrain_capsule_distance(a, b, std::max(r, kProbeRadius), kProbeRadius) > 0);
}

Certification Certifier::certify(const Points& polyline) const {
  check_waypoints(polyline, impl_->box);
  // The vehicle's capsule less the tolerance FCL's distances are trusted to: a plan the
  // exact check passes (clearance > r) is never refused for FCL's rounding.
  const double vehicle = std::max(impl_->radius - kCertificationTolerance, kProbeRadius);
  // The segments lowest over the ground first: the nearest to it, likely, so that the least
  // distance is found early and the others are cut off by it.
  const Terrain& t = impl_->surface.terrain();
  const auto clearance = [&](Eigen::Index i) { return polyline(i, 2) - t.height(polyline(i, 0), polyline(i, 1)); };
  std::vector<Eigen::Index> order(static_cast<std::size_t>(polyline.rows() - 1));
  std::vector<double> low(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = static_cast<Eigen::Index>(i);
    low[i] = std::min(clearance(order[i]), clearance(order[i] + 1));
  }
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index x, Eigen::Index y) {
    return low[static_cast<std::size_t>(x)] < low[static_cast<std::size_t>(y)];
  });
  const Least zones = least_distance(polyline, order, vehicle,
                                     [&](const Vector3& a, const Vector3& b, double r, double cutoff, int* at) {
                                       return impl_->zone_capsule_distance(a, b, r, cutoff, at);
                                     });
  const Least terrain =
      least_distance(polyline, order, vehicle, [&](const Vector3& a, const Vector3& b, double r, double cutoff, int*) {
        return impl_->terrain_capsule_distance(a, b, r, cutoff);
      });
  Certification c;
  c.certified = zones.clear && terrain.clear;
  c.zone_clearance = zones.distance;
  c.nearest_zone = zones.at;
  c.terrain_clearance = terrain.distance;
  return c;
}

Certification certify(const Scenario& scenario, const Points& polyline) {
  return Certifier(scenario).certify(polyline);
}

}  // namespace hhpso
