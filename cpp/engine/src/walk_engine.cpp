#include "cpgwalk/engine/walk_engine.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cpgwalk::engine {
namespace {

double side_sign(Foot f) { return f == Foot::kLeft ? 1.0 : -1.0; }
Foot other(Foot f) { return f == Foot::kLeft ? Foot::kRight : Foot::kLeft; }

/// A PFS S-curve from a to b over tau in [0, T]: a + (b - a) (1 - cos(pi tau / T)) / 2.
PfsOscillator s_curve(double a, double b, double duration_s) {
  return PfsOscillator(M_PI / duration_s, {{0.5 * (a + b), M_PI / 2}, {0.5 * (b - a), -M_PI / 2}});
}

/// Piecewise-linear ZMP reference of one step in the support frame: from the midpoint of
/// the feet at the step start onto the support foot during Init Single Support, held
/// there through single support and Init Double Support, then on to the next midpoint.
double zmp_reference(double t, double t_on, double t_off, double t_end, double from, double at, double to) {
  if (t < t_on) return from + (at - from) * t / t_on;
  if (t < t_off || t_end <= t_off) return at;
  return at + (to - at) * (t - t_off) / (t_end - t_off);
}

/// The robot's pose outside the legs (`Joint` order), legs zero: the IK fills them.
JointTargets upper_body(const RobotModel& robot) {
  JointTargets q = robot.upper_body_pose;
  for (int i = 0; i < kLegJointCount; ++i) q[kRightLegFirst + i] = q[kLeftLegFirst + i] = 0.0;
  return q;
}

}  // namespace

void check_joint_signs(const RobotModel& robot) {
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double s = robot.joint_sign[j];
    // Exactly: a sign is a direction, and only +-1 keep the role angles bit for bit.
    if (s != 1.0 && s != -1.0) {
      throw std::invalid_argument("engine config: robot.joint_sign[" + std::string(kJointNames[j]) + "] = " +
                                  std::to_string(s) + ", must be +1 or -1");
    }
  }
}

void check_leg_limits(const RobotModel& robot) {
  static const char* names[] = {"HipSag", "HipLat", "HipYaw", "KneeSag", "AnkLat", "AnkSag"};
  for (int side : {-1, 1}) {
    const LegLimits& l = robot.leg_limits.of_side(side);
    if (l.is_set()) continue;
    for (int i = 0; i < kLegJointCount; ++i) {  // name the first joint that is not
      if (!(l.lower[i] <= l.upper[i])) {  // false for a NaN bound too
        throw std::invalid_argument("engine config: robot.leg_limits." + std::string(side < 0 ? "right" : "left") +
                                    " " + names[i] + " [" + std::to_string(l.lower[i]) + ", " +
                                    std::to_string(l.upper[i]) + "] is not set or not lower <= upper");
      }
    }
  }
}

std::string StepAdjustmentViolation::message() const {
  std::ostringstream msg;
  msg << field << " = " << value << " is outside the accepted " << range;
  return msg.str();
}

StepAdjustmentViolation check_step_adjustment(const StepAdjustment& sa, bool bound_required) {
  struct Field {
    const char* name;
    double value, upper;
    bool lower_open;  // (0, upper] rather than [0, upper]
    const char* unit;
  };
  const Field fields[] = {{"gain", sa.gain, kMaxStepAdjustmentGain, false, ""},
                          {"max_m", sa.max_m, kMaxStepAdjustment_m, bound_required, " m"},
                          {"deadband_m", sa.deadband_m, kMaxStepAdjustment_m, false, " m"}};
  for (const Field& f : fields) {
    // Written so that NaN fails too.
    const bool above_lower = f.lower_open ? f.value > 0.0 : f.value >= 0.0;
    if (above_lower && f.value <= f.upper) continue;
    std::ostringstream range;
    range << (f.lower_open ? "(" : "[") << 0 << ", " << f.upper << "]" << f.unit;
    return {f.name, f.value, range.str()};
  }
  return {};
}

WalkEngine::WalkEngine(EngineConfig config)
    : config_(config), params_(config.robot.params), filter_(config.command_filter_gain, config.robot.command_limits) {
  if (!std::isfinite(config_.robot.com_above_waist_m)) {
    throw std::invalid_argument("engine config: robot.com_above_waist_m is not set");
  }
  if (!config_.robot.legs.is_set()) throw std::invalid_argument("engine config: robot.legs is not set");
  check_joint_signs(config_.robot);
  check_leg_limits(config_.robot);
  if (config_.com_harmonics < 1 || config_.fit_samples < 8) {
    throw std::invalid_argument("engine config: com_harmonics >= 1 and fit_samples >= 8 required");
  }
  if (const StepAdjustmentViolation bad = check_step_adjustment(config_.step_adjustment)) {
    throw std::invalid_argument("engine config: step_adjustment " + bad.message());
  }
  reset();
}

PhaseShares WalkEngine::shares() const {
  const double third = params_[Param::kDoubleSupportRatio] / 3.0;
  return {third, third, third};
}

void WalkEngine::reset(Foot first_support) {
  filter_.reset(WalkCommand{0.0, 0.0, WalkCommand{}.step_height_m, 0.0, WalkCommand{}.duration_s});
  sm_ = WalkStateMachine(shares());
  sm_.set_first_support(first_support);
  walking_ = false;
  const double half = 0.5 * params_[Param::kFootSeparation];
  right_pose_ = {0.0, -half, 0.0};
  left_pose_ = {0.0, half, 0.0};
  com_.setZero();
  com_vel_.setZero();
  have_plan_ = false;
  plan_ = StepPlan{};
  for (auto& axis : warm_valid_) axis[0] = axis[1] = false;
  out_ = EngineOutput{};
  // Start the IK fallback at zero legs; solve_joints below fills in the standing pose, or
  // reports why it cannot (an unreachable geometry/parameter combination).
  last_right_.fill(0.0);
  last_left_.fill(0.0);
  evaluate(0.0);
  solve_joints(TorsoAttitude{0.0, params_[Param::kTorsoPitch]});  // no correction
}

JointTargets WalkEngine::standing_pose(const EngineConfig& config) {
  return standing_pose(config, WalkParameters(config.robot.params));
}

JointTargets WalkEngine::standing_pose(const EngineConfig& config, const WalkParameters& params) {
  check_joint_signs(config.robot);
  check_leg_limits(config.robot);
  JointTargets q = upper_body(config.robot);
  const double half = 0.5 * params[Param::kFootSeparation];
  const double waist_z = params[Param::kComHeight] - config.robot.com_above_waist_m;
  const Eigen::Isometry3d waist =
      Eigen::Translation3d(0, 0, waist_z) *
      Eigen::AngleAxisd(params[Param::kTorsoPitch], Eigen::Vector3d::UnitY());
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    const Eigen::Isometry3d sole(Eigen::Translation3d(0, side_sign(f) * half, 0));
    const int side = static_cast<int>(side_sign(f));
    const IkResult ik = solve_leg_ik(waist.inverse() * sole, side, config.robot.legs, config.robot.leg_limits.of_side(side));
    if (!ik.ok) throw std::invalid_argument("standing pose unreachable: " + ik.failure);
    const int first = f == Foot::kRight ? kRightLegFirst : kLeftLegFirst;
    for (int i = 0; i < kLegJointCount; ++i) q[first + i] = ik.angles[i];
  }
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] *= config.robot.joint_sign[j];  // role -> joint
  return q;
}

void WalkEngine::begin_step() {
  const WalkCommand cmd = filter_.advance();
  StepPlan p;
  p.support_foot = sm_.support_foot();
  p.support = foot_pose(p.support_foot);
  p.swing_start = foot_pose(other(p.support_foot));
  p.command = cmd;
  p.swing_target = plan_footstep(p.support, p.support_foot, cmd, params_[Param::kFootSeparation]);
  const PhaseShares& sh = sm_.phase_shares();
  p.duration_s = sm_.step_duration_s();
  p.single_support_begin_s = sh.init_single_support * p.duration_s;
  p.single_support_end_s = (1.0 - sh.init_double_support - sh.double_support) * p.duration_s;
  p.omega0_rad_s = std::sqrt(config_.gravity_mps2 / params_[Param::kComHeight]);

  // Everything below in the support-foot frame.
  const Pose2 to_support = p.support.inverse();
  const Eigen::Vector2d c0 = to_support.transform(com_);
  const Eigen::Vector2d v0 = to_support.rotate(com_vel_);
  const Pose2 start_mid = to_support.compose(midpoint(p.support, p.swing_start));
  const Pose2 end_mid = to_support.compose(midpoint(p.support, p.swing_target));
  const double swing_side = -side_sign(p.support_foot);  // +1: swing foot on the left
  const Eigen::Vector2d zmp_at(0.0, swing_side * params_[Param::kZmpInset]);

  const int m = config_.fit_samples;
  const double t_off = p.single_support_end_s + sh.init_double_support * p.duration_s;
  const int side = p.support_foot == Foot::kLeft ? 1 : 0;
  double rms = 0.0, boundary = 0.0;
  int iterations = 0;
  for (int axis = 0; axis < 2; ++axis) {
    ComFitProblem& prob = p.com_fit_problems[axis];
    prob.omega0_rad_s = p.omega0_rad_s;
    prob.beta_rad_s = M_PI / p.duration_s;
    prob.harmonics = config_.com_harmonics;
    prob.sample_times_s.resize(m);
    prob.zmp_reference_m.resize(m);
    const double from = axis == 0 ? start_mid.x_m : start_mid.y_m;
    const double to = axis == 0 ? end_mid.x_m : end_mid.y_m;
    for (int i = 0; i < m; ++i) {
      const double t = (i + 0.5) * p.duration_s / m;
      prob.sample_times_s[i] = t;
      prob.zmp_reference_m[i] =
          zmp_reference(t, p.single_support_begin_s, t_off, p.duration_s, from, zmp_at[axis], to);
    }
    prob.start_position_m = c0[axis];
    prob.start_velocity_mps = v0[axis];
    prob.end_position_m = to;
    const ComFitResult fit = fit_com(prob, warm_valid_[axis][side] ? &warm_[axis][side] : nullptr);
    warm_[axis][side] = fit.com;
    warm_valid_[axis][side] = true;
    (axis == 0 ? p.com_x : p.com_y) = fit.com;
    rms = std::fmax(rms, fit.rms_zmp_error_m);
    boundary = std::fmax(boundary, fit.boundary_error_m);
    iterations += fit.iterations;
  }
  p.zmp_x = p.com_x.lipm_zmp(p.omega0_rad_s);
  p.zmp_y = p.com_y.lipm_zmp(p.omega0_rad_s);
  p.fit_rms_zmp_error_m = rms;
  p.fit_boundary_error_m = boundary;
  p.fit_iterations = iterations;

  // Swing foot: S-curves in x, y and yaw; a lift-and-land arc in z.
  const Pose2 start = to_support.compose(p.swing_start);
  const Pose2 target = to_support.compose(p.swing_target);
  const double t_ss = p.single_support_end_s - p.single_support_begin_s;
  p.swing_x = s_curve(start.x_m, target.x_m, t_ss);
  p.swing_y = s_curve(start.y_m, target.y_m, t_ss);
  p.swing_yaw = s_curve(start.yaw_rad, start.yaw_rad + std::remainder(target.yaw_rad - start.yaw_rad, 2 * M_PI), t_ss);
  const double h = cmd.step_height_m;
  p.swing_z = PfsOscillator(M_PI / t_ss, {{0.0, 0.0}, {h, 0.0}, {h * params_[Param::kSwingLandingSoftening], 0.0}});
  // Arm swing: the swing side's shoulder pitch follows its foot, backwards as it goes forward.
  const double k_arm = params_[Param::kArmSwing] * 0.5;
  p.arm = s_curve(k_arm * start.x_m, k_arm * target.x_m, t_ss);
  p.waist_yaw_start_rad = start_mid.yaw_rad;
  p.waist_yaw_end_rad = end_mid.yaw_rad;
  plan_ = p;
  have_plan_ = true;
}

void WalkEngine::evaluate(double dt_s) {
  out_.state = sm_.state();
  out_.support_foot = sm_.support_foot();
  out_.phase = sm_.step_phase();
  out_.step_time_s = sm_.step_time_s();
  out_.steps = sm_.steps_started();
  out_.waist_height_m = params_[Param::kComHeight] - config_.robot.com_above_waist_m;

  if (sm_.state() == WalkState::kIdle || !have_plan_) {
    // Standing: the COM settles over the midpoint of the feet.
    const Pose2 mid = midpoint(right_pose_, left_pose_);
    const Eigen::Vector2d prev = com_;
    const double a = dt_s > 0 ? 1.0 - std::exp(-config_.idle_com_rate_per_s * dt_s) : 1.0;
    com_ += a * (mid.position() - com_);
    com_vel_ = dt_s > 0 ? Eigen::Vector2d((com_ - prev) / dt_s) : Eigen::Vector2d::Zero();
    out_.com_m = com_;
    out_.com_velocity_mps = com_vel_;
    out_.zmp_m = com_;
    out_.waist_yaw_rad = mid.yaw_rad;
    out_.right_foot = {right_pose_, 0.0};
    out_.left_foot = {left_pose_, 0.0};
    return;
  }

  const StepPlan& p = plan_;
  const double t = std::fmin(out_.step_time_s, p.duration_s);
  const Eigen::Vector2d c_local(p.com_x.value(t), p.com_y.value(t));
  const Eigen::Vector2d v_local(p.com_x.derivative(t), p.com_y.derivative(t));
  const Eigen::Vector2d zmp_local(p.zmp_x.value(t), p.zmp_y.value(t));
  com_ = p.support.transform(c_local);
  com_vel_ = p.support.rotate(v_local);
  out_.com_m = com_;
  out_.com_velocity_mps = com_vel_;
  out_.zmp_m = p.support.transform(zmp_local);
  const double u = 0.5 * (1.0 - std::cos(M_PI * t / p.duration_s));
  out_.waist_yaw_rad = std::remainder(
      p.support.yaw_rad + p.waist_yaw_start_rad + u * (p.waist_yaw_end_rad - p.waist_yaw_start_rad), 2 * M_PI);

  // Swing foot, support frame.
  Pose2 swing_local;
  double swing_z = 0.0;
  const double t_ss = p.single_support_end_s - p.single_support_begin_s;
  const WalkState s = sm_.state();
  if (s == WalkState::kInitSingleSupport) {
    swing_local = p.support.inverse().compose(p.swing_start);
  } else if (s == WalkState::kSingleSupport) {
    const double tau = std::fmin(sm_.time_in_state_s(), t_ss);
    swing_local = {p.swing_x.value(tau), p.swing_y.value(tau), p.swing_yaw.value(tau)};
    swing_z = p.swing_z.value(tau);
    if (config_.step_adjustment.enabled()) {
      // The offset blends in along the swing's own S-curve: none at lift-off, all at landing.
      const double u_swing = 0.5 * (1.0 - std::cos(M_PI * tau / t_ss));
      swing_local.x_m += u_swing * p.swing_offset_m.x();
      swing_local.y_m += u_swing * p.swing_offset_m.y();
    }
  } else {
    swing_local = p.support.inverse().compose(p.swing_target);
  }
  const Pose2 swing = p.support.compose(swing_local);
  const FootReference support_ref{p.support, 0.0}, swing_ref{swing, swing_z};
  out_.right_foot = p.support_foot == Foot::kRight ? support_ref : swing_ref;
  out_.left_foot = p.support_foot == Foot::kLeft ? support_ref : swing_ref;
}

void WalkEngine::adjust_step(const TorsoAttitude& a) {
  StepPlan& p = plan_;
  const double h = params_[Param::kComHeight];
  // The COM's deviation from the plan, in the waist's heading frame: leaning forward puts it
  // ahead, the left side up (roll > 0) puts it to the right.
  const double pitch_error = a.pitch_rad - params_[Param::kTorsoPitch];
  const Eigen::Vector2d deviation(h * std::sin(pitch_error), -h * std::sin(a.roll_rad));
  const Eigen::Vector2d velocity(h * a.pitch_rate_rad_s, -h * a.roll_rate_rad_s);
  const Pose2 heading_in_support{0.0, 0.0, std::remainder(out_.waist_yaw_rad - p.support.yaw_rad, 2 * M_PI)};
  const Eigen::Vector2d capture = heading_in_support.rotate(deviation + velocity / p.omega0_rad_s);
  const StepAdjustment& sa = config_.step_adjustment;
  Eigen::Vector2d offset;
  for (int axis = 0; axis < 2; ++axis) {
    const double excess = std::fmax(0.0, std::fabs(capture[axis]) - sa.deadband_m);
    offset[axis] = std::copysign(std::fmin(sa.gain * excess, sa.max_m), capture[axis]);
  }
  // Never closer to the support foot than the foot separation (the planner's rule).
  const Pose2 target = p.support.inverse().compose(p.swing_target);
  const double swing_side = -side_sign(p.support_foot);
  const double room_m = std::fmax(0.0, swing_side * target.y_m - params_[Param::kFootSeparation]);
  if (swing_side * offset.y() < -room_m) offset.y() = -swing_side * room_m;
  p.swing_offset_m = offset;
}

void WalkEngine::fold_swing_offset() {
  StepPlan& p = plan_;
  Pose2 target = p.support.inverse().compose(p.swing_target);
  target.x_m += p.swing_offset_m.x();
  target.y_m += p.swing_offset_m.y();
  p.swing_target = p.support.compose(target);
}

void WalkEngine::solve_joints(const TorsoAttitude& attitude) {
  JointTargets q = upper_body(config_.robot);
  const double yaw = out_.waist_yaw_rad;
  const Eigen::Vector2d hip_xy =
      out_.com_m + Eigen::Vector2d(std::cos(yaw), std::sin(yaw)) * params_[Param::kHipOffsetX];
  const Eigen::Isometry3d waist = Eigen::Translation3d(hip_xy.x(), hip_xy.y(), out_.waist_height_m) *
                                  Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(params_[Param::kTorsoPitch], Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d to_waist = waist.inverse();
  out_.ik_ok = true;
  for (Foot f : {Foot::kRight, Foot::kLeft}) {
    const FootReference& ref = f == Foot::kRight ? out_.right_foot : out_.left_foot;
    const Eigen::Isometry3d sole = Eigen::Translation3d(ref.pose.x_m, ref.pose.y_m, ref.z_m) *
                                   Eigen::AngleAxisd(ref.pose.yaw_rad, Eigen::Vector3d::UnitZ());
    const int side = static_cast<int>(side_sign(f));
    const IkResult ik = solve_leg_ik(to_waist * sole, side, config_.robot.legs, config_.robot.leg_limits.of_side(side));
    LegAngles& last = f == Foot::kRight ? last_right_ : last_left_;
    if (ik.ok) {
      last = ik.angles;
    } else {
      // Degrade gracefully: hold the last reachable solution of this leg.
      out_.ik_ok = false;
      out_.last_ik_failure = std::string(f == Foot::kRight ? "right" : "left") + " leg: " + ik.failure;
    }
    const int first = f == Foot::kRight ? kRightLegFirst : kLeftLegFirst;
    for (int i = 0; i < kLegJointCount; ++i) q[first + i] = last[i];
  }
  if (!out_.ik_ok) ++out_.ik_failures;

  // Arm swing: the swing side's shoulder follows its foot, the other side mirrors it.
  if (have_plan_ && sm_.state() != WalkState::kIdle) {
    const StepPlan& p = plan_;
    const double t_ss = p.single_support_end_s - p.single_support_begin_s;
    double tau = 0.0;
    if (sm_.state() == WalkState::kSingleSupport) tau = std::fmin(sm_.time_in_state_s(), t_ss);
    else if (sm_.state() != WalkState::kInitSingleSupport) tau = t_ss;
    const double a = p.arm.value(tau);
    const bool swing_left = p.support_foot == Foot::kRight;
    q[swing_left ? kLShSag : kRShSag] += a;
    q[swing_left ? kRShSag : kLShSag] -= a;
  }

  out_.stabilizer = stabilize(attitude, params_);
  for (int j = 0; j < kNumJoints; ++j) q[j] += out_.stabilizer.joint_offsets_rad[j];
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] *= config_.robot.joint_sign[j];  // role -> joint
  out_.joint_targets_rad = q;
}

const EngineOutput& WalkEngine::update(const EngineInput& in) {
  if (!(in.dt_s > 0.0 && in.dt_s <= kMaxUpdatePeriod_s)) {
    std::ostringstream msg;
    msg << "engine update: dt_s = " << in.dt_s << " is outside (0, " << kMaxUpdatePeriod_s << "] s";
    throw std::invalid_argument(msg.str());
  }
  const TorsoAttitude& a = in.attitude;
  if (!std::isfinite(a.roll_rad) || !std::isfinite(a.pitch_rad) || !std::isfinite(a.roll_rate_rad_s) ||
      !std::isfinite(a.pitch_rate_rad_s) || !std::isfinite(in.right_foot_force_n) ||
      !std::isfinite(in.left_foot_force_n)) {
    throw std::invalid_argument("engine update: non-finite attitude or foot force");
  }
  if (std::fabs(a.roll_rad) > kMaxAttitude_rad || std::fabs(a.pitch_rad) > kMaxAttitude_rad) {
    std::ostringstream msg;
    msg << "engine update: roll_rad = " << a.roll_rad << ", pitch_rad = " << a.pitch_rad
        << ": both must be in [-pi, pi] rad";
    throw std::invalid_argument(msg.str());
  }
  out_.step_started = false;
  out_.early_touchdown = false;

  // Closed loop: the swing foot touching down in the second half of its swing ends single
  // support at once, and the foot is planned to stay where it landed.
  if (sm_.state() == WalkState::kSingleSupport && have_plan_ &&
      sm_.time_in_state_s() > 0.5 * sm_.state_duration_s()) {
    const double swing_force = plan_.support_foot == Foot::kRight ? in.left_foot_force_n : in.right_foot_force_n;
    if (swing_force > params_[Param::kTouchdownForce]) {
      const FootReference& swing = plan_.support_foot == Foot::kRight ? out_.left_foot : out_.right_foot;
      plan_.swing_target = swing.pose;  // with the part of a step adjustment blended in so far
      sm_.touchdown();
      out_.early_touchdown = true;
    }
  }

  sm_.set_phase_shares(shares());
  const WalkState before = sm_.state();
  const bool started = sm_.update(in.dt_s, walking_, filter_.preview().duration_s);
  const bool adjusting = config_.step_adjustment.enabled() && have_plan_;
  if (adjusting && before == WalkState::kSingleSupport && sm_.state() != WalkState::kSingleSupport) {
    fold_swing_offset();  // single support ran its time: the foot lands with the whole offset
  }
  if (before != WalkState::kIdle && (started || sm_.state() == WalkState::kIdle) && have_plan_) {
    // The step just ended: its swing foot stands at its target now.
    foot_pose(other(plan_.support_foot)) = plan_.swing_target;
  }
  if (started) {
    begin_step();
    out_.step_started = true;
  }
  if (adjusting && sm_.state() == WalkState::kSingleSupport) adjust_step(a);
  out_.step_adjustment_m = plan_.swing_offset_m;
  evaluate(in.dt_s);
  solve_joints(a);
  return out_;
}

}  // namespace cpgwalk::engine
