#include "cpgwalk/engine/footstep_planner.h"

#include <cmath>

namespace cpgwalk::engine {

Pose2 Pose2::compose(const Pose2& o) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {x_m + c * o.x_m - s * o.y_m, y_m + s * o.x_m + c * o.y_m,
          std::remainder(yaw_rad + o.yaw_rad, 2 * M_PI)};
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {-(c * x_m + s * y_m), -(-s * x_m + c * y_m), -yaw_rad};
}

Eigen::Vector2d Pose2::rotate(const Eigen::Vector2d& v) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Vector2d Pose2::transform(const Eigen::Vector2d& p) const {
  return position() + rotate(p);
}

Pose2 midpoint(const Pose2& a, const Pose2& b) {
  const double dyaw = std::remainder(b.yaw_rad - a.yaw_rad, 2 * M_PI);
  return {0.5 * (a.x_m + b.x_m), 0.5 * (a.y_m + b.y_m),
          std::remainder(a.yaw_rad + 0.5 * dyaw, 2 * M_PI)};
}

Pose2 plan_footstep(const Pose2& support, Foot support_foot, const WalkCommand& cmd,
                    double foot_separation_m) {
  // +1 when the swing foot is the left one (it lies on the +y side of the support).
  const double swing_side = support_foot == Foot::kRight ? 1.0 : -1.0;
  const double half = 0.5 * foot_separation_m;
  const bool lateral_leads = cmd.step_width_m * swing_side > 0;
  const bool turn_leads = cmd.rotation_rad * swing_side > 0;
  const double dy = lateral_leads ? cmd.step_width_m : 0.0;
  const double dyaw = turn_leads ? cmd.rotation_rad : 0.0;
  // Body frame now: half a separation inside the support foot. Next body frame: moved by
  // (w_x, dy, dyaw) in it; the swing foot lands half a separation out of it.
  const Pose2 body = support.compose({0.0, swing_side * half, 0.0});
  const Pose2 next_body = body.compose({cmd.step_length_m, dy, dyaw});
  return next_body.compose({0.0, swing_side * half, 0.0});
}

}  // namespace cpgwalk::engine
