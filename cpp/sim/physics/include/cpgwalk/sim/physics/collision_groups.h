// Bullet collision filter groups shared by the robot and the scenarios' terrain.
#pragma once

namespace cpgwalk::sim {

/// Collision filter groups shared by the robot and the scenarios.
enum CollisionGroup : int {
  kGroupTerrain = 1 << 0,
  kGroupBody = 1 << 1,      // waist, torso, arms, head
  kGroupRightLeg = 1 << 2,
  kGroupLeftLeg = 1 << 3,
  kGroupWater = 1 << 4,     // no contact response; touching it is detected
  kGroupFloorGuard = 1 << 5,  // terrain that holds loose parts only; the robot does not test it
};

}  // namespace cpgwalk::sim
