// The baseline's high level: proportional steering of the body velocity towards the
// objective. Far away it turns to face the objective and walks forward; close by it
// sidesteps onto it and turns to the objective's heading.
#pragma once

#include <Eigen/Core>

#include "cpgwalk/engine/velocity_command.h"

namespace cpgwalk::sim {

struct SteeringGains {
  double k_forward_per_s = 0.6;    // vx = k q_x
  double k_lateral_per_s = 0.6;    // vy = k q_y
  double k_turn_per_s = 1.2;       // vtheta = k (bearing or heading error)
  double near_m = 0.4;             // below this distance, align with the objective's heading
  engine::BodyVelocity max{0.2, 0.05, 0.5};  // per-component magnitude limits
  double min_vx_mps = -0.15;       // walking backwards is slower
};

/// Body velocity towards an objective given in the robot frame (x m, y m, heading error rad).
engine::BodyVelocity steer(const Eigen::Vector3d& objective_in_robot, const SteeringGains& g = {});

}  // namespace cpgwalk::sim
