// Physics rate and solver settings, chosen once for the whole project.
#pragma once

namespace cpgwalk::sim {

/// Defaults are the project's chosen settings. TimeStep.* in tests/cpp/test_standing.cpp
/// shows that halving `time_step_s` leaves the standing outcome within tolerance
/// (walking follows with the walk engine).
struct PhysicsSettings {
  /// Physics step (s). 1/400 s keeps the joint servos stiff while leaving the
  /// engine at 200 Hz two physics steps per control tick.
  double time_step_s = 1.0 / 400.0;
  /// Sequential-impulse iterations per step. Joint motors, limits and foot contacts
  /// converge well within this (checked by the standing and torque tests).
  int solver_iterations = 20;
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

}  // namespace cpgwalk::sim
