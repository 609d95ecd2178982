// When a walking robot counts as fallen. One rule for tests, the playback binary and
// the learning environment.
#pragma once

#include <string_view>

#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

/// Besides these, a robot has fallen when its base is lower above the terrain straight
/// below it than its robot file's [standing] fall_height (min_base_height_m()).
struct FallRule {
  /// Angle between the base z axis and the world vertical.
  double max_tilt_rad = 0.8;
  bool non_foot_contact_falls = true;  // a knee, hand or the torso touches the terrain
};

enum class FallReason { kNone, kDiverged, kWater, kNonFootContact, kTooLow, kTilted };
std::string_view to_string(FallReason r);

/// The fall height of the world's robot (m); throws std::invalid_argument for a world
/// without a robot spec.
double min_base_height_m(const World& world);

/// The first reason that applies, in the order of the enum.
FallReason check_fall(World& world, const FallRule& rule = {});

}  // namespace cpgwalk::sim
