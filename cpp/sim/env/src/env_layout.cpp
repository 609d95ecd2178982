#include "cpgwalk/sim/env/env_layout.h"

#include <algorithm>
#include <cmath>

#include "cpgwalk/sim/env/observation_terms.h"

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
  for (const ObservationTerm& term : observation_terms()) {
    const int offset = obs_offset(term.id), size = kObsTermSize[static_cast<int>(term.id)];
    const TermMirror& m = term.mirror;
    switch (m.kind) {
      case TermMirror::Kind::kJoints: joint_block(f, offset); break;
      case TermMirror::Kind::kSigned:
      case TermMirror::Kind::kSwap: {
        const int from = m.kind == TermMirror::Kind::kSwap ? obs_offset(m.partner) : offset;
        for (int i = 0; i < size; ++i) {
          f.source[offset + i] = from + i;
          f.sign[offset + i] = m.signs[i];
        }
        break;
      }
      case TermMirror::Kind::kAction:
        for (int i = 0; i < size; ++i) {
          f.source[offset + i] = offset + g.source[i];
          f.sign[offset + i] = g.sign[i];
        }
        break;
    }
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
  static const std::vector<LayoutBlock> b = [] {
    std::vector<LayoutBlock> blocks;
    for (const ObservationTerm& t : observation_terms()) {
      const bool uniform = std::all_of(t.scales.begin(), t.scales.end(), [&](double s) { return s == t.scales[0]; });
      blocks.push_back({t.name, obs_offset(t.id), kObsTermSize[static_cast<int>(t.id)], t.unit,
                        uniform ? t.scales[0] : std::nan(""), t.doc, t.scales});
    }
    return blocks;
  }();
  return b;
}

const std::vector<LayoutBlock>& action_blocks() {
  auto per_entry = [](std::vector<LayoutBlock> blocks) {
    for (LayoutBlock& b : blocks) {
      b.scales.assign(action_scales().begin() + b.offset, action_scales().begin() + b.offset + b.size);
    }
    return blocks;
  };
  static const std::vector<LayoutBlock> b = per_entry({
      {"step_length", act::kStepLength, 1, "m", action_scales()[act::kStepLength], "added to the steering command's w_x", {}},
      {"step_width", act::kStepWidth, 1, "m", action_scales()[act::kStepWidth], "added to w_y", {}},
      {"rotation", act::kRotation, 1, "rad", action_scales()[act::kRotation], "added to w_theta", {}},
      {"com_height", act::kComHeight, 1, "m", action_scales()[act::kComHeight], "added to the default COM height", {}},
      {"step_duration", act::kStepDuration, 1, "s", action_scales()[act::kStepDuration], "added to the nominal step duration", {}},
      {"pitch_kp", act::kPitchKp, 1, "rad/rad", action_scales()[act::kPitchKp], "added to the stabilizer pitch gain", {}},
      {"pitch_kd", act::kPitchKd, 1, "rad/(rad/s)", action_scales()[act::kPitchKd], "added to the pitch-rate gain", {}},
      {"roll_kp", act::kRollKp, 1, "rad/rad", action_scales()[act::kRollKp], "added to the roll gain", {}},
      {"roll_kd", act::kRollKd, 1, "rad/(rad/s)", action_scales()[act::kRollKd], "added to the roll-rate gain", {}},
      {"joint_residuals", act::kJointResiduals, kNumJoints, "rad", action_scales()[act::kJointResiduals],
       "joint-position residuals, low-pass filtered, added after IK", {}},
  });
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
