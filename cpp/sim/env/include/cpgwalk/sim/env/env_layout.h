// The one definition of the learning environment's observation and action vectors:
// their blocks, units, scales, bounds, and the symmetry maps f(s) and g(a) as signed
// permutations. Python receives all of it through the bindings.
#pragma once

#include <string>
#include <vector>

#include "cpgwalk/engine/joint_layout.h"

namespace cpgwalk::sim {

/// A named run of consecutive entries of a vector.
struct LayoutBlock {
  std::string name;
  int offset = 0, size = 0;
  std::string unit;      // of the raw quantity
  double scale = 1.0;    // entry = raw * scale (observations) / raw = entry * scale (actions)
  std::string doc;
};

/// mirrored[i] = sign[i] * v[source[i]]; applying it twice is the identity.
struct SignedPermutation {
  std::string name;
  std::vector<int> source;
  std::vector<double> sign;
  template <typename Vec>
  Vec apply(const Vec& v) const {
    Vec out = v;
    for (std::size_t i = 0; i < source.size(); ++i) out[i] = sign[i] * v[source[i]];
    return out;
  }
};

/// Observation entries (float32 in Python). Raw quantities are multiplied by the block's
/// scale so that most entries are of order 1; the bound is the clip applied after scaling.
namespace obs {
inline constexpr int kJointPos = 0;                               // 23, rad
inline constexpr int kJointVel = kJointPos + kNumJoints;         // 23, rad/s * 0.1
inline constexpr int kTorsoRollPitch = kJointVel + kNumJoints;   // 2, rad (IMU)
inline constexpr int kGyro = kTorsoRollPitch + 2;                 // 3, rad/s * 0.25, waist frame
inline constexpr int kRightFoot = kGyro + 3;                      // 3: force/(m g), CoP x, y in sole frame * 10
inline constexpr int kLeftFoot = kRightFoot + 3;                  // 3
inline constexpr int kObjective = kLeftFoot + 3;                  // 3: x, y (m, robot frame, clipped to 5), theta (rad)
inline constexpr int kPhase = kObjective + 3;                     // 2: sin, cos of 2 pi * step phase
inline constexpr int kState = kPhase + 2;                         // 5: one-hot walking state
inline constexpr int kSupport = kState + 5;                       // 1: +1 left support, -1 right, 0 idle
inline constexpr int kPreviousAction = kSupport + 1;              // action size
}  // namespace obs

/// Action entries, each in [-1, 1] and scaled to a residual of the physical quantity.
namespace act {
inline constexpr int kStepLength = 0;   // m, added to the steering command's w_x
inline constexpr int kStepWidth = 1;    // m, w_y
inline constexpr int kRotation = 2;     // rad, w_theta
inline constexpr int kComHeight = 3;    // m, added to the engine's default COM height
inline constexpr int kStepDuration = 4; // s, added to the nominal step duration
inline constexpr int kPitchKp = 5;      // stabilizer gains, added to their defaults
inline constexpr int kPitchKd = 6;
inline constexpr int kRollKp = 7;
inline constexpr int kRollKd = 8;
inline constexpr int kJointResiduals = 9;  // 23, rad, low-pass filtered, added after IK
inline constexpr int kSize = kJointResiduals + kNumJoints;
}  // namespace act

inline constexpr int kObservationSize = obs::kPreviousAction + act::kSize;
inline constexpr int kActionSize = act::kSize;

/// Physical size of a full-scale (|a| = 1) action entry, `act` order.
const std::vector<double>& action_scales();
const std::vector<LayoutBlock>& observation_blocks();
const std::vector<LayoutBlock>& action_blocks();
/// Clip bound of every observation entry (after scaling).
inline constexpr double kObservationClip = 10.0;

/// The symmetries of the MDP: for now the sagittal mirror (left <-> right). A list, so
/// that losses over N symmetries (the generalized PSL) take them all.
struct Symmetry {
  SignedPermutation observation;  // f
  SignedPermutation action;       // g
};
const std::vector<Symmetry>& symmetries();

}  // namespace cpgwalk::sim
