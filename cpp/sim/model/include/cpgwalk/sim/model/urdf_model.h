// A URDF file read into plain structs (no Bullet). Parsing errors name the file and
// the element at fault.
#pragma once

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

namespace cpgwalk::sim {

/// Raised for a missing, unreadable or malformed model file.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ShapeType { kBox, kSphere, kCylinder, kCapsule };

/// A collision primitive. `origin` is the shape frame in its link frame (m).
struct CollisionShape {
  ShapeType type = ShapeType::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // full extents, boxes only
  double radius_m = 0.0;                                 // sphere, cylinder, capsule
  double length_m = 0.0;                                 // cylinder, capsule (along z)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

/// A <mesh> collision, recorded but never simulated: the model builder refuses it unless
/// the robot file replaces the link's collisions (ModelOptions), since Bullet handles
/// moving triangle meshes poorly (docs/design/icub/README.md section 2.7).
struct MeshCollision {
  std::string filename;  // as written (package://...)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

struct UrdfLink {
  std::string name;
  bool has_inertial = false;
  double mass_kg = 0.0;
  Eigen::Isometry3d inertial_origin = Eigen::Isometry3d::Identity();  // in link frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about COM, inertial axes
  std::vector<CollisionShape> collisions;
  std::vector<MeshCollision> meshes;
};

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic, kFloating, kPlanar };

struct UrdfJoint {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent, child;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in child frame (fixed: may be zero)
  double lower_rad = 0.0, upper_rad = 0.0;
  double effort_nm = 0.0, velocity_rad_s = 0.0;
  bool has_limits = false;
};

struct UrdfModel {
  std::string name;
  std::string source;  // file path, for messages
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;

  const UrdfLink* find_link(const std::string& name) const;
  /// Name of the one link that is no joint's child; throws ModelError otherwise.
  std::string root_link() const;
};

/// Reads and validates a URDF file. Throws ModelError("<file>: <element>: <problem>").
UrdfModel parse_urdf_file(const std::string& path);
/// Same for a URDF held in memory; `source` names it in messages.
UrdfModel parse_urdf_string(const std::string& xml, const std::string& source);

/// Rotation from URDF roll-pitch-yaw (fixed axes X, then Y, then Z).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy);

}  // namespace cpgwalk::sim
