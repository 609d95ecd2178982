#include "cpgwalk/sim/env/observation_terms.h"

#include <cmath>
#include <stdexcept>

namespace cpgwalk::sim {
namespace {

std::vector<double> same(ObsTerm t, double scale) {
  return std::vector<double>(static_cast<std::size_t>(kObsTermSize[static_cast<int>(t)]), scale);
}

TermMirror mirror(TermMirror::Kind kind, std::vector<double> signs = {}, ObsTerm partner = ObsTerm::kCount) {
  TermMirror m;
  m.kind = kind;
  m.signs = std::move(signs);
  m.partner = partner;
  return m;
}
TermMirror signed_mirror(std::vector<double> signs) { return mirror(TermMirror::Kind::kSigned, std::move(signs)); }
TermMirror identity_mirror(ObsTerm t) { return signed_mirror(same(t, 1.0)); }

/// Normal force / (m g), then CoP x and y in the sole frame (0 without contact).
void fill_foot(const ObservationInputs& in, const FootContact& foot, int side, double* raw) {
  raw[0] = foot.force_world_n.z() / in.weight_n;
  if (foot.in_contact) {
    const Eigen::Vector3d cop = in.world_to_sole[side] * foot.cop_world_m;
    raw[1] = cop.x();
    raw[2] = cop.y();
  }
}

std::vector<ObservationTerm> make_terms() {
  using K = TermMirror::Kind;
  // The CoP is of order 0.1 m, so x10; a foot's y flips under the mirror, as does the
  // objective's y and heading, the roll, and the gyro's x and z (an axial vector).
  std::vector<ObservationTerm> t = {
      {ObsTerm::kJointPos, "joint_pos", "rad", same(ObsTerm::kJointPos, 1.0), false, mirror(K::kJoints),
       "measured joint angles, Joint order",
       [](const ObservationInputs& in, double* raw) {
         for (int j = 0; j < kNumJoints; ++j) raw[j] = (*in.joint_sign)[j] * in.sensors->joint_pos_rad[j];
       }},
      {ObsTerm::kJointVel, "joint_vel", "rad/s", same(ObsTerm::kJointVel, 0.1), false, mirror(K::kJoints),
       "measured joint velocities",
       [](const ObservationInputs& in, double* raw) {
         for (int j = 0; j < kNumJoints; ++j) raw[j] = (*in.joint_sign)[j] * in.sensors->joint_vel_rad_s[j];
       }},
      {ObsTerm::kTorsoRollPitch, "torso_roll_pitch", "rad", same(ObsTerm::kTorsoRollPitch, 1.0), true,
       signed_mirror({-1.0, 1.0}), "waist roll and pitch from the IMU",
       [](const ObservationInputs& in, double* raw) {
         raw[0] = in.attitude->roll_rad;
         raw[1] = in.attitude->pitch_rad;
       }},
      {ObsTerm::kGyro, "gyro", "rad/s", same(ObsTerm::kGyro, 0.25), false, signed_mirror({-1.0, 1.0, -1.0}),
       "waist angular velocity, waist frame",
       [](const ObservationInputs& in, double* raw) {
         for (int i = 0; i < 3; ++i) raw[i] = in.gyro_waist_rad_s[i];
       }},
      {ObsTerm::kRightFoot, "right_foot", "1, m, m", {1.0, 10.0, 10.0}, false,
       mirror(K::kSwap, {1.0, 1.0, -1.0}, ObsTerm::kLeftFoot),
       "normal force / (m g), CoP x and y in the sole frame x10",
       [](const ObservationInputs& in, double* raw) { fill_foot(in, in.sensors->right_foot, 0, raw); }},
      {ObsTerm::kLeftFoot, "left_foot", "1, m, m", {1.0, 10.0, 10.0}, false,
       mirror(K::kSwap, {1.0, 1.0, -1.0}, ObsTerm::kRightFoot), "as right_foot",
       [](const ObservationInputs& in, double* raw) { fill_foot(in, in.sensors->left_foot, 1, raw); }},
      {ObsTerm::kObjective, "objective", "m, m, rad", same(ObsTerm::kObjective, 1.0), true,
       signed_mirror({1.0, -1.0, -1.0}),
       "objective position (clipped to 5 m) and heading error, robot frame",
       [](const ObservationInputs& in, double* raw) {
         for (int i = 0; i < 3; ++i) raw[i] = in.objective[i];
       }},
      // The phase is that of the current step; which foot supports is the separate support
      // term, which flips (so Idle, phase 0 and no support, mirrors onto itself).
      {ObsTerm::kPhase, "phase", "1", same(ObsTerm::kPhase, 1.0), false, identity_mirror(ObsTerm::kPhase),
       "sin and cos of 2 pi x the phase of the current step: 0 and 1 in Idle and at a step start",
       [](const ObservationInputs& in, double* raw) {
         raw[0] = std::sin(2 * M_PI * in.engine->phase);
         raw[1] = std::cos(2 * M_PI * in.engine->phase);
       }},
      {ObsTerm::kState, "state", "1", same(ObsTerm::kState, 1.0), false, identity_mirror(ObsTerm::kState),
       "one-hot walking state: Idle, InitSS, SS, InitDS, DS",
       [](const ObservationInputs& in, double* raw) { raw[static_cast<int>(in.engine->state)] = 1.0; }},
      {ObsTerm::kSupport, "support", "1", same(ObsTerm::kSupport, 1.0), false, signed_mirror({-1.0}),
       "+1 left support, -1 right support, 0 idle",
       [](const ObservationInputs& in, double* raw) {
         if (in.engine->state != engine::WalkState::kIdle) {
           raw[0] = in.engine->support_foot == engine::Foot::kLeft ? 1.0 : -1.0;
         }
       }},
      {ObsTerm::kPreviousAction, "previous_action", "1", same(ObsTerm::kPreviousAction, 1.0), false,
       mirror(K::kAction), "the action of the previous step, in [-1, 1]",
       [](const ObservationInputs& in, double* raw) {
         for (int i = 0; i < kActionSize; ++i) raw[i] = in.previous_action[i];
       }},
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const ObservationTerm& term = t[i];
    const int size = kObsTermSize[static_cast<int>(term.id)];
    const bool signs_ok = term.mirror.kind == TermMirror::Kind::kJoints ||
                          term.mirror.kind == TermMirror::Kind::kAction ||
                          static_cast<int>(term.mirror.signs.size()) == size;
    if (static_cast<int>(term.id) != static_cast<int>(i) || static_cast<int>(term.scales.size()) != size ||
        !signs_ok || !term.fill) {
      throw std::logic_error("observation term '" + term.name + "' is out of order or mis-sized");
    }
  }
  if (static_cast<int>(t.size()) != static_cast<int>(ObsTerm::kCount)) {
    throw std::logic_error("observation_terms: a term is missing");
  }
  return t;
}

}  // namespace

const std::vector<ObservationTerm>& observation_terms() {
  static const std::vector<ObservationTerm> terms = make_terms();
  return terms;
}

}  // namespace cpgwalk::sim
