// Shared helpers for the C++ tests.
#pragma once

#include <string>

#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::test {

inline std::string coman_urdf() { return std::string(CPGWALK_ASSETS_DIR) + "/coman/coman.urdf"; }
inline std::string test_data(const std::string& name) {
  return std::string(CPGWALK_TEST_DATA_DIR) + "/" + name;
}

inline sim::WorldConfig coman_config(const std::string& scenario, std::uint64_t seed = 1) {
  sim::WorldConfig c;
  c.scenario = scenario;
  c.seed = seed;
  c.model_path = coman_urdf();
  return c;
}

/// A 2 kg arm 0.5 m from a pitch joint on a fixed base 1.5 m up (tests/cpp/data).
inline sim::WorldConfig pendulum_config() {
  sim::WorldConfig c;
  c.scenario = "a";
  c.model_path = test_data("pendulum.urdf");
  c.coman = false;
  c.fixed_base = true;
  c.base_position_m = Eigen::Vector3d(0, 0, 1.5);
  return c;
}

}  // namespace cpgwalk::test
