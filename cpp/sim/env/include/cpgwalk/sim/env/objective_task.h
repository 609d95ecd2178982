// The paper's high-level controller: random walk-to objectives (x, y, theta) no farther
// than 5 m, restricted to the scenario's regions (the whole straight segment from the
// previous objective included), conquered after 1.5 s within 15 cm, and the reward
// R_t = k1 (d_{t-1} - d_t) + k2 (alpha_{t-1} - alpha_t).
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "cpgwalk/sim/terrain/scenario.h"

namespace cpgwalk::sim {

struct TaskConfig {
  double max_objective_distance_m = 5.0;
  double conquer_radius_m = 0.15;
  double conquer_time_s = 1.5;
  double k_distance = 2.0;  // k1, per metre
  double k_angle = 3.5;     // k2, per radian
  double segment_check_step_m = 0.05;  // spacing of the points checked along a segment
  int max_draw_attempts = 2000;
};

struct Objective {
  double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;  // world frame
};

class ObjectiveTask {
 public:
  /// Throws std::invalid_argument for non-positive radius, time or distance.
  ObjectiveTask(std::vector<Rect> regions, TaskConfig config = {});

  /// New episode: the first objective is drawn around the robot's position.
  void reset(const Eigen::Vector2d& robot_xy, double robot_yaw, std::mt19937_64& rng);
  /// Replaces the current objective (tests, scripted evaluations).
  void set_objective(const Objective& o, const Eigen::Vector2d& robot_xy, double robot_yaw);
  /// One control step of `dt_s`: returns the reward; draws a new objective when the
  /// current one is conquered.
  double update(const Eigen::Vector2d& robot_xy, double robot_yaw, double dt_s, std::mt19937_64& rng);

  const Objective& objective() const { return objective_; }
  /// Objective position (m) and heading error (rad, wrapped) in the robot's frame.
  Eigen::Vector3d objective_in_robot(const Eigen::Vector2d& robot_xy, double robot_yaw) const;
  double distance_m() const { return distance_m_; }
  double angle_error_rad() const { return angle_rad_; }
  int conquered() const { return conquered_; }
  const TaskConfig& config() const { return config_; }
  const std::vector<Rect>& regions() const { return regions_; }

  /// True if `p` lies in one of the regions.
  bool allowed(const Eigen::Vector2d& p) const;
  /// True if every point of the segment a-b (checked every segment_check_step_m) is allowed.
  bool segment_allowed(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

 private:
  Objective draw(const Eigen::Vector2d& from, std::mt19937_64& rng) const;
  void measure(const Eigen::Vector2d& robot_xy, double robot_yaw);

  std::vector<Rect> regions_;
  TaskConfig config_;
  Objective objective_;
  double distance_m_ = 0.0, angle_rad_ = 0.0, time_within_s_ = 0.0;
  int conquered_ = 0;
};

}  // namespace cpgwalk::sim
