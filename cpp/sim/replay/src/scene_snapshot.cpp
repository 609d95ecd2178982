#include "cpgwalk/sim/replay/scene_snapshot.h"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

#include <cctype>
#include <cmath>
#include <functional>

#include "cpgwalk/sim/physics/bullet_eigen.h"
#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/world/world.h"
#include "cpgwalk/sim/terrain/terrain_parts.h"

namespace cpgwalk::sim {
namespace {

constexpr double kPlaneHalfSize_m = 25.0;

/// One node as both describe_scene and capture_frame enumerate them: robot bodies with
/// collision shapes first, then the terrain objects in the order the scenario added them.
struct NodeRef {
  SceneRole role;
  bool moving;
  int body;                       // robot nodes
  const btCollisionObject* obj;   // terrain nodes
};

SceneRole terrain_role(const Scenario& sc, const btCollisionObject* obj) {
  if (sc.is_water(obj) || obj->hasContactResponse() == false) return SceneRole::kWater;
  if (obj->isKinematicObject()) return SceneRole::kPlatform;
  const btRigidBody* rb = btRigidBody::upcast(obj);
  if (rb != nullptr && rb->getInvMass() > 0.0) return SceneRole::kSeesaw;
  return SceneRole::kGround;
}

void for_each_node(const World& world, const std::function<void(const NodeRef&)>& f) {
  const ArticulatedModel& model = world.robot().model();
  for (int b = 0; b < static_cast<int>(model.bodies.size()); ++b) {
    if (!model.bodies[b].collisions.empty()) f({SceneRole::kRobot, true, b, nullptr});
  }
  const TerrainParts* parts = world.scenario().terrain_parts();
  if (parts == nullptr) return;
  for (const auto& o : parts->objects()) {
    const SceneRole role = terrain_role(world.scenario(), o.get());
    f({role, role == SceneRole::kPlatform || role == SceneRole::kSeesaw, -1, o.get()});
  }
}

Eigen::Isometry3d node_pose(const World& world, const NodeRef& n) {
  return n.body >= 0 ? world.robot().body_pose(n.body) : to_eigen(n.obj->getWorldTransform());
}

Eigen::Vector4f robot_colour(const std::string& body) {
  const bool sided = body.size() > 1 && std::isupper(static_cast<unsigned char>(body[1]));
  if (sided && body[0] == 'R') return {0.85f, 0.33f, 0.27f, 1.0f};
  if (sided && body[0] == 'L') return {0.27f, 0.47f, 0.85f, 1.0f};
  return {0.78f, 0.78f, 0.80f, 1.0f};
}

Eigen::Vector4f terrain_colour(SceneRole role, SceneShapeType type) {
  switch (role) {
    case SceneRole::kPlatform: return {0.86f, 0.58f, 0.28f, 1.0f};
    case SceneRole::kSeesaw: return {0.62f, 0.42f, 0.22f, 1.0f};
    case SceneRole::kWater: return {0.20f, 0.45f, 0.85f, 0.45f};
    default:
      return type == SceneShapeType::kHeightfield ? Eigen::Vector4f(0.50f, 0.62f, 0.36f, 1.0f)
                                                  : Eigen::Vector4f(0.52f, 0.54f, 0.50f, 1.0f);
  }
}

void add_robot_shapes(const World& world, int node, int body, SceneDescription& d) {
  const RigidBody& rb = world.robot().model().bodies[body];
  for (size_t k = 0; k < rb.collisions.size(); ++k) {
    const CollisionShape& c = rb.collisions[k];
    SceneShape s;
    s.id = d.nodes[node].name + "/" + std::to_string(k);
    s.node = node;
    s.pose_in_node = c.origin;
    s.colour_rgba = robot_colour(rb.name);
    switch (c.type) {
      case ShapeType::kBox:
        s.type = SceneShapeType::kBox;
        s.half_extents_m = 0.5 * c.box_size_m;
        break;
      case ShapeType::kSphere:
        s.type = SceneShapeType::kSphere;
        s.half_extents_m.setConstant(c.radius_m);
        break;
      case ShapeType::kCylinder:
      case ShapeType::kCapsule:
        s.type = c.type == ShapeType::kCylinder ? SceneShapeType::kCylinder : SceneShapeType::kCapsule;
        s.half_extents_m = Eigen::Vector3d(c.radius_m, c.radius_m, 0.5 * c.length_m);
        break;
    }
    d.shapes.push_back(std::move(s));
  }
}

void heightfield_mesh(const btHeightfieldTerrainShape& hf, SceneShape& s) {
  // The grid size is not exposed by Bullet; the local box (without margin) spans
  // (n - 1) samples times the scaling along x and y.
  btVector3 lo, hi;
  hf.getAabb(btTransform::getIdentity(), lo, hi);
  const btVector3& scale = hf.getLocalScaling();
  const double m = hf.getMargin();
  s.nx = static_cast<int>(std::lround((hi.x() - lo.x() - 2 * m) / scale.x())) + 1;
  s.ny = static_cast<int>(std::lround((hi.y() - lo.y() - 2 * m) / scale.y())) + 1;
  s.vertices.resize(static_cast<Eigen::Index>(s.nx) * s.ny, 3);
  for (int j = 0; j < s.ny; ++j) {
    for (int i = 0; i < s.nx; ++i) {
      btVector3 v;
      hf.getVertex(i, j, v);
      s.vertices.row(static_cast<Eigen::Index>(j) * s.nx + i) =
          Eigen::Vector3f(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
    }
  }
  // Bullet (no flipped or diamond subdivision) splits cell (i, j) along (i, j+1)-(i+1, j).
  s.triangles.resize(2 * static_cast<Eigen::Index>(s.nx - 1) * (s.ny - 1), 3);
  Eigen::Index t = 0;
  for (int j = 0; j + 1 < s.ny; ++j) {
    for (int i = 0; i + 1 < s.nx; ++i) {
      const std::int32_t a = j * s.nx + i, b = a + 1, c = a + s.nx, e = c + 1;
      s.triangles.row(t++) << a, b, c;
      s.triangles.row(t++) << b, e, c;
    }
  }
  s.half_extents_m = 0.5 * Eigen::Vector3d(hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z());
}

void add_terrain_shape(const btCollisionShape* shape, int node, SceneDescription& d) {
  SceneShape s;
  s.id = d.nodes[node].name + "/0";
  s.node = node;
  switch (shape->getShapeType()) {
    case BOX_SHAPE_PROXYTYPE:
      s.type = SceneShapeType::kBox;
      s.half_extents_m = to_eigen(static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin());
      break;
    case STATIC_PLANE_PROXYTYPE: {
      const auto* p = static_cast<const btStaticPlaneShape*>(shape);
      const Eigen::Vector3d n = to_eigen(p->getPlaneNormal()).normalized();
      s.type = SceneShapeType::kPlane;
      s.pose_in_node.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
      s.pose_in_node.translation() = n * p->getPlaneConstant();
      s.half_extents_m = Eigen::Vector3d(kPlaneHalfSize_m, kPlaneHalfSize_m, 0.0);
      break;
    }
    case TERRAIN_SHAPE_PROXYTYPE:
      s.type = SceneShapeType::kHeightfield;
      heightfield_mesh(*static_cast<const btHeightfieldTerrainShape*>(shape), s);
      break;
    default:
      return;  // the scenarios build no other terrain shapes
  }
  s.colour_rgba = terrain_colour(d.nodes[node].role, s.type);
  d.shapes.push_back(std::move(s));
}

void put_pose(const Eigen::Isometry3d& pose, Eigen::Ref<Eigen::Matrix<double, 1, 7>> row) {
  const Eigen::Quaterniond q(pose.linear());
  row << pose.translation().transpose(), q.x(), q.y(), q.z(), q.w();
}

}  // namespace

const char* to_string(SceneShapeType t) {
  switch (t) {
    case SceneShapeType::kBox: return "box";
    case SceneShapeType::kSphere: return "sphere";
    case SceneShapeType::kCylinder: return "cylinder";
    case SceneShapeType::kCapsule: return "capsule";
    case SceneShapeType::kPlane: return "plane";
    case SceneShapeType::kHeightfield: return "heightfield";
  }
  return "?";
}

const char* to_string(SceneRole r) {
  switch (r) {
    case SceneRole::kRobot: return "robot";
    case SceneRole::kGround: return "ground";
    case SceneRole::kPlatform: return "platform";
    case SceneRole::kSeesaw: return "seesaw";
    case SceneRole::kWater: return "water";
  }
  return "?";
}

SceneDescription describe_scene(const World& world) {
  SceneDescription d;
  d.scenario = scenario_letter(world.scenario().id());
  int terrain_index = 0;
  for_each_node(world, [&](const NodeRef& n) {
    SceneNode node;
    node.role = n.role;
    node.moving = n.moving;
    node.body = n.body;
    node.pose = node_pose(world, n);
    node.name = n.body >= 0 ? "robot/" + world.robot().model().bodies[n.body].name
                            : "terrain/" + std::string(to_string(n.role)) + "_" + std::to_string(terrain_index++);
    const int index = static_cast<int>(d.nodes.size());
    d.nodes.push_back(std::move(node));
    if (n.moving) d.moving_nodes.push_back(index);
    if (n.body >= 0) {
      add_robot_shapes(world, index, n.body, d);
    } else {
      add_terrain_shape(n.obj->getCollisionShape(), index, d);
    }
  });
  return d;
}

SceneFrame capture_frame(const World& world) {
  SceneFrame f;
  f.time_s = world.time_s();
  std::vector<Eigen::Isometry3d> poses;
  for_each_node(world, [&](const NodeRef& n) {
    if (n.moving) poses.push_back(node_pose(world, n));
  });
  f.poses.resize(static_cast<Eigen::Index>(poses.size()), 7);
  for (size_t i = 0; i < poses.size(); ++i) put_pose(poses[i], f.poses.row(static_cast<Eigen::Index>(i)));
  f.push_active = world.push_active();
  f.push_force_n = world.push_force_n();
  f.push_point_m = world.push_point_world_m();
  return f;
}

SceneFrame capture_frame(LocomotionEnv& env) {
  SceneFrame f = capture_frame(env.world());
  const Objective& o = env.task().objective();
  const double z = env.world().terrain_height(o.x_m, o.y_m);
  f.has_objective = true;
  f.objective = Eigen::Vector4d(o.x_m, o.y_m, std::isfinite(z) ? z : 0.0, o.theta_rad);
  f.push_count = env.push_count();
  return f;
}

}  // namespace cpgwalk::sim
