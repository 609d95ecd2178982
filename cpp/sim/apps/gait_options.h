// Command-line options of cpgwalk-gait: parsing and validation only. Everything a user
// can get wrong on the command line is caught here, before any world is built, and
// reported as a UsageError (exit code 2).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/model/robot_spec.h"
#include "cpgwalk/sim/physics/physics_settings.h"

namespace cpgwalk::apps {

/// A bad command line or input file: the message is for the user, the exit code is 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GaitOptions {
  /// --robot: a robot name (its file in robot_directories()) or a robot file's path.
  std::string robot = "coman";
  /// The robot's spec, read and checked by the parser (the world's and the engine's robot).
  std::shared_ptr<const sim::RobotSpec> robot_spec;
  std::string scenario = "a";
  std::uint64_t seed = 0;
  // Constant command, robot frame (ignored when a schedule is given).
  double vx_mps = 0.0, vy_mps = 0.0, vtheta_rad_s = 0.0;
  /// Total simulated time (s), standing phase included (like `cpgwalk demo --seconds`).
  double seconds = 10.0;
  double step_duration_s = 0.0;   // set to WalkCommand{}.duration_s by the parser
  double physics_dt_s = 0.0;      // set to the preset's time step by the parser
  std::string physics_preset = sim::kDefaultPhysicsPreset;  // --physics: a named PhysicsSettings
  int solver_iterations = 0;      // set to the preset's by the parser
  double stand_seconds = 1.0;     // standing (engine Idle) before walking starts
  double noise = 0.0;             // observation-noise half-width, fraction
  std::vector<std::pair<std::string, double>> params;  // --param name=value, in order
  std::string schedule_path, model_path, summary_path, csv_path;
  /// --policy: a plain-text MLP export; the episode then runs the learning environment
  /// (objectives, residual actions) under that policy instead of a command.
  std::string policy_path;
  double push_force_n = 0.0;      // --push, with --policy: every 4 s for 25 ms
  /// --step-adjustment-gain/-max-m/-deadband-m: the engine's step adjustment, off (gain 0)
  /// by default, its bound and deadband those of `cpgwalk evaluate` and `play`. With
  /// --policy and none of the three flags: the one the policy was trained with.
  engine::StepAdjustment step_adjustment{0.0, 0.08, 0.03};
  int csv_every = 1;              // write every k-th engine update
  double progress_every_s = 5.0;  // sim seconds between progress lines
  bool quiet = false;
  bool help = false;
};

/// Parses argv[1..]. Throws UsageError naming the flag for: an unknown flag, a missing
/// or non-numeric value, a value out of range (velocities against the engine's command
/// limits at the chosen step duration, walk parameters against their table), an unknown
/// scenario, or conflicting flags. With --help, returns at once with `help` set.
GaitOptions parse_gait_options(const std::vector<std::string>& args);

/// The --help text (flags, schedule format, fall rule, outputs, exit codes).
std::string gait_usage();

/// The physics the options select: the preset with --physics-dt and --iterations applied.
sim::PhysicsSettings gait_physics(const GaitOptions& o);

/// Empty if (vx, vy, vtheta) is a command the engine accepts at `step_duration_s`;
/// otherwise a message naming the component (as `vx`, `vy` or `vtheta`) and its allowed
/// range in the same units. Shared by the flags and the schedule file; `limits` are the
/// robot's (RobotSpec::command_limits).
std::string velocity_violation(double vx_mps, double vy_mps, double vtheta_rad_s,
                               double step_duration_s, const engine::CommandLimits& limits);

}  // namespace cpgwalk::apps
