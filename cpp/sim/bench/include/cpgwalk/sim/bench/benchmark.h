// Physics throughput measurements, run entirely in C++ so that the figures are the
// simulator's own (the bench command of the console tool prints them).
#pragma once

#include "cpgwalk/sim/env/thread_pool.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

struct PhysicsBenchResult {
  long long steps = 0;
  double wall_s = 0.0;
  double sim_s = 0.0;
  /// Lowest base height above the terrain at the start point (m), sampled every 100
  /// steps: about 0.49 m while COMAN stands, under 0.3 m once it has fallen.
  double min_base_height_m = INFINITY;
  double steps_per_s() const { return wall_s > 0 ? steps / wall_s : 0.0; }
  double real_time_factor() const { return wall_s > 0 ? sim_s / wall_s : 0.0; }
};

/// Steps one world for `sim_seconds`. With `moving_targets`, every waist and arm joint
/// tracks a 1 Hz sinusoid (0.1 rad waist, 0.3 rad arms) around the nominal pose, updated
/// every physics step; the legs hold it.
PhysicsBenchResult bench_world(const WorldConfig& config, double sim_seconds, bool moving_targets);

/// One world per thread, all stepped for `sim_seconds`; returns the summed throughput.
/// Throws std::invalid_argument for `threads` outside [1, kMaxThreads] (thread_pool.h).
PhysicsBenchResult bench_threads(const WorldConfig& config, int threads, double sim_seconds,
                                 bool moving_targets);

}  // namespace cpgwalk::sim
