// Shared helpers for the C++ tests.
#pragma once

#include <cstdlib>
#include <string>

#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::test {

inline std::string coman_urdf() { return std::string(CPGWALK_ASSETS_DIR) + "/coman/coman.urdf"; }
inline std::string test_data(const std::string& name) {
  return std::string(CPGWALK_TEST_DATA_DIR) + "/" + name;
}

/// The physics of COMAN in these tests: the defaults, or the preset CPGWALK_TEST_PHYSICS
/// names. ctest runs the physical proofs once more under each non-default preset
/// (tests/cpp/CMakeLists.txt); an unknown name fails every test with the accepted list.
inline sim::PhysicsSettings test_physics() {
  const char* preset = std::getenv("CPGWALK_TEST_PHYSICS");
  return preset && *preset ? sim::physics_preset(preset) : sim::PhysicsSettings{};
}

inline sim::WorldConfig coman_config(const std::string& scenario, std::uint64_t seed = 1) {
  sim::WorldConfig c;
  c.physics = test_physics();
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
  c.robot = nullptr;
  c.fixed_base = true;
  c.base_position_m = Eigen::Vector3d(0, 0, 1.5);
  return c;
}

}  // namespace cpgwalk::test
