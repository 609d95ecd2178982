#include "terrain_parts.h"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include <algorithm>

#include "bullet_eigen.h"
#include "cpgwalk/sim/multibody_robot.h"

namespace cpgwalk::sim {
namespace {
constexpr int kRobotGroups = kGroupBody | kGroupRightLeg | kGroupLeftLeg;
}

btRigidBody* TerrainParts::add_body(btMultiBodyDynamicsWorld& w,
                                    std::unique_ptr<btCollisionShape> shape,
                                    const Eigen::Isometry3d& pose, double mass_kg, double friction,
                                    bool kinematic) {
  btVector3 inertia(0, 0, 0);
  if (mass_kg > 0.0) shape->calculateLocalInertia(mass_kg, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass_kg, nullptr, shape.get(), inertia);
  auto body = std::make_unique<btRigidBody>(info);
  body->setWorldTransform(to_bt(pose));
  body->setFriction(friction);
  body->setRestitution(0.0);
  if (kinematic) {
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  }
  if (kinematic || mass_kg > 0.0) body->setActivationState(DISABLE_DEACTIVATION);
  btRigidBody* raw = body.get();
  w.addRigidBody(raw, kGroupTerrain, kRobotGroups);
  shapes_.push_back(std::move(shape));
  objects_.push_back(std::move(body));
  return raw;
}

btRigidBody* TerrainParts::add_static(btMultiBodyDynamicsWorld& w,
                                      std::unique_ptr<btCollisionShape> shape,
                                      const Eigen::Isometry3d& pose, double friction,
                                      bool kinematic) {
  return add_body(w, std::move(shape), pose, 0.0, friction, kinematic);
}

btRigidBody* TerrainParts::add_dynamic(btMultiBodyDynamicsWorld& w,
                                       std::unique_ptr<btCollisionShape> shape,
                                       const Eigen::Isometry3d& pose, double mass_kg,
                                       double friction) {
  return add_body(w, std::move(shape), pose, mass_kg, friction, false);
}

btCollisionObject* TerrainParts::add_sensor_volume(btMultiBodyDynamicsWorld& w,
                                                   std::unique_ptr<btCollisionShape> shape,
                                                   const Eigen::Isometry3d& pose) {
  auto obj = std::make_unique<btCollisionObject>();
  obj->setCollisionShape(shape.get());
  obj->setWorldTransform(to_bt(pose));
  obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE |
                         btCollisionObject::CF_STATIC_OBJECT);
  btCollisionObject* raw = obj.get();
  w.addCollisionObject(raw, kGroupWater, kRobotGroups);
  shapes_.push_back(std::move(shape));
  objects_.push_back(std::move(obj));
  return raw;
}

void TerrainParts::add_constraint(btMultiBodyDynamicsWorld& w, std::unique_ptr<btTypedConstraint> c) {
  w.addConstraint(c.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  constraints_.push_back(std::move(c));
}

btRigidBody* TerrainParts::add_heightfield(btMultiBodyDynamicsWorld& w, int nx, int ny,
                                           double spacing_m, double x0, double y0,
                                           std::vector<double> heights, double friction) {
  auto data = std::make_unique<std::vector<double>>(std::move(heights));
  const auto [lo, hi] = std::minmax_element(data->begin(), data->end());
  const double min_h = *lo, max_h = std::max(*hi, *lo + 1e-6);
  auto shape = std::make_unique<btHeightfieldTerrainShape>(nx, ny, data->data(), min_h, max_h,
                                                           /*upAxis=*/2, /*flipQuadEdges=*/false);
  shape->setLocalScaling(btVector3(spacing_m, spacing_m, 1.0));
  shape->setFlipTriangleWinding(true);  // z-up: keep triangle normals pointing up
  shape->buildAccelerator();
  // Bullet centres the heightfield on its bounding box.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x0 + 0.5 * (nx - 1) * spacing_m,
                                       y0 + 0.5 * (ny - 1) * spacing_m, 0.5 * (min_h + max_h));
  height_data_.push_back(std::move(data));
  return add_static(w, std::move(shape), pose, friction);
}

void TerrainParts::destroy(btMultiBodyDynamicsWorld& w) {
  for (auto& c : constraints_) w.removeConstraint(c.get());
  for (auto& o : objects_) {
    if (auto* rb = btRigidBody::upcast(o.get())) {
      w.removeRigidBody(rb);
    } else {
      w.removeCollisionObject(o.get());
    }
  }
  constraints_.clear();
  objects_.clear();
  shapes_.clear();
  height_data_.clear();
}

}  // namespace cpgwalk::sim
