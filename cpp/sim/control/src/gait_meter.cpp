#include "cpgwalk/sim/control/gait_meter.h"

#include <cmath>

namespace cpgwalk::sim {

void GaitMeter::record(const BaseState& base, const engine::EngineOutput& out, double time_s) {
  const Eigen::Vector3d heading = base.orientation * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(heading.y(), heading.x());
  const Eigen::Vector2d xy = base.position_m.head<2>();
  if (started_) {
    const Eigen::Vector2d d = xy - last_xy_;
    // Rotate each increment into the heading frame of its midpoint.
    const double dyaw = std::remainder(yaw - last_yaw_, 2 * M_PI);
    const double mid = last_yaw_ + 0.5 * dyaw;
    body_displacement_ += Eigen::Vector2d(std::cos(mid) * d.x() + std::sin(mid) * d.y(),
                                          -std::sin(mid) * d.x() + std::cos(mid) * d.y());
    yaw_change_rad_ += dyaw;
    distance_m_ += d.norm();
    elapsed_s_ += time_s - last_time_s_;
  }
  if (out.step_started) {
    ++steps_;
    if (last_step_start_s_ >= 0.0) {
      const double dt = time_s - last_step_start_s_;
      step_sum_s_ += dt;
      step_sq_sum_s2_ += dt * dt;
      ++step_intervals_;
    }
    last_step_start_s_ = time_s;
  }
  if (out.early_touchdown) ++early_touchdowns_;
  started_ = true;
  last_xy_ = xy;
  last_yaw_ = yaw;
  last_time_s_ = time_s;
}

Eigen::Vector3d GaitMeter::mean_body_velocity() const {
  if (elapsed_s_ <= 0.0) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(body_displacement_.x(), body_displacement_.y(), yaw_change_rad_) / elapsed_s_;
}

double GaitMeter::mean_step_duration_s() const {
  return step_intervals_ ? step_sum_s_ / step_intervals_ : 0.0;
}

double GaitMeter::step_duration_std_s() const {
  if (step_intervals_ < 2) return 0.0;
  const double mean = mean_step_duration_s();
  return std::sqrt(std::fmax(0.0, step_sq_sum_s2_ / step_intervals_ - mean * mean));
}

}  // namespace cpgwalk::sim
