// One learning environment: a robot (COMAN unless EnvConfig::robot says otherwise) in a
// scenario, the walk engine driven by residual
// actions, the walk-to-objective task, pushes and observation noise. Everything per
// step is here in C++; Python only wraps it.
//
// Rates: physics at PhysicsSettings::time_step_s (400 Hz), the walk engine every
// physics_steps_per_update() physics steps (200 Hz), the policy every
// `engine_updates_per_step` engine updates (50 Hz) by default.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/env/env_layout.h"
#include "cpgwalk/sim/env/objective_task.h"
#include "cpgwalk/sim/env/observation_terms.h"
#include "cpgwalk/sim/env/push_log.h"
#include "cpgwalk/sim/env/steering.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

struct EnvConfig {
  std::string scenario = "b";
  /// The robot (load_robot_file, robot_lookup.h), shared by the envs of a batch: it must
  /// stay alive as long as their worlds, hence shared. Null: COMAN (coman_robot()).
  std::shared_ptr<const RobotSpec> robot;
  /// The robot's URDF; empty: the one its robot file names (required for a null robot,
  /// whose compiled-in file has no folder to resolve it against).
  std::string model_path;
  PhysicsSettings physics;
  int engine_updates_per_step = 4;
  /// 0: derived from the physics time step (WalkControllerConfig).
  int physics_steps_per_update = 0;
  /// Episode time limit (s); 0: none (the learning setting). Testing uses 1000 s.
  double max_episode_s = 0.0;
  /// Pushes: every `push_interval_s` from the episode start, horizontal, random direction.
  double push_force_n = 0.0;
  double push_interval_s = 4.0;
  double push_duration_s = 0.025;
  /// Training variety (the defaults draw nothing, so an env without them is unchanged):
  /// each interval U[interval - jitter, interval + jitter] (jitter < interval), each
  /// magnitude U[fraction x push_force_n, push_force_n] (fraction in [0, 1]).
  double push_interval_jitter_s = 0.0;
  double push_force_min_fraction = 1.0;
  /// A fall within this time of a push's start is counted as that push's (push_falls()).
  double push_fall_window_s = 2.0;
  /// Keep a PushEvent of every push (take_push_events()): evaluation's forensics.
  bool record_pushes = false;
  /// Multiplicative observation noise U[1 - n, 1 + n], drawn every step for every
  /// sensor-derived observation (and the engine's own sensor readings).
  double observation_noise = 0.0;
  double residual_cutoff_hz = 4.0;
  /// The engine's capture-point step adjustment (engine::StepAdjustment); off by default.
  engine::StepAdjustment step_adjustment;
  /// Nominal step duration (s) the steering command uses; the action adds to it.
  double nominal_step_duration_s = 0.3;
  TaskConfig task;
  SteeringGains steering;
  FallRule fall;
};

struct StepInfo {
  FallReason fall = FallReason::kNone;
  int conquered = 0;        // objectives conquered so far in the episode
  double episode_s = 0.0;   // simulated time since reset
  bool pushed = false;      // a push started during this step
  double since_push_s = -1; // time since the last push started (s); -1: none yet this episode
};

class LocomotionEnv {
 public:
  /// Throws std::invalid_argument (bad values) or ModelError (bad model file).
  LocomotionEnv(const EnvConfig& config, std::uint64_t seed);
  ~LocomotionEnv();

  const EnvConfig& config() const { return config_; }
  double control_period_s() const;

  /// New episode. With a seed, the world (terrain included) is rebuilt from it and the
  /// episode RNG reseeded; without one, the terrain is kept and the RNG continues.
  void reset(std::optional<std::uint64_t> seed, float* observation_out);
  /// As reset, but the first step stands on `first_support` and the first objective is
  /// `objective` (world frame): the two episodes of a mirror-symmetry test.
  void reset_with(engine::Foot first_support, const Objective& objective, float* observation_out);

  /// One control step. `action` has kActionSize entries; values outside [-1, 1] are
  /// clipped, non-finite values throw std::invalid_argument naming the entry.
  /// Returns the reward; sets terminated (fall) and truncated (time limit).
  double step(const float* action, float* observation_out, bool& terminated, bool& truncated, StepInfo& info);

  /// The action that reproduces the baseline exactly (all zeros).
  static std::array<float, kActionSize> zero_action();

  World& world() { return *world_; }
  WalkController& controller() { return *controller_; }
  const ObjectiveTask& task() const { return *task_; }
  /// Pushes started since the env was built, and the falls within push_fall_window_s of
  /// one (what a push curriculum or a failure-per-push figure counts).
  std::int64_t push_count() const { return push_count_; }
  std::int64_t push_falls() const { return push_falls_; }
  /// The pushes settled since the last call (record_pushes; empty without it).
  std::vector<PushEvent> take_push_events();
  /// The push magnitude (N) from the next push on (a curriculum's level); >= 0, finite.
  void set_push_force_n(double force_n);
  /// Robot position (m) and heading (rad) on the ground plane, from the base.
  Eigen::Vector3d robot_xy_yaw() const;

 private:
  void build_world(std::uint64_t seed);
  void begin_episode(engine::Foot first_support);
  void apply_action(const std::array<double, kActionSize>& a);
  /// Loops over observation_terms(): fill, noise, scale, clip.
  void observe(float* out);
  ObservationInputs observation_inputs() const;

  EnvConfig config_;
  std::mt19937_64 rng_;
  std::unique_ptr<World> world_;
  std::unique_ptr<WalkController> controller_;
  std::unique_ptr<ObjectiveTask> task_;
  std::array<NamedFrame, 2> sole_frames_;  // right, left: looked up once per world
  std::array<float, kActionSize> previous_action_{};
  double next_push_interval_s();
  void record_push(double force_n, double world_direction_rad);
  double episode_s_ = 0.0, next_push_s_ = 0.0, last_push_s_ = -1.0;
  std::int64_t push_count_ = 0, push_falls_ = 0;
  std::unique_ptr<PushLog> push_log_;  // only with record_pushes
};

}  // namespace cpgwalk::sim
