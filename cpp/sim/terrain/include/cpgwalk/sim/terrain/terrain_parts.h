// Ownership of the static and moving objects a scenario adds to a world.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <random>
#include <vector>

#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/ConstraintSolver/btTypedConstraint.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "cpgwalk/sim/physics/collision_groups.h"
#include "cpgwalk/sim/physics/physics_settings.h"

namespace cpgwalk::sim {

class TerrainParts {
 public:
  /// Static (or kinematic, with `kinematic`) body; returns it for later posing. `group`:
  /// its collision group (multibody_robot.h), the terrain's unless told.
  btRigidBody* add_static(btMultiBodyDynamicsWorld& w, std::unique_ptr<btCollisionShape> shape,
                          const Eigen::Isometry3d& pose, double friction, bool kinematic = false,
                          int group = kGroupTerrain);
  /// Dynamic rigid body of a given mass (kg).
  btRigidBody* add_dynamic(btMultiBodyDynamicsWorld& w, std::unique_ptr<btCollisionShape> shape,
                           const Eigen::Isometry3d& pose, double mass_kg, double friction);
  /// A no-response volume the robot can touch (water).
  btCollisionObject* add_sensor_volume(btMultiBodyDynamicsWorld& w,
                                       std::unique_ptr<btCollisionShape> shape,
                                       const Eigen::Isometry3d& pose);
  /// A hinge between `body` and the ground (world frame): about `axis_in_body` through
  /// `pivot_in_body_m`, limited to [lower_rad, upper_rad] from the pose `body` has now.
  void add_hinge_to_ground(btMultiBodyDynamicsWorld& w, btRigidBody& body,
                           const Eigen::Vector3d& pivot_in_body_m,
                           const Eigen::Vector3d& axis_in_body, double lower_rad,
                           double upper_rad);
  /// Heightfield over [x0, x0 + (nx-1) h] x [y0, y0 + (ny-1) h]; heights[j * nx + i] (m).
  btRigidBody* add_heightfield(btMultiBodyDynamicsWorld& w, int nx, int ny, double spacing_m,
                               double x0, double y0, std::vector<double> heights, double friction);
  void destroy(btMultiBodyDynamicsWorld& w);
  /// Every object added, in order (scene snapshots read them).
  const std::vector<std::unique_ptr<btCollisionObject>>& objects() const { return objects_; }

 private:
  btRigidBody* add_body(btMultiBodyDynamicsWorld& w, std::unique_ptr<btCollisionShape> shape,
                        const Eigen::Isometry3d& pose, double mass_kg, double friction,
                        bool kinematic, int group);
  btRigidBody& ground_anchor();  // created on first use

  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints_;
  // The ground end of this world's hinges: a static body at the world origin, never added
  // to the world. Bullet's one-body constraints anchor instead to a single static body
  // shared by every world, which each new constraint writes to (its constraint list):
  // worlds built on two threads at once then corrupt the heap.
  std::unique_ptr<btRigidBody> ground_anchor_;
  std::vector<std::unique_ptr<std::vector<double>>> height_data_;  // heightfields keep a pointer
};

}  // namespace cpgwalk::sim
