#include "cpgwalk/sim/env/objective_task.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cpgwalk::sim {

ObjectiveTask::ObjectiveTask(std::vector<Rect> regions, TaskConfig config)
    : regions_(std::move(regions)), config_(config) {
  if (regions_.empty()) throw std::invalid_argument("objective task: no regions to place objectives in");
  if (!(config_.max_objective_distance_m > 0) || !(config_.conquer_radius_m > 0) ||
      !(config_.conquer_time_s >= 0) || !(config_.segment_check_step_m > 0) || config_.max_draw_attempts < 1) {
    throw std::invalid_argument("objective task: distances, radius and check step must be > 0, conquer time >= 0");
  }
}

bool ObjectiveTask::allowed(const Eigen::Vector2d& p) const {
  for (const Rect& r : regions_) {
    if (r.contains(p.x(), p.y())) return true;
  }
  return false;
}

bool ObjectiveTask::segment_allowed(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const int n = 1 + static_cast<int>(std::ceil((b - a).norm() / config_.segment_check_step_m));
  for (int i = 0; i <= n; ++i) {
    if (!allowed(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

Objective ObjectiveTask::draw(const Eigen::Vector2d& from, std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int attempt = 0; attempt < config_.max_draw_attempts; ++attempt) {
    // Uniform over the disc of radius max_objective_distance around `from`.
    const double r = config_.max_objective_distance_m * std::sqrt(u(rng));
    const double a = 2 * M_PI * u(rng);
    const Eigen::Vector2d p = from + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    const double theta = M_PI * (2 * u(rng) - 1);
    // The start of the segment may itself be outside (the robot stepped off a region's
    // margin): then only the objective must be allowed.
    if (allowed(p) && (!allowed(from) || segment_allowed(from, p))) return {p.x(), p.y(), theta};
  }
  // No valid point found (a robot far outside every region): stay where it is.
  return {from.x(), from.y(), 0.0};
}

void ObjectiveTask::measure(const Eigen::Vector2d& xy, double yaw) {
  distance_m_ = std::hypot(objective_.x_m - xy.x(), objective_.y_m - xy.y());
  angle_rad_ = std::fabs(std::remainder(objective_.theta_rad - yaw, 2 * M_PI));
}

void ObjectiveTask::reset(const Eigen::Vector2d& xy, double yaw, std::mt19937_64& rng) {
  conquered_ = 0;
  set_objective(draw(xy, rng), xy, yaw);
}

void ObjectiveTask::set_objective(const Objective& o, const Eigen::Vector2d& xy, double yaw) {
  if (!std::isfinite(o.x_m) || !std::isfinite(o.y_m) || !std::isfinite(o.theta_rad)) {
    throw std::invalid_argument("objective holds a non-finite value");
  }
  objective_ = o;
  time_within_s_ = 0.0;
  measure(xy, yaw);
}

double ObjectiveTask::update(const Eigen::Vector2d& xy, double yaw, double dt_s, std::mt19937_64& rng) {
  const double d_prev = distance_m_, a_prev = angle_rad_;
  measure(xy, yaw);
  const double reward = config_.k_distance * (d_prev - distance_m_) + config_.k_angle * (a_prev - angle_rad_);
  time_within_s_ = distance_m_ < config_.conquer_radius_m ? time_within_s_ + dt_s : 0.0;
  if (time_within_s_ >= config_.conquer_time_s) {
    ++conquered_;
    // The next segment starts at the conquered objective (the robot is within 15 cm).
    set_objective(draw(Eigen::Vector2d(objective_.x_m, objective_.y_m), rng), xy, yaw);
  }
  return reward;
}

Eigen::Vector3d ObjectiveTask::objective_in_robot(const Eigen::Vector2d& xy, double yaw) const {
  const Eigen::Vector2d d(objective_.x_m - xy.x(), objective_.y_m - xy.y());
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), std::remainder(objective_.theta_rad - yaw, 2 * M_PI)};
}

}  // namespace cpgwalk::sim
