// Which collision pairs Bullet works on in the learning env, and which of them ever
// matter (issue 27): a diagnostic run, not a test. After every control step (where the
// fall rule looks) it reads the broadphase's overlapping pairs (each one the narrow phase
// tests, unless the dispatcher's filter drops it) and the manifolds that hold contact
// points (each point three solver rows).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cpgwalk/sim/env/locomotion_env.h"

namespace cpgwalk::sim {

struct CollisionPairTally {
  std::string a, b;                 // robot body names; "terrain/<shape>" or "water" for the scenario's objects
  std::int64_t overlapping = 0;     // control steps at which the broadphase held the pair (AABBs overlap)
  std::int64_t tested = 0;          // ... and the dispatcher let it through to the narrow phase
  std::int64_t touching = 0;        // ... and a manifold of the pair held contact points
  std::int64_t points = 0;          // contact points, summed over those steps
  std::int64_t at_contact_falls = 0;  // touching when an episode ended by "a body other than the feet touched the terrain"
};

struct CollisionCensusResult {
  std::int64_t control_steps = 0;
  std::int64_t episodes_ended = 0;
  std::map<std::string, std::int64_t> ends;  // fall reason -> episodes it ended
  std::vector<CollisionPairTally> pairs;     // sorted by `tested`, most first
};

/// Runs one env of `config` for `sim_seconds` of simulated time under uniform random
/// residual actions in [-residual_amplitude, residual_amplitude] (seeded), resetting it
/// at every episode end, and tallies the pairs at every control step.
CollisionCensusResult collision_census(const EnvConfig& config, double sim_seconds, std::uint64_t seed,
                                       double residual_amplitude);

}  // namespace cpgwalk::sim
