#include "cpgwalk/sim/terrain/terrain_parts.h"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/ConstraintSolver/btHingeConstraint.h>

#include <algorithm>
#include <cmath>

#include "cpgwalk/sim/physics/bullet_eigen.h"
#include "cpgwalk/sim/physics/multibody_robot.h"

namespace cpgwalk::sim {
namespace {
constexpr int kRobotGroups = kGroupBody | kGroupRightLeg | kGroupLeftLeg;
}

btRigidBody* TerrainParts::add_body(btMultiBodyDynamicsWorld& w,
                                    std::unique_ptr<btCollisionShape> shape,
                                    const Eigen::Isometry3d& pose, double mass_kg, double friction,
                                    bool kinematic, int group) {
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
  w.addRigidBody(raw, group, group == kGroupFloorGuard ? kGroupTerrain : kRobotGroups);
  shapes_.push_back(std::move(shape));
  objects_.push_back(std::move(body));
  return raw;
}

btRigidBody* TerrainParts::add_static(btMultiBodyDynamicsWorld& w,
                                      std::unique_ptr<btCollisionShape> shape,
                                      const Eigen::Isometry3d& pose, double friction,
                                      bool kinematic, int group) {
  return add_body(w, std::move(shape), pose, 0.0, friction, kinematic, group);
}

btRigidBody* TerrainParts::add_dynamic(btMultiBodyDynamicsWorld& w,
                                       std::unique_ptr<btCollisionShape> shape,
                                       const Eigen::Isometry3d& pose, double mass_kg,
                                       double friction) {
  return add_body(w, std::move(shape), pose, mass_kg, friction, false, kGroupTerrain);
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

btRigidBody& TerrainParts::ground_anchor() {
  if (!ground_anchor_) {
    // Mass 0, no shape, identity pose: the solver treats it as the fixed world.
    ground_anchor_ = std::make_unique<btRigidBody>(0.0, nullptr, nullptr);
  }
  return *ground_anchor_;
}

void TerrainParts::add_hinge_to_ground(btMultiBodyDynamicsWorld& w, btRigidBody& body,
                                       const Eigen::Vector3d& pivot_in_body_m,
                                       const Eigen::Vector3d& axis_in_body, double lower_rad,
                                       double upper_rad) {
  // The hinge frame in the body: z along the axis, x from the body's x axis (or z, if the
  // axis is along x), as Bullet's one-body hinge picks it; the ground frame is where that
  // frame is now, so the hinge starts at angle 0.
  const Eigen::Vector3d z = axis_in_body.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  if (std::abs(z.dot(x)) > 1.0 - 1e-9) {
    x = z.x() > 0 ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(0, 0, 1);
  }
  const Eigen::Vector3d y = z.cross(x).normalized();
  x = y.cross(z);
  Eigen::Isometry3d in_body = Eigen::Isometry3d::Identity();
  in_body.linear() << x, y, z;
  in_body.translation() = pivot_in_body_m;
  const Eigen::Isometry3d in_ground = to_eigen(body.getCenterOfMassTransform()) * in_body;
  // Basis entry by entry, not through a quaternion: the frames stay exact.
  const auto bt_frame = [](const Eigen::Isometry3d& f) {
    const Eigen::Matrix3d& r = f.linear();
    return btTransform(btMatrix3x3(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2),
                                   r(2, 0), r(2, 1), r(2, 2)),
                       to_bt(Eigen::Vector3d(f.translation())));
  };
  auto hinge = std::make_unique<btHingeConstraint>(body, ground_anchor(), bt_frame(in_body),
                                                   bt_frame(in_ground));
  hinge->setLimit(lower_rad, upper_rad);
  w.addConstraint(hinge.get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  constraints_.push_back(std::move(hinge));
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
