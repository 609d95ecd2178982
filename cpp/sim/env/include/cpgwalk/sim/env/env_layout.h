// The one definition of the learning environment's observation and action vectors:
// their blocks, units, scales, bounds, and the symmetry maps f(s) and g(a) as signed
// permutations. Python receives all of it through the bindings. The observation is a
// list of terms: their order and sizes here, everything else about each term (name,
// scales, noise, mirror, how it is read) in one row of observation_terms.cpp.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cpgwalk/engine/joint_layout.h"

namespace cpgwalk::sim {

/// A named run of consecutive entries of a vector.
struct LayoutBlock {
  std::string name;
  int offset = 0, size = 0;
  std::string unit;      // of the raw quantity
  /// entry = raw * scale (observations) / raw = entry * scale (actions), when every entry
  /// of the block shares it; NaN when they differ (the feet: force x 1, CoP x 10).
  double scale = 1.0;
  std::string doc;
  std::vector<double> scales;  // per entry (size entries)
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

/// Observation terms, in vector order. Entries are float32 in Python: raw quantities
/// times the term's scales, so that most are of order 1, clipped to kObservationClip.
/// Units, scales and meaning of each: its row in observation_terms.cpp.
enum class ObsTerm : int {
  kJointPos, kJointVel, kTorsoRollPitch, kGyro, kRightFoot, kLeftFoot, kObjective, kPhase,
  kState, kSupport, kPreviousAction,
  kCount
};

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

inline constexpr int kActionSize = act::kSize;

/// Entries per observation term, ObsTerm order.
inline constexpr std::array<int, static_cast<int>(ObsTerm::kCount)> kObsTermSize = {
    kNumJoints, kNumJoints, 2, 3, 3, 3, 3, 2, 5, 1, kActionSize};
/// First entry of a term (kCount: the observation size).
constexpr int obs_offset(ObsTerm term) {
  int offset = 0;
  for (int t = 0; t < static_cast<int>(term); ++t) offset += kObsTermSize[t];
  return offset;
}
inline constexpr int kObservationSize = obs_offset(ObsTerm::kCount);

/// The terms' offsets under short names, for code that reads single entries.
namespace obs {
inline constexpr int kJointPos = obs_offset(ObsTerm::kJointPos);
inline constexpr int kJointVel = obs_offset(ObsTerm::kJointVel);
inline constexpr int kTorsoRollPitch = obs_offset(ObsTerm::kTorsoRollPitch);
inline constexpr int kGyro = obs_offset(ObsTerm::kGyro);
inline constexpr int kRightFoot = obs_offset(ObsTerm::kRightFoot);
inline constexpr int kLeftFoot = obs_offset(ObsTerm::kLeftFoot);
inline constexpr int kObjective = obs_offset(ObsTerm::kObjective);
inline constexpr int kPhase = obs_offset(ObsTerm::kPhase);
inline constexpr int kState = obs_offset(ObsTerm::kState);
inline constexpr int kSupport = obs_offset(ObsTerm::kSupport);
inline constexpr int kPreviousAction = obs_offset(ObsTerm::kPreviousAction);
}  // namespace obs

/// Physical size of a full-scale (|a| = 1) action entry, `act` order.
const std::vector<double>& action_scales();
/// One block per observation term (from observation_terms()).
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
