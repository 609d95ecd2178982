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

/// Merges fixed joints. Throws ModelError for unsupported joint types or a moving body
/// that ends up without mass.
ArticulatedModel build_articulated_model(const UrdfModel& urdf);

}  // namespace cpgwalk::sim
