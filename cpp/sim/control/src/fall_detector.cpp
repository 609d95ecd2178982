#include "cpgwalk/sim/control/fall_detector.h"

#include <cmath>
#include <stdexcept>

namespace cpgwalk::sim {

std::string_view to_string(FallReason r) {
  switch (r) {
    case FallReason::kNone: return "none";
    case FallReason::kDiverged: return "simulation diverged";
    case FallReason::kWater: return "touched the water";
    case FallReason::kNonFootContact: return "a body other than the feet touched the terrain";
    case FallReason::kTooLow: return "base too low";
    case FallReason::kTilted: return "base tilted too far";
  }
  return "?";
}

double min_base_height_m(const World& world) {
  if (!world.config().robot) throw std::invalid_argument("the fall rule needs a world with a robot spec");
  return world.config().robot->fall_height_m;
}

FallReason check_fall(World& world, const FallRule& rule) {
  if (world.diverged()) return FallReason::kDiverged;
  if (world.touching_water()) return FallReason::kWater;
  if (rule.non_foot_contact_falls && world.non_foot_contact()) return FallReason::kNonFootContact;
  const BaseState b = world.base_state();
  double ground = world.terrain_height(b.position_m.x(), b.position_m.y());
  if (!std::isfinite(ground)) ground = -INFINITY;  // nothing below: off the edge
  if (b.position_m.z() - ground < min_base_height_m(world)) return FallReason::kTooLow;
  const double up = (b.orientation * Eigen::Vector3d::UnitZ()).z();
  if (std::acos(std::fmin(1.0, std::fmax(-1.0, up))) > rule.max_tilt_rad) return FallReason::kTilted;
  return FallReason::kNone;
}

}  // namespace cpgwalk::sim
