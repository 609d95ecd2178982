// The CPG-ZMP walk engine: command filter, five-state machine, footstep planner, LIPM
// COM/ZMP oscillators fitted per step, swing-foot and arm oscillators, leg IK and the
// IMU stabilizer. Eigen only: it reads attitude and foot forces, and writes joint
// targets, so the same object can drive a simulated or a real COMAN.
//
// Frames: the "plan" frame is fixed to the ground where the engine was reset, x forward,
// z up; feet and COM references are given in it. A step's oscillators live in the frame
// of its support foot (origin at the sole centre, heading of the foot).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "cpgwalk/engine/footstep_planner.h"
#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/leg_kinematics.h"
#include "cpgwalk/engine/pfs.h"
#include "cpgwalk/engine/robot_model.h"
#include "cpgwalk/engine/stabilizer.h"
#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/engine/walk_state_machine.h"

namespace cpgwalk::engine {

using JointTargets = std::array<double, kJointCount>;

/// The engine's control period (s): 200 Hz. Controllers run it every
/// round(kUpdatePeriod_s / physics step) physics steps (sim::physics_steps_per_update).
constexpr double kUpdatePeriod_s = 0.005;
/// Longest control step update() accepts (s), ten nominal periods (50 ms): a step of 50 ms
/// is already a quarter of the shortest walking step, and beyond it the state machine would
/// skip whole phases (and a huge dt would loop over its timer for ever).
constexpr double kMaxUpdatePeriod_s = 10 * kUpdatePeriod_s;
/// Largest torso roll or pitch update() accepts (rad): Euler angles lie within it, so
/// anything larger is not an attitude.
constexpr double kMaxAttitude_rad = 3.141592653589793;

/// Capture-point step adjustment (opt-in; off by default, where the engine is the paper's):
/// during single support the swing foot's landing point moves by `gain` times the capture
/// point of the COM's deviation from the plan, estimated from the torso's tilt and tilt rate
/// (the body as an inverted pendulum of the COM height over the support ankle):
/// deviation h sin(tilt), its velocity h tilt rate, capture offset deviation + velocity /
/// omega0. Per axis at most `max_m`, and never inside the foot separation (the feet do
/// not cross: a push over the support foot is the next step's to catch). A gait's own
/// sway tilts the torso too (capture estimates of 0.02-0.04 m on COMAN's flat walk): a
/// capture point within `deadband_m` of the plan is ignored, and only the excess counts.
/// docs/design/step_adjustment.md.
struct StepAdjustment {
  double gain = 0.0;   // 1, in [0, kMaxStepAdjustmentGain]; 0: off
  double max_m = 0.0;  // m, per-axis bound of the offset, in [0, kMaxStepAdjustment_m]
  double deadband_m = 0.0;  // m, per axis, in [0, kMaxStepAdjustment_m]
  bool enabled() const { return gain > 0.0 && max_m > 0.0; }
};
inline constexpr double kMaxStepAdjustmentGain = 2.0;
inline constexpr double kMaxStepAdjustment_m = 0.5;

/// A StepAdjustment field out of its accepted range: `field` is null when none is.
struct StepAdjustmentViolation {
  const char* field = nullptr;  // "gain", "max_m" or "deadband_m"
  double value = 0.0;
  std::string range;            // the accepted range with its unit, e.g. "[0, 0.5] m"
  explicit operator bool() const { return field != nullptr; }
  /// "<field> = <value> is outside the accepted <range>"
  std::string message() const;
};
/// The first field of `sa` (in the order gain, max_m, deadband_m) outside its accepted
/// range, the one statement of these ranges (the engine, cpgwalk-gait's flags and the
/// policy export's reader all check through it). `bound_required`: max_m must be > 0, as
/// Python's settings require of a named adjustment; the engine itself accepts the default
/// StepAdjustment{} (all 0: off, without a bound).
StepAdjustmentViolation check_step_adjustment(const StepAdjustment& sa, bool bound_required = false);

/// Fixed facts about the robot and the engine's numerics (not tuned while walking).
struct EngineConfig {
  RobotModel robot;  // required: WalkEngine throws while its parameter table is unset
  double gravity_mps2 = 9.81;
  int com_harmonics = 6;          // N of the COM oscillators (4 lets the ZMP leave the sole at extreme commands)
  int fit_samples = 48;           // ZMP reference samples per step
  double idle_com_rate_per_s = 6.0;  // first-order return of the COM to the feet midpoint in Idle
  double command_filter_gain = 0.2;
  StepAdjustment step_adjustment;
};

/// What the engine reads each control step.
struct EngineInput {
  double dt_s = 0.0;
  TorsoAttitude attitude;
  double right_foot_force_n = 0.0;  // normal ground force on each sole (N)
  double left_foot_force_n = 0.0;
};

struct FootReference {
  Pose2 pose;       // plan frame
  double z_m = 0.0; // sole height above the ground plane
};

/// The trajectories of the step in progress: everything needed to replay or plot it.
struct StepPlan {
  Foot support_foot = Foot::kRight;
  Pose2 support, swing_start, swing_target;  // plan frame
  WalkCommand command;
  double duration_s = 0.0, single_support_begin_s = 0.0, single_support_end_s = 0.0;
  double omega0_rad_s = 0.0;
  PfsOscillator com_x, com_y;  // support-foot frame, t in [0, duration]
  PfsOscillator zmp_x, zmp_y;  // their LIPM ZMP
  std::array<ComFitProblem, 2> com_fit_problems;  // x, y: what com_x and com_y were fitted to
  PfsOscillator swing_x, swing_y, swing_z, swing_yaw;  // support frame, tau = t - single_support_begin
  PfsOscillator arm;           // shoulder pitch of the swing side (rad), tau as above
  /// Step adjustment (support frame, m): the landing point's offset from swing_target
  /// while single support lasts; folded into swing_target when it ends. Zero when off.
  Eigen::Vector2d swing_offset_m = Eigen::Vector2d::Zero();
  double waist_yaw_start_rad = 0.0, waist_yaw_end_rad = 0.0;  // relative to the support foot
  double fit_rms_zmp_error_m = 0.0;
  double fit_boundary_error_m = 0.0;
  int fit_iterations = 0;
};

struct EngineOutput {
  JointTargets joint_targets_rad{};
  WalkState state = WalkState::kIdle;
  Foot support_foot = Foot::kRight;
  double phase = 0.0;          // progress through the step, [0, 1)
  double step_time_s = 0.0;    // time since the step began
  long steps = 0;
  bool step_started = false;   // this update latched a new command
  bool early_touchdown = false;
  Eigen::Vector2d com_m = Eigen::Vector2d::Zero();  // plan frame
  Eigen::Vector2d com_velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_m = Eigen::Vector2d::Zero();  // the LIPM ZMP of the COM oscillators
  double waist_height_m = 0.0;
  double waist_yaw_rad = 0.0;
  FootReference right_foot, left_foot;
  StabilizerOutput stabilizer;
  Eigen::Vector2d step_adjustment_m = Eigen::Vector2d::Zero();  // the step's swing offset (support frame)
  bool ik_ok = true;            // both legs solved this update
  long ik_failures = 0;         // updates with a leg that could not be solved, since reset
  std::string last_ik_failure;  // e.g. "right leg: out of reach: ..."
};

class WalkEngine {
 public:
  /// Throws std::invalid_argument for a config without the robot's parameter table or
  /// with bad numerics.
  explicit WalkEngine(EngineConfig config);

  /// The target command; the engine filters it and latches it at each step start.
  /// Throws std::invalid_argument on non-finite components.
  void set_command(const WalkCommand& target) { filter_.set_target(target); }
  const WalkCommand& command_target() const { return filter_.target(); }
  const WalkCommand& command_filtered() const { return filter_.filtered(); }
  /// Keep stepping (true), or return to Idle at the end of the current step (false).
  void set_walking(bool walking) { walking_ = walking; }
  bool walking() const { return walking_; }

  WalkParameters& parameters() { return params_; }
  const WalkParameters& parameters() const { return params_; }
  const EngineConfig& config() const { return config_; }

  /// Idle, feet side by side at the origin of the plan frame, command filter at zero;
  /// the first step will stand on `first_support`.
  void reset(Foot first_support = Foot::kRight);
  /// One control step. Throws std::invalid_argument for dt outside (0, kMaxUpdatePeriod_s],
  /// roll or pitch beyond +-kMaxAttitude_rad, or a non-finite input.
  const EngineOutput& update(const EngineInput& input);
  const EngineOutput& output() const { return out_; }
  const StepPlan& step_plan() const { return plan_; }
  const WalkStateMachine& state_machine() const { return sm_; }

  /// Joint targets of the standing (Idle) pose of `config`'s robot for the given
  /// parameters (by default its table's defaults).
  static JointTargets standing_pose(const EngineConfig& config, const WalkParameters& params);
  static JointTargets standing_pose(const EngineConfig& config);

 private:
  void begin_step();
  void evaluate(double dt_s);
  void solve_joints(const TorsoAttitude& attitude);
  void adjust_step(const TorsoAttitude& attitude);
  void fold_swing_offset();
  Pose2& foot_pose(Foot f) { return f == Foot::kRight ? right_pose_ : left_pose_; }
  PhaseShares shares() const;

  EngineConfig config_;
  WalkParameters params_;
  CommandFilter filter_;
  WalkStateMachine sm_;
  bool walking_ = false;
  StepPlan plan_;
  bool have_plan_ = false;
  Pose2 right_pose_, left_pose_;  // where each foot stands (plan frame)
  Eigen::Vector2d com_ = Eigen::Vector2d::Zero(), com_vel_ = Eigen::Vector2d::Zero();
  // Warm starts of the COM fits, per axis and per support foot (the lateral fit flips sign).
  PfsOscillator warm_[2][2];
  bool warm_valid_[2][2] = {{false, false}, {false, false}};
  LegAngles last_right_{}, last_left_{};
  EngineOutput out_;
};

}  // namespace cpgwalk::engine
