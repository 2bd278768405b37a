#include "ode_world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <ode/threading_impl.h>
#include <Eigen/Core>

#include "hhpso/controller.hpp"
#include "hhpso/error.hpp"

namespace hhpso {
namespace sim_detail {

void init_ode() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    if (!dCheckConfiguration("ODE_double_precision"))
      throw InvalidInput("the ODE library is not built in double precision (hhpso::sim needs it)");
  });
  dAllocateODEDataForThread(dAllocateMaskAll);  // per thread, for the trimesh colliders
}

std::unique_lock<std::mutex> collision_lock() {
  static std::mutex mutex;
  static const bool needed = !dCheckConfiguration("ODE_EXT_mt_collisions");
  return needed ? std::unique_lock<std::mutex>(mutex) : std::unique_lock<std::mutex>();
}

// A triangle mesh owned with its ODE data (ODE keeps pointers into the arrays).
struct Mesh {
  std::vector<double> vertices;  // x, y, z
  std::vector<dTriIndex> indices;
  dTriMeshDataID data = nullptr;
  ~Mesh() {
    if (data) dGeomTriMeshDataDestroy(data);
  }
  int add(double x, double y, double z) {
    vertices.insert(vertices.end(), {x, y, z});
    return static_cast<int>(vertices.size() / 3 - 1);
  }
  void triangle(int a, int b, int c) {  // counter-clockwise seen from outside
    indices.insert(indices.end(), {static_cast<dTriIndex>(a), static_cast<dTriIndex>(b), static_cast<dTriIndex>(c)});
  }
  dGeomID geom(dSpaceID space) {
    if (!data) {
      data = dGeomTriMeshDataCreate();
      dGeomTriMeshDataBuildDouble(data, vertices.data(), 3 * sizeof(double), static_cast<int>(vertices.size() / 3),
                                  indices.data(), static_cast<int>(indices.size()), 3 * sizeof(dTriIndex));
    }
    return dCreateTriMesh(space, data, nullptr, nullptr, nullptr);
  }
};

// The terrain mesh of these vertices and triangles, built once for the last few terrains
// flown: building a grid's collision tree (OPCODE) takes about 20 ms for 100 x 100
// heights, a quarter of a 30 s flight's CPU time, and every flight makes its Simulator.
// ODE lets geoms share a trimesh's data (read-only once built). The most recent
// kKeptTerrains stay built between Simulators (deliberately never freed at exit, when ODE
// may be gone); an older one is freed by the last World using it. Called with the
// collision lock held (building and freeing trimeshes take it).
std::shared_ptr<Mesh> shared_terrain(std::unique_ptr<Mesh> mesh) {
  constexpr std::size_t kKeptTerrains = 4;
  static std::mutex mutex;
  static auto* const kept = new std::vector<std::shared_ptr<Mesh>>();  // most recent last
  const std::lock_guard<std::mutex> lock(mutex);
  for (auto it = kept->begin(); it != kept->end(); ++it)
    if ((*it)->vertices == mesh->vertices && (*it)->indices == mesh->indices) {
      std::shared_ptr<Mesh> same = *it;
      kept->erase(it);
      kept->push_back(same);
      return same;
    }
  std::shared_ptr<Mesh> out(std::move(mesh));
  kept->push_back(out);
  if (kept->size() > kKeptTerrains) kept->erase(kept->begin());
  return out;
}

}  // namespace sim_detail

using sim_detail::collision_lock;
using sim_detail::Mesh;

namespace {

// How much nearer than the sphere's radius (a fraction of it) a geom counts as near: room
// for the colliders' own tolerances, so that a contact test skipped is one that finds nothing.
constexpr double kNearMargin = 0.01;

}  // namespace

Simulator::World::World(const Scenario& scenario, const VehicleBody& body_params, double scale)
    : terrain_(scenario.terrain), scale_(scale), radius_(body_params.collision_radius) {
  World& w = *this;
  const auto lock = collision_lock();  // the trimeshes are built below
  w.world = dWorldCreate();
  w.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(w.world, dThreadingImplementationGetFunctions(w.threading), w.threading);
  dWorldSetGravity(w.world, 0, 0, -Controller::kGravity);
  w.space = dSimpleSpaceCreate(nullptr);

  // The zones, their (often "unbounded") height range cut to just around the world.
  const Terrain& terrain = scenario.terrain;
  const double world_low = terrain.min_height() - 10.0;
  const double world_high = std::max(scenario.bounds.z_max, terrain.max_height()) + 100.0;
  for (std::size_t i = 0; i < scenario.no_fly_zones.size(); ++i) {
    const NoFlyZone& zone = scenario.no_fly_zones[i];
    const double z0 = scale * std::max(zone.z_min(), world_low), z1 = scale * std::min(zone.z_max(), world_high);
    if (!(z1 > z0)) continue;
    dGeomID g = nullptr;
    if (zone.shape() == NoFlyZone::Shape::Box) {
      g = dCreateBox(w.space, scale * zone.length(), scale * zone.width(), z1 - z0);
      dMatrix3 r;
      dRFromAxisAndAngle(r, 0, 0, 1, zone.yaw());
      dGeomSetRotation(g, r);
      dGeomSetPosition(g, scale * zone.center().x(), scale * zone.center().y(), 0.5 * (z0 + z1));
    } else if (zone.shape() == NoFlyZone::Shape::Cylinder) {
      g = dCreateCylinder(w.space, scale * zone.radius(), z1 - z0);
      dGeomSetPosition(g, scale * zone.center().x(), scale * zone.center().y(), 0.5 * (z0 + z1));
    } else {  // a convex prism: top and bottom fans and the side quads, normals outward
      auto mesh = std::make_unique<Mesh>();
      const Eigen::MatrixX2d& v = zone.vertices();
      const int n = static_cast<int>(v.rows());
      for (int k = 0; k < n; ++k) mesh->add(scale * v(k, 0), scale * v(k, 1), z0);
      for (int k = 0; k < n; ++k) mesh->add(scale * v(k, 0), scale * v(k, 1), z1);
      for (int k = 1; k + 1 < n; ++k) {
        mesh->triangle(n, n + k, n + k + 1);
        mesh->triangle(0, k + 1, k);
      }
      for (int k = 0; k < n; ++k) {
        const int j = (k + 1) % n;
        mesh->triangle(k, j, n + j);
        mesh->triangle(k, n + j, n + k);
      }
      g = mesh->geom(w.space);
      w.meshes.push_back(std::move(mesh));
    }
    w.name(g, "no-fly zone " + std::to_string(i));
    std::array<double, 6> box;
    dGeomGetAABB(g, box.data());
    zone_boxes_.push_back(box);
  }
  // The flat terrain's plane (the grid's trimesh waits for terrain_geom()).
  if (terrain.is_flat()) terrain_geom_ = dCreatePlane(nullptr, 0, 0, 1, 0);

  // The body: mass and diagonal inertia at its centre, a sphere that collides.
  w.body = dBodyCreate(w.world);
  dMass mass;
  dMassSetZero(&mass);
  const VehicleBody& b = body_params;
  dMassSetParameters(&mass, b.mass, 0, 0, 0, b.inertia[0], b.inertia[1], b.inertia[2], 0, 0, 0);
  dBodySetMass(w.body, &mass);
  dBodySetAutoDisableFlag(w.body, 0);
  w.body_geom = dCreateSphere(nullptr, b.collision_radius);
  dGeomSetBody(w.body_geom, w.body);
  w.probe = dCreateSphere(nullptr, b.collision_radius);
}

Simulator::World::~World() {
  const auto lock = collision_lock();
  if (body_geom) dGeomDestroy(body_geom);
  if (probe) dGeomDestroy(probe);
  if (terrain_geom_) dGeomDestroy(terrain_geom_);
  if (space) dSpaceDestroy(space);  // destroys its geoms (cleanup mode on)
  meshes.clear();
  terrain_mesh_.reset();
  if (world) dWorldDestroy(world);
  if (threading) dThreadingFreeImplementation(threading);
}

void Simulator::World::name(dGeomID g, const std::string& what) {
  names.push_back(what);
  dGeomSetData(g, reinterpret_cast<void*>(static_cast<std::intptr_t>(names.size() - 1)));
}

dGeomID Simulator::World::terrain_geom() const {
  // Called with the collision lock held (from contact()). The height grid as triangles split
  // along the same diagonal as Terrain::height.
  if (terrain_geom_) return terrain_geom_;
  const double scale = scale_;
  auto mesh = std::make_unique<Mesh>();
  const Eigen::MatrixXd& g = terrain_.grid();
  for (Eigen::Index k = 0; k < g.rows(); ++k)
    for (Eigen::Index l = 0; l < g.cols(); ++l)
      mesh->add(scale * (terrain_.x0() + l * terrain_.spacing()), scale * (terrain_.y0() + k * terrain_.spacing()),
                scale * g(k, l));
  const int cols = static_cast<int>(g.cols());
  for (int k = 0; k + 1 < g.rows(); ++k)
    for (int l = 0; l + 1 < cols; ++l) {
      const int a = k * cols + l, b = a + 1, c = a + cols + 1, d = a + cols;
      mesh->triangle(a, b, c);
      mesh->triangle(a, c, d);
    }
  terrain_mesh_ = sim_detail::shared_terrain(std::move(mesh));
  terrain_geom_ = terrain_mesh_->geom(nullptr);
  return terrain_geom_;
}

bool Simulator::World::terrain_near(const Vector3& at) const {
  // Scenario metres. The grid's surface is linear on each triangle, so no point of it under
  // the sphere's footprint (its square, widened by the margin) is above the highest grid
  // height over the cells that square touches; off the grid there is no mesh to touch.
  const double reach = (1.0 + kNearMargin) * radius_ / scale_;
  const double x = at.x() / scale_, y = at.y() / scale_, z = at.z() / scale_;
  if (terrain_.is_flat()) return z - reach <= 0.0;
  const Eigen::MatrixXd& g = terrain_.grid();
  const double h = terrain_.spacing();
  const double l0 = std::floor((x - reach - terrain_.x0()) / h), l1 = std::ceil((x + reach - terrain_.x0()) / h);
  const double k0 = std::floor((y - reach - terrain_.y0()) / h), k1 = std::ceil((y + reach - terrain_.y0()) / h);
  const double last_col = static_cast<double>(g.cols() - 1), last_row = static_cast<double>(g.rows() - 1);
  if (!(l1 >= 0 && k1 >= 0 && l0 <= last_col && k0 <= last_row)) return false;  // also NaN: nothing near
  const auto c0 = static_cast<Eigen::Index>(std::max(l0, 0.0)), c1 = static_cast<Eigen::Index>(std::min(l1, last_col));
  const auto r0 = static_cast<Eigen::Index>(std::max(k0, 0.0)), r1 = static_cast<Eigen::Index>(std::min(k1, last_row));
  const double highest = g.block(r0, c0, r1 - r0 + 1, c1 - c0 + 1).maxCoeff();
  return z - reach <= highest;
}

bool Simulator::World::zone_near(const Vector3& at) const {
  const double reach = (1.0 + kNearMargin) * radius_;
  for (const auto& b : zone_boxes_)
    if (at.x() + reach >= b[0] && at.x() - reach <= b[1] && at.y() + reach >= b[2] && at.y() - reach <= b[3] &&
        at.z() + reach >= b[4] && at.z() - reach <= b[5])
      return true;
  return false;
}

std::string Simulator::World::contact(const Vector3& at) const {
  // The zones first, then the terrain: the order of the one space that held them all
  // (ODE's simple space tries its geoms newest first, and the terrain was the first added).
  const bool zones = zone_near(at), ground = terrain_near(at);
  if (!zones && !ground) return {};
  struct Probe {
    const World* world;
    std::string hit;
  } found{this, {}};
  const auto lock = collision_lock();
  dGeomSetPosition(probe, at.x(), at.y(), at.z());
  if (zones)
    dSpaceCollide2(probe, reinterpret_cast<dGeomID>(space), &found, [](void* data, dGeomID a, dGeomID b) {
      auto* p = static_cast<Probe*>(data);
      if (!p->hit.empty()) return;
      dContactGeom c;
      if (dCollide(a, b, 1, &c, sizeof(dContactGeom)) > 0) {
        dGeomID other = a == p->world->probe ? b : a;
        p->hit = p->world->names[static_cast<std::size_t>(reinterpret_cast<std::intptr_t>(dGeomGetData(other)))];
      }
    });
  if (!found.hit.empty() || !ground) return found.hit;
  dContactGeom c;
  if (dCollide(probe, terrain_geom(), 1, &c, sizeof(dContactGeom)) > 0) return "terrain";
  return {};
}

}  // namespace hhpso
