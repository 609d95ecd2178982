// Random leg angles for the kinematics tests (engine only, no simulator).
#pragma once

#include <random>

#include "cpgwalk/engine/leg_kinematics.h"

namespace cpgwalk::test {

/// Inside the limits and away from the straight knee (where the solution is unique but
/// ill-conditioned).
inline engine::LegAngles random_reachable_leg(std::mt19937& rng, int side) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {-0.6 + 0.7 * u(rng), side * 0.15 + 0.2 * u(rng), 0.6 * u(rng),
          0.9 + 0.7 * u(rng), 0.45 * u(rng), 0.8 * u(rng)};
}

}  // namespace cpgwalk::test
