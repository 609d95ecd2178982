// Measures a walk: velocity in the robot's own heading frame (how well a commanded
// body velocity is tracked, independent of heading drift), yaw rate, distance, and the
// timing of the engine's steps.
#pragma once

#include <Eigen/Core>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

class GaitMeter {
 public:
  /// Call once per control step, after the physics advanced.
  void record(const BaseState& base, const engine::EngineOutput& engine_out, double time_s);

  /// Mean [forward m/s, left m/s, yaw rad/s] over the recorded time, in the heading frame.
  Eigen::Vector3d mean_body_velocity() const;
  double distance_m() const { return distance_m_; }  // path length of the base on the ground
  double recorded_s() const { return elapsed_s_; }
  long steps() const { return steps_; }
  double mean_step_duration_s() const;
  double step_duration_std_s() const;
  long early_touchdowns() const { return early_touchdowns_; }

 private:
  bool started_ = false;
  Eigen::Vector2d last_xy_ = Eigen::Vector2d::Zero();
  double last_yaw_ = 0.0, last_time_s_ = 0.0, last_step_start_s_ = -1.0;
  Eigen::Vector2d body_displacement_ = Eigen::Vector2d::Zero();
  double yaw_change_rad_ = 0.0, distance_m_ = 0.0, elapsed_s_ = 0.0;
  long steps_ = 0, early_touchdowns_ = 0, step_intervals_ = 0;
  double step_sum_s_ = 0.0, step_sq_sum_s2_ = 0.0;
};

}  // namespace cpgwalk::sim
