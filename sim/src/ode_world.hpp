#pragma once
// The ODE side of a Simulator (private to hhpso::sim): the world of a scenario scaled to the
// vehicle's metres (terrain and zones as static geoms, the body and its collision sphere),
// and what ODE needs set up or guarded once per process and thread.

#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "hhpso/scenario.hpp"
#include "hhpso/simulator.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {
namespace sim_detail {

/// ODE's process-wide set-up (once) and this thread's collider data (each call).
void init_ode();

/// ODE built without ODE_EXT_mt_collisions (Debian's is) keeps its trimesh colliders' caches
/// in globals, not per thread: collisions, and building or freeing trimeshes, then hold one
/// process-wide lock (a flight's steps, dWorldStep, still run in parallel). Unlocked otherwise.
std::unique_lock<std::mutex> collision_lock();

struct Mesh;  // a triangle mesh owned with its ODE data (ode_world.cpp)

}  // namespace sim_detail

struct Simulator::World {
  /// The scenario scaled by `scale` with the body of `body` at the origin (the Simulator
  /// places it). `scenario` outlives the world (the Simulator holds both).
  World(const Scenario& scenario, const VehicleBody& body, double scale);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// The name of the static geom the body's sphere touches at `at` (vehicle metres), empty if none.
  std::string contact(const Vector3& at) const;

  dWorldID world = nullptr;
  // ODE steps a world through a threading implementation; without one of its own, every
  // world shares a process-wide default whose job lists are not safe across threads (two
  // simulators in two threads abort in ReleaseAJob). Each world gets its own self-threaded
  // one: the step runs in the caller's thread, as before.
  dThreadingImplementationID threading = nullptr;
  dSpaceID space = nullptr;  // the zones' static geoms
  dBodyID body = nullptr;
  dGeomID body_geom = nullptr;
  dGeomID probe = nullptr;  // the body's sphere on its own, to ask what a position touches
  std::vector<std::shared_ptr<sim_detail::Mesh>> meshes;  // the zones' prisms
  std::vector<std::string> names;                         // per zone geom, its data pointer indexes this

 private:
  void name(dGeomID g, const std::string& what);
  // Whether the sphere at `at` may touch the terrain / a zone: false only where it cannot
  // (its lowest point above every grid height under its footprint; its box clear of every
  // zone's), so the exact ODE test runs only near the ground or a zone.
  bool terrain_near(const Vector3& at) const;
  bool zone_near(const Vector3& at) const;
  dGeomID terrain_geom() const;  // built on the first contact test that needs it

  const Terrain& terrain_;
  double scale_, radius_;
  std::vector<std::array<double, 6>> zone_boxes_;  // per zone geom, its AABB (x0 x1 y0 y1 z0 z1, vehicle m)
  // The terrain: a plane when flat, else the grid's trimesh, built when a flight first comes
  // near the ground (building its collision tree costs tens of milliseconds; a flight that
  // keeps its height never needs it).
  mutable dGeomID terrain_geom_ = nullptr;
  mutable std::shared_ptr<sim_detail::Mesh> terrain_mesh_;
};

}  // namespace hhpso
