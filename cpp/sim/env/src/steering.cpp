#include "cpgwalk/sim/env/steering.h"

#include <algorithm>
#include <cmath>

namespace cpgwalk::sim {

engine::BodyVelocity steer(const Eigen::Vector3d& q, const SteeringGains& g) {
  const double d = std::hypot(q.x(), q.y());
  const double bearing = std::atan2(q.y(), q.x());
  engine::BodyVelocity v;
  // Turn first, then walk: forward speed fades out when the objective is off to the side.
  const double facing = d > g.near_m ? std::max(0.0, std::cos(bearing)) : 1.0;
  v.vx_mps = std::clamp(g.k_forward_per_s * q.x() * facing, g.min_vx_mps, g.max.vx_mps);
  v.vy_mps = std::clamp(g.k_lateral_per_s * q.y(), -g.max.vy_mps, g.max.vy_mps);
  const double turn_error = d > g.near_m ? bearing : q.z();
  v.vtheta_rad_s = std::clamp(g.k_turn_per_s * turn_error, -g.max.vtheta_rad_s, g.max.vtheta_rad_s);
  return v;
}

}  // namespace cpgwalk::sim
