#include "hhpso/collision.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include <Eigen/Geometry>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "fcl_distance.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "segment_bounds.hpp"

namespace hhpso {
namespace {

using Object = fcl::CollisionObjectd;

/// A zone's z range clipped to ±Limits::kMaxCoordinate: FCL's box, cylinder and convex
/// shapes lose the segment tests when a prism is ~1e300 tall (a path straight through one
/// was reported clear). No query point lies beyond the clip (they are checked), so the
/// clipped prism gives the same answers as the real one.
double clipped_z_min(const NoFlyZone& z) { return std::max(z.z_min(), -Limits::kMaxCoordinate); }
double clipped_z_max(const NoFlyZone& z) { return std::min(z.z_max(), Limits::kMaxCoordinate); }

void check_query_point(const Vector3& p, const char* name) {
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(p[d]) || std::abs(p[d]) > Limits::kMaxCoordinate)
      throw InvalidInput(std::string(name) + "[" + std::to_string(d) + "] must be finite and within +-1e10, got " +
                         std::to_string(p[d]));
}

std::shared_ptr<fcl::CollisionGeometryd> prism_geometry(const NoFlyZone& zone) {
  const double height = clipped_z_max(zone) - clipped_z_min(zone);
  switch (zone.shape()) {
    case NoFlyZone::Shape::Box: return std::make_shared<fcl::Boxd>(zone.length(), zone.width(), height);
    case NoFlyZone::Shape::Cylinder: return std::make_shared<fcl::Cylinderd>(zone.radius(), height);
    case NoFlyZone::Shape::Polygon: {
      // A convex prism about the zone's own frame (centre at the origin): bottom ring,
      // top ring; faces are the two caps and one quad a side.
      const Eigen::MatrixX2d& v = zone.vertices();
      const int k = static_cast<int>(v.rows());
      auto points = std::make_shared<std::vector<fcl::Vector3d>>();
      for (int top = 0; top < 2; ++top)
        for (int i = 0; i < k; ++i)
          points->emplace_back(v(i, 0) - zone.center().x(), v(i, 1) - zone.center().y(),
                               top ? height / 2 : -height / 2);
      auto faces = std::make_shared<std::vector<int>>();
      faces->push_back(k);  // bottom, seen from below: clockwise in the xy view
      for (int i = k - 1; i >= 0; --i) faces->push_back(i);
      faces->push_back(k);  // top
      for (int i = 0; i < k; ++i) faces->push_back(k + i);
      for (int i = 0; i < k; ++i) {
        const int j = (i + 1) % k;
        faces->insert(faces->end(), {4, i, j, k + j, k + i});
      }
      return std::make_shared<fcl::Convexd>(points, k + 2, faces);
    }
  }
  return nullptr;
}

struct QueryData {
  int hit = -1;
  fcl::CollisionRequestd request;
};

bool collide_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* query = static_cast<QueryData*>(data);
  fcl::CollisionResultd result;
  fcl::collide(a, b, query->request, result);
  if (!result.isCollision()) return false;
  // The zone is whichever object carries an index (the probe carries none).
  void* tag = a->getUserData() ? a->getUserData() : b->getUserData();
  query->hit = static_cast<int>(reinterpret_cast<std::intptr_t>(tag)) - 1;
  return true;  // one hit is enough
}

/// A lower bound on the distance from a segment to a zone's prism, to skip FCL's query when
/// it cannot be the nearest: for p on the segment and q in the prism, |p − q|² >= dxy² + dz²,
/// dxy the segment's horizontal distance to the footprint (a polygon's: to its bounding box)
/// and dz the gap between the z ranges.
class ZoneBound {
 public:
  explicit ZoneBound(const NoFlyZone& zone)
      : shape_(zone.shape()),
        center_(zone.center()),
        back_(Eigen::Rotation2Dd(-zone.yaw()).toRotationMatrix()),
        half_(zone.length() / 2, zone.width() / 2),
        radius_(zone.radius()),
        lower_(zone.lower()),
        upper_(zone.upper()),
        z_min_(clipped_z_min(zone)),
        z_max_(clipped_z_max(zone)) {}

  double operator()(const Vector3& a, const Vector3& b) const {
    const double dz = detail::interval_gap(std::min(a.z(), b.z()), std::max(a.z(), b.z()), z_min_, z_max_);
    const Eigen::Vector2d p = a.head<2>() - center_, d = (b - a).head<2>();
    double dxy = 0;
    switch (shape_) {
      case NoFlyZone::Shape::Box: {  // in the box's frame, where it is a rectangle
        const Eigen::Vector2d q = back_ * p, e = back_ * d;
        dxy = detail::segment_rect_distance(q.x(), q.y(), e.x(), e.y(), -half_.x(), half_.x(), -half_.y(), half_.y());
        break;
      }
      case NoFlyZone::Shape::Cylinder:
        dxy = std::max(detail::point_segment_distance(0, 0, p.x(), p.y(), d.x(), d.y()) - radius_, 0.0);
        break;
      case NoFlyZone::Shape::Polygon:
        dxy = detail::segment_rect_distance(a.x(), a.y(), d.x(), d.y(), lower_.x(), upper_.x(), lower_.y(), upper_.y());
        break;
    }
    return detail::norm2(dxy, dz);
  }

 private:
  NoFlyZone::Shape shape_;
  Eigen::Vector2d center_;
  Eigen::Matrix2d back_;  // into the box's frame
  Eigen::Vector2d half_;  // the box's half length and width
  double radius_;
  Eigen::Vector2d lower_, upper_;
  double z_min_, z_max_;
};

struct DistanceData {
  double best = INFINITY;
  int zone = -1;
  fcl::DistanceRequestd request = detail::fcl_distance_request();
  // The probe's segment and radius, and the zones, for the bounds that skip a zone.
  Vector3 a, b;
  double radius = 0;
  const std::vector<ZoneBound>* bounds = nullptr;
};

bool distance_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
  auto* query = static_cast<DistanceData*>(data);
  // The broad phase skips the zones whose bounding boxes are farther than `dist`; the bound
  // skips a zone farther than the least distance so far (or the cutoff).
  dist = query->best + detail::kBoundSlack;
  void* tag = a->getUserData() ? a->getUserData() : b->getUserData();
  const int zone = static_cast<int>(reinterpret_cast<std::intptr_t>(tag)) - 1;
  if ((*query->bounds)[static_cast<std::size_t>(zone)](query->a, query->b) - query->radius - detail::kBoundSlack >=
      query->best)
    return false;
  fcl::DistanceResultd result;
  fcl::distance(a, b, query->request, result);
  const double d = std::max(result.min_distance, 0.0);  // in contact: FCL's value is -1
  if (d < query->best) {
    query->best = d;
    query->zone = zone;
  }
  dist = query->best + detail::kBoundSlack;
  return query->best <= 0.0;  // touching: nothing is nearer
}

/// The segment a→b as an FCL capsule of radius r (a sphere when it has no length).
Object segment_probe(const Vector3& a, const Vector3& b, double r) {
  const Vector3 d = b - a;
  const double length = d.norm();
  if (length < 1e-12) return Object(std::make_shared<fcl::Sphered>(r), fcl::Transform3d(Eigen::Translation3d(a)));
  // FCL's capsule lies along its local z axis, centred at the origin.
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = (a + b) / 2;
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
  return Object(std::make_shared<fcl::Capsuled>(r, length), pose);
}

}  // namespace

// The FCL objects are built on the first query (std::call_once: queries may come from several
// threads): a planner's cost model carries a CollisionWorld but only the tests and the strict
// cross-checks query it, and building it is part of every plan's fixed cost.
struct CollisionWorld::Impl {
  std::vector<NoFlyZone> zones;
  std::once_flag built;
  std::vector<ZoneBound> bounds;  // of every zone, by index
  std::vector<std::unique_ptr<Object>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;

  void build();
  int query(Object& probe) {
    std::call_once(built, [this] { build(); });
    if (objects.empty()) return -1;
    probe.computeAABB();
    QueryData data;
    manager.collide(&probe, &data, collide_callback);
    return data.hit;
  }
  double distance(Object& probe, const Vector3& a, const Vector3& b, double radius, int* zone, double cutoff) {
    std::call_once(built, [this] { build(); });
    DistanceData data;
    data.best = cutoff;
    data.a = a;
    data.b = b;
    data.radius = radius;
    data.bounds = &bounds;
    if (!objects.empty()) {
      probe.computeAABB();
      manager.distance(&probe, &data, distance_callback);
    }
    if (zone) *zone = data.zone;
    return data.best;
  }
};

CollisionWorld::CollisionWorld(const std::vector<NoFlyZone>& zones) : impl_(std::make_unique<Impl>()) {
  impl_->zones = zones;
}

void CollisionWorld::Impl::build() {
  std::vector<Object*> raw;
  bounds.reserve(zones.size());
  for (const NoFlyZone& zone : zones) bounds.emplace_back(zone);
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const NoFlyZone& zone = zones[i];
    // Entirely beyond the clip: no query can reach it.
    if (!(clipped_z_max(zone) > clipped_z_min(zone))) continue;
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() =
        fcl::Vector3d(zone.center().x(), zone.center().y(), (clipped_z_min(zone) + clipped_z_max(zone)) / 2);
    if (zone.shape() == NoFlyZone::Shape::Box)
      pose.linear() = Eigen::AngleAxisd(zone.yaw(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    auto object = std::make_unique<Object>(prism_geometry(zone), pose);
    // Index + 1 so that a zero tag means "no zone" (the probe).
    object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i + 1)));
    object->computeAABB();
    raw.push_back(object.get());
    objects.push_back(std::move(object));
  }
  if (!raw.empty()) {
    manager.registerObjects(raw);
    manager.setup();
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

std::size_t CollisionWorld::size() const {
  return static_cast<std::size_t>(std::count_if(impl_->zones.begin(), impl_->zones.end(), [](const NoFlyZone& zone) {
    return clipped_z_max(zone) > clipped_z_min(zone);  // as build() keeps them
  }));
}

int CollisionWorld::zone_containing(const Vector3& p) const {
  check_query_point(p, "p");
  // A point is a sphere of negligible radius.
  Object probe(std::make_shared<fcl::Sphered>(1e-9), fcl::Transform3d(Eigen::Translation3d(p)));
  return impl_->query(probe);
}

int CollisionWorld::zone_hit_by_segment(const Vector3& a, const Vector3& b, double radius) const {
  check_query_point(a, "a");
  check_query_point(b, "b");
  if (!(radius >= 0) || !(radius <= Limits::kMaxCoordinate))
    throw InvalidInput("radius must be in [0, 1e10], got " + std::to_string(radius));
  Object probe = segment_probe(a, b, std::max(radius, 1e-9));
  return impl_->query(probe);
}

double CollisionWorld::capsule_distance(const Vector3& a, const Vector3& b, double radius, int* zone,
                                        double cutoff) const {
  check_query_point(a, "a");
  check_query_point(b, "b");
  if (!(radius >= 0) || !(radius <= Limits::kMaxCoordinate))
    throw InvalidInput("radius must be in [0, 1e10], got " + std::to_string(radius));
  const double r = std::max(radius, 1e-9);
  Object probe = segment_probe(a, b, r);
  return impl_->distance(probe, a, b, r, zone, cutoff);
}

int CollisionWorld::first_segment_hit(const Points& polyline, double radius) const {
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i)
    if (zone_hit_by_segment(polyline.row(i).transpose(), polyline.row(i + 1).transpose(), radius) >= 0)
      return static_cast<int>(i);
  return -1;
}

}  // namespace hhpso
