// Footsteps on the ground plane, planned from the walking command and the current feet.
#pragma once

#include <Eigen/Core>

#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/engine/walk_state_machine.h"

namespace cpgwalk::engine {

/// A pose on the ground plane: position (m) and heading (rad, counter-clockwise).
struct Pose2 {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
  /// this * other: `other` expressed in this frame, brought to the parent frame.
  Pose2 compose(const Pose2& other) const;
  /// The frame that maps this pose back to the origin.
  Pose2 inverse() const;
  Eigen::Vector2d position() const { return {x_m, y_m}; }
  Eigen::Vector2d transform(const Eigen::Vector2d& p) const;
  Eigen::Vector2d rotate(const Eigen::Vector2d& v) const;
};

/// The pose halfway between two feet (heading: mean angle).
Pose2 midpoint(const Pose2& a, const Pose2& b);

/// Where the swing foot lands. The body frame (halfway between the feet, heading of the
/// support foot) advances by w_x every step; w_y and w_theta are taken on the steps
/// whose swing foot leads in their direction (the left foot for a left step or a
/// counter-clockwise turn), so the feet never cross or close below `foot_separation_m`.
/// Per two steps the body therefore moves (2 w_x, w_y, w_theta).
Pose2 plan_footstep(const Pose2& support, Foot support_foot, const WalkCommand& command,
                    double foot_separation_m);

}  // namespace cpgwalk::engine
