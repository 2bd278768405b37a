// FCL's certification of a plan (hhpso/certification.hpp, docs/model.md "Certification"):
// the flown segments as capsules of the vehicle's collision radius against the zones
// (CollisionWorld) and against the terrain as a triangle mesh.
#include "hhpso/certification.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "fcl_distance.hpp"
#include "hhpso/collision.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/error.hpp"
#include "hhpso/scenario.hpp"

namespace hhpso {

namespace {

using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<const Mesh> build_mesh(const std::vector<fcl::Vector3d>& vertices,
                                       const std::vector<fcl::Triangle>& triangles) {
  auto mesh = std::make_shared<Mesh>();
  mesh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  mesh->addSubModel(vertices, triangles);
  mesh->endModel();
  mesh->computeLocalAABB();
  return mesh;
}

/// The grid's surface: two triangles a cell, split by the diagonal from (x_l, y_k) to
/// (x_{l+1}, y_{k+1}) as Terrain::height interpolates. Flat ground is its four corners.
std::shared_ptr<const Mesh> grid_mesh(const Terrain& t) {
  const bool flat = t.is_flat();
  const Eigen::Index rows = flat ? 2 : t.rows(), cols = flat ? 2 : t.cols();
  const double sx = flat ? t.width() : t.spacing(), sy = flat ? t.depth() : t.spacing();
  std::vector<fcl::Vector3d> v;
  v.reserve(static_cast<std::size_t>(rows * cols));
  for (Eigen::Index k = 0; k < rows; ++k)
    for (Eigen::Index l = 0; l < cols; ++l)
      v.emplace_back(t.x0() + static_cast<double>(l) * sx, t.y0() + static_cast<double>(k) * sy,
                     flat ? 0.0 : t.grid()(k, l));
  std::vector<fcl::Triangle> f;
  f.reserve(static_cast<std::size_t>(2 * (rows - 1) * (cols - 1)));
  const auto node = [cols](Eigen::Index k, Eigen::Index l) { return static_cast<std::size_t>(k * cols + l); };
  for (Eigen::Index k = 0; k + 1 < rows; ++k)
    for (Eigen::Index l = 0; l + 1 < cols; ++l) {
      f.emplace_back(node(k, l), node(k, l + 1), node(k + 1, l + 1));  // a >= b: lower right
      f.emplace_back(node(k, l), node(k + 1, l + 1), node(k + 1, l));  // upper left
    }
  return build_mesh(v, f);
}

/// Beyond the grid the height lookup clamps to the border: flat strips out to the world box
/// (each border edge drawn out horizontally, a plane) and flat corners.
std::shared_ptr<const Mesh> skirt_mesh(const Terrain& t, const WorldBox& box) {
  const bool flat = t.is_flat();
  const Eigen::Index rows = flat ? 2 : t.rows(), cols = flat ? 2 : t.cols();
  const double sx = flat ? t.width() : t.spacing(), sy = flat ? t.depth() : t.spacing();
  const auto h = [&](Eigen::Index k, Eigen::Index l) { return flat ? 0.0 : t.grid()(k, l); };
  const double gx0 = t.x0(), gy0 = t.y0(), gx1 = t.x0() + t.width(), gy1 = t.y0() + t.depth();
  const auto x = [&](Eigen::Index l) { return l == cols - 1 ? gx1 : gx0 + static_cast<double>(l) * sx; };
  const auto y = [&](Eigen::Index k) { return k == rows - 1 ? gy1 : gy0 + static_cast<double>(k) * sy; };
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> f;
  const auto quad = [&](const fcl::Vector3d& p0, const fcl::Vector3d& p1, const fcl::Vector3d& p2,
                        const fcl::Vector3d& p3) {
    const std::size_t i = v.size();
    v.insert(v.end(), {p0, p1, p2, p3});
    f.emplace_back(i, i + 1, i + 2);
    f.emplace_back(i, i + 2, i + 3);
  };
  const double wx0 = std::min(box.x_min, gx0), wx1 = std::max(box.x_max, gx1);
  const double wy0 = std::min(box.y_min, gy0), wy1 = std::max(box.y_max, gy1);
  for (Eigen::Index k = 0; k + 1 < rows; ++k) {
    if (wx0 < gx0)
      quad({wx0, y(k), h(k, 0)}, {gx0, y(k), h(k, 0)}, {gx0, y(k + 1), h(k + 1, 0)}, {wx0, y(k + 1), h(k + 1, 0)});
    if (wx1 > gx1)
      quad({gx1, y(k), h(k, cols - 1)}, {wx1, y(k), h(k, cols - 1)}, {wx1, y(k + 1), h(k + 1, cols - 1)},
           {gx1, y(k + 1), h(k + 1, cols - 1)});
  }
  for (Eigen::Index l = 0; l + 1 < cols; ++l) {
    if (wy0 < gy0)
      quad({x(l), wy0, h(0, l)}, {x(l + 1), wy0, h(0, l + 1)}, {x(l + 1), gy0, h(0, l + 1)}, {x(l), gy0, h(0, l)});
    if (wy1 > gy1)
      quad({x(l), gy1, h(rows - 1, l)}, {x(l + 1), gy1, h(rows - 1, l + 1)}, {x(l + 1), wy1, h(rows - 1, l + 1)},
           {x(l), wy1, h(rows - 1, l)});
  }
  const auto corner = [&](double xa, double xb, double ya, double yb, double z) {
    if (xa < xb && ya < yb) quad({xa, ya, z}, {xb, ya, z}, {xb, yb, z}, {xa, yb, z});
  };
  corner(wx0, gx0, wy0, gy0, h(0, 0));
  corner(gx1, wx1, wy0, gy0, h(0, cols - 1));
  corner(wx0, gx0, gy1, wy1, h(rows - 1, 0));
  corner(gx1, wx1, gy1, wy1, h(rows - 1, cols - 1));
  if (f.empty()) return nullptr;
  return build_mesh(v, f);
}

/// The segment a→b as an FCL capsule of radius r (a sphere when it has no length).
fcl::CollisionObjectd capsule(const Vector3& a, const Vector3& b, double r) {
  const Vector3 d = b - a;
  const double length = d.norm();
  if (length < 1e-12)
    return fcl::CollisionObjectd(std::make_shared<fcl::Sphered>(r), fcl::Transform3d(Eigen::Translation3d(a)));
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.translation() = (a + b) / 2;
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
  return fcl::CollisionObjectd(std::make_shared<fcl::Capsuled>(r, length), pose);
}

/// The radius of the probe for "the segment itself".
constexpr double kProbeRadius = 1e-9;

}  // namespace

struct Certifier::Impl {
  CostModel model;  // the checks of the polyline (world box) and the scenario's zones' sources
  CollisionWorld zones;
  std::vector<int> sources;
  double radius;
  std::shared_ptr<const Mesh> grid, skirt;
  std::unique_ptr<fcl::CollisionObjectd> grid_object, skirt_object;

  explicit Impl(const Scenario& s)
      : model(s), zones(s.no_fly_zones), sources(zone_sources(s.no_fly_zones)), radius(s.limits.collision_radius) {
    // The grid's mesh once per terrain, shared by its copies (Terrain::shared_once).
    detail::SharedOnce& once = s.terrain.shared_once();
    std::call_once(once.once, [&] { once.value = grid_mesh(s.terrain); });
    grid = std::static_pointer_cast<const Mesh>(once.value);
    skirt = skirt_mesh(s.terrain, model.world_box());
    // FCL's objects hold non-const geometry; they are only read.
    grid_object = std::make_unique<fcl::CollisionObjectd>(std::const_pointer_cast<Mesh>(grid));
    if (skirt) skirt_object = std::make_unique<fcl::CollisionObjectd>(std::const_pointer_cast<Mesh>(skirt));
  }

  /// FCL's distance between the capsule (radius r) and the terrain's surface; 0 in contact.
  double terrain_capsule_distance(const Vector3& a, const Vector3& b, double r) const {
    fcl::CollisionObjectd probe = capsule(a, b, std::max(r, kProbeRadius));
    double best = INFINITY;
    for (const fcl::CollisionObjectd* surface : {grid_object.get(), skirt_object.get()}) {
      if (!surface) continue;
      const fcl::DistanceRequestd request = detail::fcl_distance_request();
      fcl::DistanceResultd result;
      fcl::distance(&probe, surface, request, result);
      best = std::min(best, std::max(result.min_distance, 0.0));  // in contact FCL gives -1
    }
    return best;
  }
  /// The surface is a sheet: a capsule wholly below it touches nothing. Clear of the sheet,
  /// the capsule is on one side of it, the side of its first end (the height lookup).
  bool above(const Vector3& a) const { return a.z() > model.scenario().terrain.height(a.x(), a.y()); }
};

Certifier::Certifier(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
Certifier::~Certifier() = default;
Certifier::Certifier(Certifier&&) noexcept = default;
Certifier& Certifier::operator=(Certifier&&) noexcept = default;

std::size_t Certifier::terrain_triangles() const {
  return static_cast<std::size_t>(impl_->grid->num_tris) + (impl_->skirt ? impl_->skirt->num_tris : 0);
}

double Certifier::zone_distance(const Vector3& a, const Vector3& b, int* zone) const {
  int piece = -1;
  const double d = impl_->zones.capsule_distance(a, b, 0.0, &piece);
  if (zone) *zone = piece >= 0 ? impl_->sources[static_cast<std::size_t>(piece)] : -1;
  return d > 0 && std::isfinite(d) ? d + kProbeRadius : d;
}

double Certifier::terrain_distance(const Vector3& a, const Vector3& b) const {
  if (!impl_->above(a)) return 0.0;
  const double d = impl_->terrain_capsule_distance(a, b, 0.0);
  return d > 0 ? d + kProbeRadius : d;
}

bool Certifier::capsule_hits_zone(const Vector3& a, const Vector3& b, double r) const {
  return !(impl_->zones.capsule_distance(a, b, r) > 0);
}

bool Certifier::capsule_hits_terrain(const Vector3& a, const Vector3& b, double r) const {
  return !impl_->above(a) || !(impl_->terrain_capsule_distance(a, b, r) > 0);
}

Certification Certifier::certify(const Points& polyline) const {
  impl_->model.check_waypoints(polyline);
  // The vehicle's capsule less the tolerance FCL's distances are trusted to: a plan the
  // exact check passes (clearance > r) is never refused for FCL's rounding.
  const double r = std::max(impl_->radius - kCertificationTolerance, 0.0);
  Certification c;
  c.certified = true;
  c.zone_clearance = c.terrain_clearance = INFINITY;
  const double probe = std::max(r, kProbeRadius);
  for (Eigen::Index i = 0; i + 1 < polyline.rows(); ++i) {
    const Vector3 a = polyline.row(i).transpose(), b = polyline.row(i + 1).transpose();
    // One query a segment and surface while the capsule is clear: its distance plus its
    // radius is the segment's. In contact, the segment's own distance.
    int piece = -1;
    double dz = impl_->zones.capsule_distance(a, b, r, &piece);
    int zone = piece >= 0 ? impl_->sources[static_cast<std::size_t>(piece)] : -1;
    if (dz > 0) {
      dz += probe;
    } else {
      c.certified = false;
      dz = zone_distance(a, b, &zone);
    }
    if (dz < c.zone_clearance) {
      c.zone_clearance = dz;
      c.nearest_zone = zone;
    }
    double dt = impl_->above(a) ? impl_->terrain_capsule_distance(a, b, r) : 0.0;
    if (dt > 0) {
      dt += probe;
    } else {
      c.certified = false;
      dt = terrain_distance(a, b);
    }
    c.terrain_clearance = std::min(c.terrain_clearance, dt);
  }
  return c;
}

Certification certify(const Scenario& scenario, const Points& polyline) {
  return Certifier(scenario).certify(polyline);
}

}  // namespace hhpso
