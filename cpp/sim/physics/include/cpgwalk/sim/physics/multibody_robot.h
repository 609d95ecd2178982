// An ArticulatedModel turned into a Bullet btMultiBody with a position servo and a limit
// constraint per joint, and the state readings every sensor is built from.
//
// The servo is a stable PD (stable_pd.h) computed here from the joint-space dynamics and
// applied as joint torques, so Bullet's solver only sees contacts and limits: an explicit
// PD cannot be damped enough for the light feet, and solver rows per joint would cost
// half of every step (docs/servo_history.md).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "cpgwalk/sim/model/articulated_model.h"
#include "cpgwalk/sim/physics/collision_groups.h"
#include "cpgwalk/sim/physics/physics_settings.h"
#include "cpgwalk/sim/physics/stable_pd.h"
#include "cpgwalk/sim/physics/tree_dynamics.h"

class btMultiBody;
class btMultiBodyConstraint;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointLimitConstraint;
class btMultiBodyLinkCollider;
class btCollisionShape;
class btCollisionObject;

namespace cpgwalk::sim {

class ServoRows;
class TreeMassFactor;

class MultiBodyRobot {
 public:
  struct Options {
    bool fixed_base = false;
    /// Actuated joints, in the order of every joint vector. Empty: the model's order.
    std::vector<std::string> joint_order;
    /// Joints whose bodies (and everything below them) belong to each leg group, so
    /// that self-collision is checked between the legs only.
    std::vector<std::string> right_leg_roots, left_leg_roots;
  };

  MultiBodyRobot(const ArticulatedModel& model, btMultiBodyDynamicsWorld& world,
                 const PhysicsSettings& settings, const Options& options);
  ~MultiBodyRobot();
  MultiBodyRobot(const MultiBodyRobot&) = delete;
  MultiBodyRobot& operator=(const MultiBodyRobot&) = delete;

  const ArticulatedModel& model() const { return model_; }
  int num_joints() const { return static_cast<int>(joint_body_.size()); }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  Eigen::VectorXd effort_limits_urdf() const;

  /// Places the base frame (the root link's frame, not its COM) and sets joint angles
  /// with zero velocities. Updates every collider.
  void reset(const Eigen::Isometry3d& base_in_world, const Eigen::VectorXd& q_rad);

  /// Servo command: targets are clamped to the joint limits.
  void set_targets(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& qd_rad_s);
  /// Servo stiffness kp (N m/rad) and damping kd (N m s/rad), per actuated joint.
  void set_gains(const Eigen::VectorXd& kp_nm_per_rad, const Eigen::VectorXd& kd_nms_per_rad);
  void set_effort_limits(const Eigen::VectorXd& effort_nm);
  const Eigen::VectorXd& target_positions() const { return target_q_; }

  /// Computes the servo torques for a step of `dt_s` seconds and applies them; the
  /// `contacts` (points that pushed on the ground last step) are predicted as fixed.
  void apply_servos(double dt_s, const std::vector<ContactPoint>& contacts);
  /// Actuated joints whose servo law Bullet's solver also enforces, for the contacts it
  /// really finds (ServoRows, physics/src/servo_rows.h); empty (the default): none.
  void set_solver_servo_joints(const std::vector<int>& joints);
  /// Those rows as Bullet's solver sees them (nullptr without any), for tests that set
  /// them up beside Bullet's own.
  btMultiBodyConstraint* solver_servo_rows();

  Eigen::VectorXd joint_positions() const;
  Eigen::VectorXd joint_velocities() const;
  /// Servo torques (N m) applied in the last step.
  const Eigen::VectorXd& joint_torques() const { return applied_torque_; }

  /// Pose of a body's frame (URDF link frame) in the world.
  Eigen::Isometry3d body_pose(int body) const;
  Eigen::Isometry3d frame_pose(const NamedFrame& frame) const {
    return body_pose(frame.body) * frame.pose_in_body;
  }
  Eigen::Vector3d base_com_velocity() const;      // m/s, world
  Eigen::Vector3d base_angular_velocity() const;  // rad/s, world
  /// Velocity (m/s, world) of a point fixed to the base, given in world coordinates.
  Eigen::Vector3d base_point_velocity(const Eigen::Vector3d& point_world) const;
  Eigen::Vector3d com_position() const;  // whole body, world
  /// Linear momentum (kg m/s, world) of the whole body.
  Eigen::Vector3d linear_momentum() const;

  /// Adds a force (N, world) at a world point on a body for the coming step.
  void add_force(int body, const Eigen::Vector3d& force_world, const Eigen::Vector3d& point_world);

  /// Body index of a collider of this robot, or -1.
  int body_of(const btCollisionObject* obj) const;
  bool state_is_finite() const;

  btMultiBody* multibody() { return mb_; }

 private:
  Eigen::Isometry3d com_frame_pose(int body) const;

  ArticulatedModel model_;
  btMultiBodyDynamicsWorld& world_;
  btMultiBody* mb_ = nullptr;
  std::vector<Eigen::Isometry3d> com_frame_in_body_;  // principal-axes COM frame per body
  std::vector<Eigen::Isometry3d> body_in_com_frame_;  // its inverse
  std::vector<btMultiBodyLinkCollider*> colliders_;   // per body
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<btMultiBodyJointLimitConstraint*> limits_;
  ServoRows* servo_rows_ = nullptr;
  std::vector<int> servo_row_tree_joint_;              // solver row -> tree joint
  /// PhysicsSettings::servo_rows_from_mass_matrix: the rows' velocity responses are
  /// columns of M^-1 (factored here each step), not Bullet's articulated pass per row.
  bool rows_from_mass_matrix_ = false;
  std::unique_ptr<TreeMassFactor> mass_factor_;
  std::vector<int> row_dof_;       // solver row -> its joint's tree dof
  Eigen::MatrixXd row_responses_;  // Bullet's 6 + links x rows: M^-1 of each unit joint
  std::vector<int> joint_body_;                        // actuated joint -> body
  std::vector<std::string> joint_names_;
  Eigen::VectorXd target_q_;                           // clamped, per actuated joint
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXd applied_torque_;                     // N m, per actuated joint

  // Servo: dynamics and command in tree order (body b >= 1 is tree joint b - 1); the
  // setters write targets, gains and effort limits there, each step reads the state.
  std::vector<Eigen::Vector3d> inertia_diag_;          // principal inertia per body
  std::vector<int> tree_joint_of_;                     // actuated joint -> tree joint
  Eigen::Vector3d gravity_mps2_;
  std::vector<TreeBody> tree_bodies_;
  TreeDynamics dynamics_;
  ServoCommand command_;
  StablePd servo_;
  /// Loads the current state into tree_bodies_ and command_ and evaluates dynamics_.
  void evaluate_dynamics();
  void to_tree_order(const Eigen::VectorXd& per_joint, Eigen::VectorXd* per_tree_joint) const;
};

}  // namespace cpgwalk::sim
