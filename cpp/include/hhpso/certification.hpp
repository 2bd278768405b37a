#pragma once

#include <limits>
#include <memory>

#include "hhpso/types.hpp"

namespace hhpso {

struct Scenario;

/// What FCL says of a flown polyline (docs/model.md, "Certification"): a check of the
/// analytic strict checks by an independent geometry engine, not a second model.
struct Certification {
  /// Every segment, as a capsule of the vehicle's collision radius, is clear of every zone
  /// (the convex pieces of a non-convex one) and of the terrain's triangle mesh; FCL's
  /// distances are trusted to kCertificationTolerance. False also for a plan never certified.
  bool certified = false;
  /// The smallest Euclidean distance from the polyline's segments to a zone (FCL's distance
  /// query; +inf without zones, NaN when not certified), and that zone's index in the
  /// scenario file (−1: none).
  double zone_clearance = std::numeric_limits<double>::quiet_NaN();
  int nearest_zone = -1;
  /// The smallest Euclidean distance from the segments to the terrain's surface (the mesh
  /// of the height grid's triangles, extended flat beyond the grid as the height lookup is).
  /// The strict check's clearance is vertical (z − height >= H_safe + r): this one is at
  /// most that.
  double terrain_clearance = std::numeric_limits<double>::quiet_NaN();
};

/// How far FCL's distances may be from the exact ones (they come within 1e-6 m: cpp/src/fcl_distance.hpp): a capsule
/// is certified when it is clear of the zones and the terrain by more than r minus this.
constexpr double kCertificationTolerance = 1e-5;

/// FCL certification of plans on one scenario: its zones as FCL prisms (CollisionWorld) and
/// its terrain as triangles (the grid's two a cell, plus flat skirts out to the world box),
/// each measured by FCL's capsule–triangle distance where exact bounds cannot rule it out
/// (cpp/src/terrain_surface.hpp; no mesh or BVH is built). Immutable and safe to share
/// between threads.
class Certifier {
 public:
  explicit Certifier(const Scenario& scenario);
  ~Certifier();
  Certifier(Certifier&&) noexcept;
  Certifier& operator=(Certifier&&) noexcept;

  /// Certify the flown polyline (2..Limits::kMaxWaypoints finite points in the world box,
  /// else InvalidInput).
  Certification certify(const Points& polyline) const;
  /// FCL's distance from segment a→b to the nearest zone (+inf with none; `zone` its index
  /// in the scenario file) and to the terrain's surface.
  double zone_distance(const Vector3& a, const Vector3& b, int* zone = nullptr) const;
  double terrain_distance(const Vector3& a, const Vector3& b) const;
  /// Does the capsule of radius r along a→b touch a zone, or the terrain's surface (FCL's
  /// collision queries)?
  bool capsule_hits_zone(const Vector3& a, const Vector3& b, double r) const;
  bool capsule_hits_terrain(const Vector3& a, const Vector3& b, double r) const;
  /// Triangles of the terrain's surface (grid and skirts).
  std::size_t terrain_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Certify `polyline` on `scenario` (a Certifier for one use: building one reads each
/// terrain node once).
Certification certify(const Scenario& scenario, const Points& polyline);

}  // namespace hhpso
