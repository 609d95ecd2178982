// A URDF tree reduced to rigid bodies joined by revolute joints: fixed joints are merged
// into their parent (masses, inertias and shapes combined), and every URDF link is kept
// as a named frame on the body it ended up in. Still no Bullet here.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "cpgwalk/sim/model/urdf_model.h"

namespace cpgwalk::sim {

struct RigidBody {
  std::string name;                  // the URDF link that starts this body
  int parent = -1;                   // index into ArticulatedModel::bodies; -1 for the base
  std::string joint_name;            // revolute joint to the parent (empty for the base)
  Eigen::Isometry3d joint_origin = Eigen::Isometry3d::Identity();  // body frame in parent body frame at q = 0
  Eigen::Vector3d axis_in_body = Eigen::Vector3d::UnitX();
  double lower_rad = 0.0, upper_rad = 0.0, effort_nm = 0.0, velocity_rad_s = 0.0;
  bool continuous = false;
  double mass_kg = 0.0;
  Eigen::Vector3d com_in_body_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_com_kgm2 = Eigen::Matrix3d::Zero();  // body axes
  std::vector<CollisionShape> collisions;  // shape frames in the body frame
  std::vector<std::string> merged_links;   // every URDF link folded into this body
};

/// Any URDF link, located on the body that carries it.
struct NamedFrame {
  std::string name;
  int body = 0;
  Eigen::Isometry3d pose_in_body = Eigen::Isometry3d::Identity();
};

struct ArticulatedModel {
  std::string name, source;
  std::vector<RigidBody> bodies;  // bodies[0] is the base; parents precede children
  std::vector<NamedFrame> frames;

  double total_mass_kg() const;
  int body_index(const std::string& body_name) const;              // -1 if absent
  int body_of_joint(const std::string& joint_name) const;          // -1 if absent
  const NamedFrame& frame(const std::string& name) const;          // throws ModelError
};

/// A revolute joint held at one angle: built as a fixed joint, its child merged into the
/// parent (iCub's neck and wrists; unlocked, an unlisted joint would hang limp).
struct LockedJoint {
  std::string joint;
  double angle_rad = 0.0;
};

/// A box replacing a link's collisions, in that link's frame.
struct CollisionBox {
  std::string link;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // full extents
  Eigen::Isometry3d pose_in_link = Eigen::Isometry3d::Identity();
};

/// A named frame that the URDF lacks (a contact sole, an IMU), fixed on a URDF link.
struct AddedFrame {
  std::string name;
  std::string parent;  // a URDF link
  Eigen::Isometry3d pose_in_parent = Eigen::Isometry3d::Identity();
};

/// What a robot file changes in its URDF's model (robot file sections [base], [lock],
/// [collision] and the table form of [frames]). The defaults change nothing, so a model
/// built without options is the URDF's, bit for bit.
struct ModelOptions {
  std::string source;  // the robot file, for messages
  /// The base body's new frame in the URDF root link's frame: every pose on body 0 is
  /// re-expressed in it once, here, so that nothing downstream knows (iCub's root_link
  /// is x backward; a half turn about z makes the base x forward).
  bool rebase = false;
  Eigen::Isometry3d base_in_root = Eigen::Isometry3d::Identity();
  std::vector<LockedJoint> locked;
  /// Links whose collisions (meshes and primitives) are replaced by these boxes, and links
  /// left without collisions. Every link with a <mesh> must be in one of the two.
  std::vector<CollisionBox> boxes;
  std::vector<std::string> drop_collisions;
  std::vector<AddedFrame> frames;
};

/// Merges fixed joints (and locked ones). Throws ModelError for unsupported joint types, a
/// moving body that ends up without mass, a mesh collision without a replacement, or an
/// option that names no link or joint of the URDF (naming the robot file's field).
ArticulatedModel build_articulated_model(const UrdfModel& urdf, const ModelOptions& options = {});

}  // namespace cpgwalk::sim
