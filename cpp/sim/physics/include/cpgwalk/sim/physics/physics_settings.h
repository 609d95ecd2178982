// Physics rate and solver settings, chosen once for the whole project, and the named
// presets that runs, evaluations and benchmarks select them by.
#pragma once

#include <string>
#include <vector>

namespace cpgwalk::sim {

/// Defaults are the project's chosen settings. TimeStep.* in tests/cpp/test_standing.cpp
/// shows that halving `time_step_s` leaves the standing outcome within tolerance
/// (walking follows with the walk engine).
struct PhysicsSettings {
  /// Physics step (s). 1/400 s keeps the joint servos stiff while leaving the
  /// engine at 200 Hz two physics steps per control tick.
  double time_step_s = 1.0 / 400.0;
  /// Sequential-impulse iterations per step. The solver sees only foot contacts and joint
  /// limits (the servo is our own); 8 hold every standing, mirror and walking test that 20
  /// did, and fewer let the tilting platform (c) creep the feet by more than 1 cm.
  int solver_iterations = 8;
  double warmstarting_factor = 0.1;    // share of last step's impulses reused
  /// Contact position correction per step. 0.8 (not Bullet's 0.2) let 20 iterations
  /// converge on flat ground without the force spikes seen at 0.2.
  double erp = 0.8;
  double friction_erp = 0.2;
  double linear_slop_m = 1e-5;
  double gravity_mps2 = 9.81;          // along world -z
  double foot_friction = 1.0;          // combined by product with the ground's
  double ground_friction = 1.0;
  double body_friction = 0.5;
  double collision_margin_m = 0.001;
};

/// Named settings: "default" (the defaults above) and "iterations20" (the same with 20
/// solver iterations, the previous default: policies trained under it are evaluated and
/// resumed with it, and the benchmark compares the two). Throws std::invalid_argument
/// naming the accepted presets.
PhysicsSettings physics_preset(const std::string& name);
const std::vector<std::string>& physics_preset_names();

}  // namespace cpgwalk::sim
