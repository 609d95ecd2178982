#include "cpgwalk/sim/env/env_layout.h"

namespace cpgwalk::sim {
namespace {

void identity_block(SignedPermutation& p, int offset, int size) {
  for (int i = 0; i < size; ++i) {
    p.source[offset + i] = offset + i;
    p.sign[offset + i] = 1.0;
  }
}

void joint_block(SignedPermutation& p, int offset) {
  for (int i = 0; i < kNumJoints; ++i) {
    p.source[offset + i] = offset + kJointMirror.source[i];
    p.sign[offset + i] = kJointMirror.sign[i];
  }
}

SignedPermutation mirror_action() {
  SignedPermutation g{"sagittal mirror", std::vector<int>(kActionSize), std::vector<double>(kActionSize)};
  identity_block(g, 0, act::kJointResiduals);
  g.sign[act::kStepWidth] = -1.0;  // a step to the left mirrors to one to the right
  g.sign[act::kRotation] = -1.0;   // counter-clockwise mirrors to clockwise
  joint_block(g, act::kJointResiduals);
  return g;
}

SignedPermutation mirror_observation(const SignedPermutation& g) {
  SignedPermutation f{"sagittal mirror", std::vector<int>(kObservationSize), std::vector<double>(kObservationSize)};
  joint_block(f, obs::kJointPos);
  joint_block(f, obs::kJointVel);
  identity_block(f, obs::kTorsoRollPitch, 2);
  f.sign[obs::kTorsoRollPitch] = -1.0;  // roll flips, pitch stays
  identity_block(f, obs::kGyro, 3);
  f.sign[obs::kGyro + 0] = -1.0;  // angular velocity is axial: x and z flip, y stays
  f.sign[obs::kGyro + 2] = -1.0;
  for (int i = 0; i < 3; ++i) {  // the feet swap; CoP y flips
    f.source[obs::kRightFoot + i] = obs::kLeftFoot + i;
    f.source[obs::kLeftFoot + i] = obs::kRightFoot + i;
    f.sign[obs::kRightFoot + i] = f.sign[obs::kLeftFoot + i] = i == 2 ? -1.0 : 1.0;
  }
  identity_block(f, obs::kObjective, 3);
  f.sign[obs::kObjective + 1] = -1.0;
  f.sign[obs::kObjective + 2] = -1.0;
  // The phase is that of the current step; which foot supports is the separate support
  // entry, which flips (so Idle, phase 0 and no support, mirrors onto itself).
  identity_block(f, obs::kPhase, 2);
  identity_block(f, obs::kState, 5);
  identity_block(f, obs::kSupport, 1);
  f.sign[obs::kSupport] = -1.0;
  for (int i = 0; i < kActionSize; ++i) {
    f.source[obs::kPreviousAction + i] = obs::kPreviousAction + g.source[i];
    f.sign[obs::kPreviousAction + i] = g.sign[i];
  }
  return f;
}

}  // namespace

const std::vector<double>& action_scales() {
  static const std::vector<double> s = [] {
    std::vector<double> v(kActionSize, 0.0);
    v[act::kStepLength] = 0.03;
    v[act::kStepWidth] = 0.02;
    v[act::kRotation] = 0.15;
    v[act::kComHeight] = 0.03;
    v[act::kStepDuration] = 0.08;
    v[act::kPitchKp] = 0.5;
    v[act::kPitchKd] = 0.05;
    v[act::kRollKp] = 0.5;
    v[act::kRollKd] = 0.05;
    for (int j = 0; j < kNumJoints; ++j) v[act::kJointResiduals + j] = 0.15;
    return v;
  }();
  return s;
}

const std::vector<LayoutBlock>& observation_blocks() {
  static const std::vector<LayoutBlock> b = {
      {"joint_pos", obs::kJointPos, kNumJoints, "rad", 1.0, "measured joint angles, Joint order"},
      {"joint_vel", obs::kJointVel, kNumJoints, "rad/s", 0.1, "measured joint velocities"},
      {"torso_roll_pitch", obs::kTorsoRollPitch, 2, "rad", 1.0, "waist roll and pitch from the IMU"},
      {"gyro", obs::kGyro, 3, "rad/s", 0.25, "waist angular velocity, waist frame"},
      {"right_foot", obs::kRightFoot, 3, "1, m, m", 1.0, "normal force / (m g), CoP x and y in the sole frame x10"},
      {"left_foot", obs::kLeftFoot, 3, "1, m, m", 1.0, "as right_foot"},
      {"objective", obs::kObjective, 3, "m, m, rad", 1.0, "objective position (clipped to 5 m) and heading error, robot frame"},
      {"phase", obs::kPhase, 2, "1", 1.0, "sin and cos of 2 pi x the phase of the current step, 0 in Idle and at a step start"},
      {"state", obs::kState, 5, "1", 1.0, "one-hot walking state: Idle, InitSS, SS, InitDS, DS"},
      {"support", obs::kSupport, 1, "1", 1.0, "+1 left support, -1 right support, 0 idle"},
      {"previous_action", obs::kPreviousAction, kActionSize, "1", 1.0, "the action of the previous step, in [-1, 1]"},
  };
  return b;
}

const std::vector<LayoutBlock>& action_blocks() {
  static const std::vector<LayoutBlock> b = {
      {"step_length", act::kStepLength, 1, "m", action_scales()[act::kStepLength], "added to the steering command's w_x"},
      {"step_width", act::kStepWidth, 1, "m", action_scales()[act::kStepWidth], "added to w_y"},
      {"rotation", act::kRotation, 1, "rad", action_scales()[act::kRotation], "added to w_theta"},
      {"com_height", act::kComHeight, 1, "m", action_scales()[act::kComHeight], "added to the default COM height"},
      {"step_duration", act::kStepDuration, 1, "s", action_scales()[act::kStepDuration], "added to the nominal step duration"},
      {"pitch_kp", act::kPitchKp, 1, "rad/rad", action_scales()[act::kPitchKp], "added to the stabilizer pitch gain"},
      {"pitch_kd", act::kPitchKd, 1, "rad/(rad/s)", action_scales()[act::kPitchKd], "added to the pitch-rate gain"},
      {"roll_kp", act::kRollKp, 1, "rad/rad", action_scales()[act::kRollKp], "added to the roll gain"},
      {"roll_kd", act::kRollKd, 1, "rad/(rad/s)", action_scales()[act::kRollKd], "added to the roll-rate gain"},
      {"joint_residuals", act::kJointResiduals, kNumJoints, "rad", action_scales()[act::kJointResiduals],
       "joint-position residuals, low-pass filtered, added after IK"},
  };
  return b;
}

const std::vector<Symmetry>& symmetries() {
  static const std::vector<Symmetry> s = [] {
    const SignedPermutation g = mirror_action();
    return std::vector<Symmetry>{{mirror_observation(g), g}};
  }();
  return s;
}

}  // namespace cpgwalk::sim
