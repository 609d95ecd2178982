// What a world looks like, for replays and viewers: a SceneDescription (every collision
// shape of the robot and the terrain, read once) and a SceneFrame per recorded instant
// (the poses of what moves). Nothing here changes the world.
//
// Shapes hang on nodes: a node is a rigid frame (a robot body, a terrain object) and each
// shape sits at a fixed pose in its node. Robot bodies, the tilting platform (kinematic)
// and the seesaw planks (dynamic) are moving nodes; the ground, its heightfields and the
// water are static. A frame holds one pose per moving node, in `moving_nodes` order.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace cpgwalk::sim {

class World;
class LocomotionEnv;

enum class SceneShapeType { kBox, kSphere, kCylinder, kCapsule, kPlane, kHeightfield };
/// What a node is. Terrain roles follow the Bullet body: static -> ground, kinematic ->
/// platform, dynamic -> seesaw, no contact response -> water.
enum class SceneRole { kRobot, kGround, kPlatform, kSeesaw, kWater };

const char* to_string(SceneShapeType t);
const char* to_string(SceneRole r);

struct SceneNode {
  std::string name;  // "robot/<body>" or "terrain/<role>_<k>", unique
  SceneRole role = SceneRole::kGround;
  bool moving = false;
  int body = -1;  // robot body index (robot nodes), else -1
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world, when described
};

struct SceneShape {
  std::string id;  // "<node name>/<k>", unique
  SceneShapeType type = SceneShapeType::kBox;
  int node = 0;  // index into SceneDescription::nodes
  Eigen::Isometry3d pose_in_node = Eigen::Isometry3d::Identity();
  /// Box: half extents. Sphere: (r, r, r). Cylinder and capsule (along z): (r, r, half
  /// length of the straight part). Plane (the shape's xy plane, normal +z): the half size
  /// of the square a viewer should draw (the plane itself is infinite).
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
  /// Heightfield only: nx * ny samples (node frame, row j * nx + i) and two triangles per
  /// cell, split along the same diagonal as Bullet's, counter-clockwise seen from above.
  int nx = 0, ny = 0;
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> vertices;
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;
  Eigen::Vector4f colour_rgba = Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f);  // a hint
};

struct SceneDescription {
  std::string scenario;  // "a".."d"
  std::vector<SceneNode> nodes;
  std::vector<SceneShape> shapes;
  std::vector<int> moving_nodes;  // indices into nodes; the row order of SceneFrame::poses
};

struct SceneFrame {
  double time_s = 0.0;  // world time (restarts with each episode)
  /// One row per moving node: position x, y, z (m, world), quaternion x, y, z, w.
  Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> poses;
  bool push_active = false;
  Eigen::Vector3d push_force_n = Eigen::Vector3d::Zero();  // of the last push, world
  Eigen::Vector3d push_point_m = Eigen::Vector3d::Zero();  // where it acts now, world
  /// Filled from a LocomotionEnv only: the objective (x, y, ground height below it, theta)
  /// and the number of pushes the env has started so far.
  bool has_objective = false;
  Eigen::Vector4d objective = Eigen::Vector4d::Zero();
  std::int64_t push_count = 0;
};

/// Every collision shape of the robot and the terrain, with the current poses.
SceneDescription describe_scene(const World& world);
/// The poses of the moving nodes of describe_scene(world) (same world, any time later).
SceneFrame capture_frame(const World& world);
/// As above, plus the env's objective and push count.
SceneFrame capture_frame(LocomotionEnv& env);

}  // namespace cpgwalk::sim
