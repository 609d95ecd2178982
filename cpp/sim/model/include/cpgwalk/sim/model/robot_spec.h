// What a robot file declares (robots/<name>.toml, docs/design/icub/README.md section 4.2):
// everything the code knows about one robot beyond its URDF, as plain data. The parser is
// robot_file.h; this header holds no parsing and no Bullet, so any wing may read a spec.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/leg_kinematics.h"
#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/sim/model/articulated_model.h"
#include "cpgwalk/sim/model/package_urdf.h"

namespace cpgwalk::sim {

/// One actuated joint, in the robot's vector order.
struct JointSpec {
  std::string name;   // the URDF joint
  int role = -1;      // its `Joint` role (the engine's vocabulary), -1 for none
  double kp_nm_per_rad = 0.0;   // stable-PD stiffness
  double kd_nms_per_rad = 0.0;  // stable-PD damping
};

/// A walk parameter whose default and bounds the robot sets (the others keep the engine's
/// shared table).
struct ParamOverride {
  std::string name;  // as in engine::param_table()
  double default_value = 0.0;
  double lower = 0.0;
  double upper = 0.0;
};

struct RobotSpec {
  std::string source;     // where it was read from, for messages
  std::string name;       // "coman"
  std::string gym_name;   // "Coman" in cpgwalk/Coman-Flat-v0
  std::string urdf_path;  // as written in the file: relative to `directory` unless absolute
  std::string directory;  // the robot file's directory ("" if parsed from text)
  /// Or the URDF comes from an installed package ([urdf] package, model, ...; urdf_path ""):
  /// the package as the file declares it (name "" for a path) and its model.
  UrdfPackage urdf_package;
  std::string urdf_model;  // "iCubErzelli02"
  std::string base_link;
  /// What the file changes in the URDF's model: [base] rotation, [lock], [collision] and
  /// the frames [frames] adds (the sole, IMU and torso frame names above may be theirs).
  ModelOptions model;
  std::string right_sole_frame, left_sole_frame, imu_frame, torso_frame;
  double default_kp_nm_per_rad = 0.0;  // [servo], for joints without their own
  double default_kd_nms_per_rad = 0.0;
  std::vector<JointSpec> joints;       // vector order; each with its gains resolved
  std::string right_leg_root, left_leg_root;  // joint names
  engine::LegGeometry leg_geometry;  // with [legs] ankle_order
  /// [legs.ground_probe]: where, in each sole frame (m), the terrain is probed to put the
  /// robot down on it; the grid spans the foot.
  std::vector<double> ground_probe_x_m, ground_probe_y_m;
  double fall_height_m = 0.0;
  double com_above_base_m = 0.0;
  /// Role space (index = `Joint`): the pose held outside the legs; unlisted roles 0.
  std::array<double, kJointCount> upper_body_pose_rad{};
  std::vector<ParamOverride> params;  // sorted by name (TOML tables are unordered)
  engine::CommandLimits command_limits;  // [engine.command_limits]

  /// The URDF's path: urdf_path joined to `directory` unless it is absolute; for a package
  /// source, the package's file under default_package_prefixes() (package_urdf.h), or
  /// RobotFileError naming the package, how to install it and where it was looked for.
  std::string resolved_urdf_path() const;
  /// Index of the joint named `joint` in `joints`, -1 if absent.
  int joint_index(const std::string& joint) const;
  /// Index in `joints` of the joint with `role`, -1 if none has it.
  int joint_with_role(int role) const;
};

}  // namespace cpgwalk::sim
