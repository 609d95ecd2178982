// One simulated world: a Bullet multibody world with a robot in a scenario, stepped at
// the physics rate, with sensors and perturbations. Worlds share no state, so separate
// worlds may be stepped in separate threads.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cpgwalk/engine/robot_model.h"
#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/robot_spec.h"
#include "cpgwalk/sim/physics/multibody_robot.h"
#include "cpgwalk/sim/physics/physics_settings.h"
#include "cpgwalk/sim/terrain/scenario.h"

class btBroadphaseInterface;
class btCollisionWorld;
class btCollisionDispatcher;
class btDefaultCollisionConfiguration;
class btMultiBodyConstraintSolver;

namespace cpgwalk::sim {

struct WorldConfig {
  std::string scenario = "a";
  std::uint64_t seed = 0;
  std::string model_path;  // URDF file (required)
  PhysicsSettings physics;
  /// The robot the URDF is: joint order, leg roots, servo gains, frames, standing pose and
  /// fall height come from its spec, which must outlive the world. Null: a generic test
  /// model, joints in file order, placed at `base_position_m`.
  const RobotSpec* robot = &coman_robot();
  bool fixed_base = false;
  Eigen::Vector3d base_position_m = Eigen::Vector3d(0, 0, 1);
  /// Half-width of the multiplicative observation noise: readings are scaled by
  /// U[1 - noise, 1 + noise] when read with `noisy = true`. 0.1 means +-10 %.
  double observation_noise = 0.0;
};

struct FootContact {
  bool in_contact = false;
  Eigen::Vector3d force_world_n = Eigen::Vector3d::Zero();  // on the foot, from the ground
  Eigen::Vector3d cop_world_m = Eigen::Vector3d::Zero();    // centre of pressure
};

/// What Bullet's solver was given in the last step, for physics studies: each contact
/// point becomes three solver rows (normal and two friction directions), each with its own
/// articulated pass when the rows are set up.
struct ContactCounts {
  int manifolds = 0;          // persistent manifolds holding at least one point
  int foot_points = 0;        // robot foot vs environment
  int other_robot_points = 0; // any other robot body vs environment (water excluded)
  int self_points = 0;        // robot vs robot (the legs' self-collision)
  int environment_points = 0; // environment vs environment (the seesaws on the ground)
};

/// Everything a controller may read, in one snapshot.
struct SensorReadings {
  double time_s = 0.0;
  Eigen::VectorXd joint_pos_rad, joint_vel_rad_s, joint_torque_nm;
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();  // IMU frame in world
  Eigen::Vector3d imu_angular_velocity_rad_s = Eigen::Vector3d::Zero();  // IMU frame
  Eigen::Vector3d imu_linear_acceleration_mps2 = Eigen::Vector3d::Zero();  // proper accel, IMU frame
  FootContact right_foot, left_foot;
};

/// Ground truth of the base (the root link's frame), for rewards and tests.
struct BaseState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity_mps = Eigen::Vector3d::Zero();   // world frame
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();  // world frame
};

class World {
 public:
  explicit World(const WorldConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const WorldConfig& config() const { return config_; }
  double time_s() const { return time_s_; }
  double time_step_s() const { return config_.physics.time_step_s; }
  std::int64_t step_count() const { return steps_; }
  MultiBodyRobot& robot() { return *robot_; }
  const MultiBodyRobot& robot() const { return *robot_; }
  const Scenario& scenario() const { return *scenario_; }

  /// Puts the robot back at the scenario's start in its standing pose (a robot spec) or at
  /// `base_position_m` (test models) and restarts the clock. Terrain is kept.
  void reset_robot();

  /// Advances `n` physics steps. Stops early, and sets diverged(), if the state stops
  /// being finite. Returns the number of steps taken.
  int step(int n);
  bool diverged() const { return diverged_; }

  /// A force (N, world) applied at `point_in_torso_m` (torso frame) for `duration_s`,
  /// from the next step on. Replaces any push in progress.
  void push(const Eigen::Vector3d& force_world_n, double duration_s,
            const Eigen::Vector3d& point_in_torso_m);
  bool push_active() const { return push_steps_left_ > 0; }
  /// Force of the last push (N, world; zero before any) and where it acts now (world).
  const Eigen::Vector3d& push_force_n() const { return push_force_n_; }
  Eigen::Vector3d push_point_world_m() const { return robot_->frame_pose(torso_frame_) * push_point_in_torso_m_; }

  SensorReadings sensors(bool noisy = false);
  /// The robot's joint signs against their roles (`Joint` order), derived from the model
  /// this world simulates (derive_joint_signs): the engine that drives it needs them, and a
  /// joint vector read from it times them is in role space. All +1 for COMAN and for a
  /// world without a robot spec.
  const engine::JointSigns& joint_signs() const { return joint_signs_; }
  /// The legs' joint limits in role space, from the same model (derive_leg_limits): the
  /// IK of the engine that drives it keeps to them. Unset (NaN) without a robot spec.
  const engine::LegLimitsPair& leg_limits() const { return leg_limits_; }
  /// Where the IMU sits on the base link (COMAN: mounted on the Waist).
  const Eigen::Isometry3d& imu_in_base() const { return imu_frame_.pose_in_body; }
  BaseState base_state() const;
  bool touching_water();
  /// A robot body other than the feet touches the terrain.
  bool non_foot_contact();
  /// The contact points of the last step's manifolds, by kind (a diagnostic: not part of
  /// any observation).
  ContactCounts contact_counts() const;
  /// Bullet's collision world (pairs, manifolds), for diagnostics that count what the
  /// collision pipeline does (cpp/sim/bench/collision_census.h); never for stepping.
  btCollisionWorld& collision_world();

  /// Ground height (m) below a point, by a downward ray; NaN if there is none.
  double terrain_height(double x, double y) const;

 private:
  void scan_contacts();
  void place_robot_on_ground(double x, double y, double yaw, const Eigen::VectorXd& q);
  Eigen::Vector3d imu_velocity() const;

  WorldConfig config_;
  std::mt19937_64 rng_;
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> dynamics_;
  std::unique_ptr<Scenario> scenario_;
  std::unique_ptr<MultiBodyRobot> robot_;

  int right_foot_body_ = -1, left_foot_body_ = -1, torso_body_ = -1;
  engine::JointSigns joint_signs_ = engine::same_signs();
  engine::LegLimitsPair leg_limits_;
  Eigen::VectorXd nominal_pose_;  // the robot's standing pose, vector order
  NamedFrame imu_frame_, torso_frame_;
  double time_s_ = 0.0;
  std::int64_t steps_ = 0;
  bool diverged_ = false;

  Eigen::Vector3d push_force_n_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d push_point_in_torso_m_ = Eigen::Vector3d::Zero();
  int push_steps_left_ = 0;

  Eigen::Vector3d imu_prev_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_accel_world_ = Eigen::Vector3d::Zero();

  std::int64_t contacts_scanned_at_ = -1;
  FootContact right_contact_, left_contact_;
  bool water_contact_ = false, non_foot_contact_ = false;
  std::vector<ContactPoint> pushing_contacts_;  // robot points the ground pushed on last step
};

}  // namespace cpgwalk::sim
