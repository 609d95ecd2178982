// The observation as a table of terms, in the way Isaac Lab declares observation terms:
// each row names a term and gives its scales, whether it is noisy, how it mirrors and
// how it is read. LocomotionEnv::observe loops over the table; the layout blocks and the
// mirror map f(s) (env_layout.h) are built from it.
//
// Adding a term: its size in kObsTermSize and its name in ObsTerm (env_layout.h), its row
// in observation_terms.cpp, and, if it reads something new, a field of ObservationInputs
// that LocomotionEnv fills.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/env/env_layout.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

/// Everything the terms read at one step, gathered once by the env.
struct ObservationInputs {
  const SensorReadings* sensors = nullptr;
  const engine::EngineOutput* engine = nullptr;
  const engine::TorsoAttitude* attitude = nullptr;  // the engine's own (noisy) reading
  Eigen::Vector3d gyro_waist_rad_s = Eigen::Vector3d::Zero();
  double weight_n = 1.0;                        // robot mass x gravity
  std::array<Eigen::Isometry3d, 2> world_to_sole;  // right, left
  /// Objective x, y (m, robot frame, clipped to the task's distance) and heading error (rad).
  Eigen::Vector3d objective = Eigen::Vector3d::Zero();
  const float* previous_action = nullptr;       // kActionSize entries
  /// The robot's joint signs (World::joint_signs()): joint readings times them are in role
  /// space, the space the joint mirror and the actions are in.
  const engine::JointSigns* joint_sign = nullptr;
};

/// How a term maps under the sagittal mirror (left <-> right).
struct TermMirror {
  enum class Kind {
    kSigned,   // each entry onto itself, times `signs`
    kJoints,   // a joint vector: the joint mirror (kJointMirror)
    kSwap,     // swaps with the term `partner` (same size), times `signs`
    kAction,   // an action vector: the action mirror g
  };
  Kind kind = Kind::kSigned;
  std::vector<double> signs;  // kSigned, kSwap: one per entry
  ObsTerm partner = ObsTerm::kCount;
};

struct ObservationTerm {
  ObsTerm id;
  std::string name;
  std::string unit;            // of the raw quantity
  std::vector<double> scales;  // per entry: entry = clip(scale * raw)
  /// Multiplied by the observation noise U[1 - n, 1 + n], a draw per entry (the other
  /// sensor readings carry the world's noise already).
  bool noisy = false;
  TermMirror mirror;
  std::string doc;
  /// Writes the term's raw values (kObsTermSize entries, zeroed before the call).
  void (*fill)(const ObservationInputs& in, double* raw) = nullptr;
};

/// The terms in ObsTerm order (checked when the table is built).
const std::vector<ObservationTerm>& observation_terms();

}  // namespace cpgwalk::sim
