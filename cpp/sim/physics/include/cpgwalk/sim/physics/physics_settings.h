// The physics settings: the time step, Bullet's solver and friction, chosen once for the
// whole project, and the named presets that runs, evaluations and
// benchmarks select them by. World reads every field from here; nothing about the physics
// is set anywhere else. docs/servo_history.md tells how the values were chosen.
#pragma once

#include <string>
#include <vector>

namespace cpgwalk::sim {

/// Coarsest physics step accepted anywhere (World, cpgwalk-gait): the servos and contacts
/// are tuned for 1/400 s and go unstable well before 1/100 s.
inline constexpr double kMaxTimeStep_s = 0.01;

/// Defaults are the project's chosen settings. The servo gains are the robot's (its robot
/// file's [servo] and [[joints]] kp/kd), tuned together with `time_step_s`. TimeStep.* in tests/cpp/test_standing.cpp
/// shows that halving `time_step_s` leaves the standing outcome within tolerance
/// (walking follows with the walk engine).
struct PhysicsSettings {
  /// Physics step (s), at most kMaxTimeStep_s. 1/400 s keeps the servos stiff at the
  /// gains below; the walk engine runs every round(5 ms / time_step_s) steps.
  double time_step_s = 1.0 / 400.0;

  // Bullet's sequential-impulse solver. It sees only foot contacts and joint limits (the
  // servos are our own stable PD, applied as joint torques), and with servo_rows_on_legs
  // the leg servos' rows as well.
  /// Iterations per step: 8 hold every standing, mirror and walking test that 20 did, and
  /// fewer let the tilting platform (c) creep the feet by more than 1 cm.
  int solver_iterations = 8;
  double warmstarting_factor = 0.1;    // share of last step's impulses reused
  /// Contact position correction per step (Bullet's erp and erp2). 0.8, not Bullet's 0.2:
  /// 20 iterations then converge on flat ground without force spikes.
  double erp = 0.8;
  double friction_erp = 0.2;
  double linear_slop_m = 1e-5;
  /// The solver stops early once the squared residual falls below this.
  double residual_threshold = 1e-7;
  /// 0: every constraint in one batch (Bullet's default of 128 splits large islands).
  int minimum_solver_batch_size = 0;
  /// Two-direction pyramid friction instead of Bullet's implicit cone, which made the
  /// feet creep.
  bool pyramid_friction = true;

  double gravity_mps2 = 9.81;          // along world -z
  double foot_friction = 1.0;          // combined by product with the ground's
  double ground_friction = 1.0;
  double body_friction = 0.5;
  double collision_margin_m = 0.001;

  /// Friction anchors on the two foot colliders (CF_HAS_FRICTION_ANCHOR; Bullet marks a
  /// contact point when either collider has the flag). An anchored point keeps where it
  /// touched while its friction impulse is inside the cone, and each friction row also
  /// corrects the tangential gap by friction_erp per step. Without them friction acts on
  /// velocities only and an unconverged solve lets a loaded standing foot creep in yaw
  /// (docs/physics_anchor.md).
  bool friction_anchor = false;
  /// Share of last step's impulses a multibody contact starts from
  /// (SOLVER_USE_ARTICULATED_WARMSTARTING; `warmstarting_factor` is for rigid bodies only);
  /// 0: off.
  double articulated_warmstarting_factor = 0.0;
  /// Bullet's global constraint-force mixing (m_globalCfm): softens contacts and limits.
  double global_cfm = 0.0;
  /// The twelve leg servos also as soft rows of Bullet's solver (MultiBodyRobot's servo
  /// rows), so that the servo law holds under the contacts the solver finds, not only the
  /// predicted ones: what lets the servos run at 1/200 s.
  bool servo_rows_on_legs = false;
  /// Those rows' velocity responses from the inverse of the mass matrix the servo already
  /// evaluates (one factorization per step that follows the tree, a column per row),
  /// instead of one articulated-body pass of Bullet's per row; the same responses to rounding
  /// (ServoRowsFromMassMatrix.* in tests/cpp). Needs servo_rows_on_legs.
  bool servo_rows_from_mass_matrix = false;

  // Collision pairs (docs/physics_speed.md, the census of docs/results/collision_pairs):
  // the pairs below never touched in the census, yet Bullet tests them every step.
  /// Self-collision only between the two legs' bodies from the knees down (shank, ankle,
  /// foot): the only leg pairs that ever touched. Off: every body from the hips down.
  bool self_collision_below_knees_only = false;
  /// The floor plane that (b) and (d) keep 0.5 m below their terrain, so that loose parts
  /// never fall forever, is not tested against the robot: the fall rule ends an episode
  /// long before a link could reach it (a plane's box is infinite, so otherwise every link
  /// is tested against it every step).
  bool robot_ignores_floor_under_terrain = false;
};

/// Named settings: "default" (the defaults above); "iterations20" (the same with 20 solver
/// iterations, the previous default: policies trained under it are evaluated and resumed
/// with it); "anchor" (the defaults with friction anchors on the feet); "dt200_rows"
/// (1/200 s, the leg servos as solver rows, articulated warm starting 0.85, global CFM
/// 1e-4, anchors, 12 iterations); "dt200_pruned" (dt200_rows testing only the collision
/// pairs that can matter: the two switches above); "dt200_fast" (dt200_pruned with the
/// servo rows' responses from the mass matrix). A run records its preset by name, so a preset's settings
/// never change once runs use it. Measured in docs/physics_anchor.md.
/// Throws std::invalid_argument naming the accepted presets.
PhysicsSettings physics_preset(const std::string& name);
/// The preset of the defaults, what every run takes unless told otherwise.
inline constexpr const char* kDefaultPhysicsPreset = "default";
const std::vector<std::string>& physics_preset_names();

}  // namespace cpgwalk::sim
