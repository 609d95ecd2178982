// When a walking robot counts as fallen. One rule for tests, the playback binary and
// the learning environment.
#pragma once

#include <string_view>

#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

struct FallRule {
  /// Base (Waist origin) height above the terrain straight below it; COMAN stands at
  /// about 0.49 m and walks at 0.47-0.50 m.
  double min_base_height_m = 0.30;
  /// Angle between the base z axis and the world vertical.
  double max_tilt_rad = 0.8;
  bool non_foot_contact_falls = true;  // a knee, hand or the torso touches the terrain
};

enum class FallReason { kNone, kDiverged, kWater, kNonFootContact, kTooLow, kTilted };
std::string_view to_string(FallReason r);

/// The first reason that applies, in the order of the enum.
FallReason check_fall(World& world, const FallRule& rule = {});

}  // namespace cpgwalk::sim
