// Throughput of the walk engine on its own (no physics) and of the whole controller loop
// (engine + physics). Figures for the bench command of the console tool, never pass/fail.
#pragma once

#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

/// Forward walking at 0.2 m/s with the default 0.3 s steps: the paper's example speed.
inline engine::WalkCommand bench_walk_command() { return {0.06, 0.0, 0.04, 0.0, 0.3}; }

struct EngineBenchResult {
  long long updates = 0;      // WalkEngine::update calls timed
  long long steps = 0;        // walking steps the engine started
  double sim_s = 0.0, wall_s = 0.0;
  double ns_per_update = 0.0;             // mean over every update
  double ns_per_step_start_update = 0.0;  // updates that planned a step (two COM fits)
  double ns_per_other_update = 0.0;       // the rest: oscillators, IK, stabilizer
  double max_ns_per_update = 0.0;
  // The per-step COM fits (fit_com), re-solved outside the engine on the problems the
  // engine solved, cold (no start) and warm (started at the previous fit of the same axis
  // and support foot, as the engine does). Per axis, so two fits per step.
  long long fits = 0;
  int com_harmonics = 0, fit_samples = 0;
  double fit_cold_us = 0.0, fit_warm_us = 0.0;
  double fit_cold_iterations = 0.0, fit_warm_iterations = 0.0;  // mean LM iterations
  // Largest difference (m) between the re-solved warm fits of the engine's own problems
  // and the engine's COM series: ~0 shows the bench warm-starts as the engine does.
  double replay_max_error_m = 0.0;
  double com_speed_mps = 0.0;  // mean forward COM speed over the second half, a sanity figure
};

/// Runs a WalkEngine alone for `sim_seconds` at `dt_s`, walking with `command`, on a
/// synthetic sensor input: a small torso sway, the weight on the feet on the ground.
/// Each COM fit is timed over `fit_repeats` runs. Throws std::invalid_argument for
/// non-positive durations or repeats.
EngineBenchResult bench_engine(double sim_seconds, double dt_s = engine::kUpdatePeriod_s,
                               const engine::WalkCommand& command = bench_walk_command(), int fit_repeats = 3);

struct ControllerBenchResult {
  long long steps = 0;          // WalkController::step calls (one engine update each)
  long long physics_steps = 0;
  double wall_s = 0.0, sim_s = 0.0;
  double distance_m = 0.0;          // base displacement along the start heading
  double min_base_height_m = 0.0;   // lowest base height seen (a fall shows here)
  double steps_per_s() const { return wall_s > 0 ? steps / wall_s : 0.0; }
  double real_time_factor() const { return wall_s > 0 ? sim_s / wall_s : 0.0; }
};

/// WalkController::step (sensors, engine, targets, physics) on a world built from
/// `config`, walking with `command` for `sim_seconds`.
ControllerBenchResult bench_controller(const WorldConfig& config, double sim_seconds,
                                       const engine::WalkCommand& command = bench_walk_command());

}  // namespace cpgwalk::sim
