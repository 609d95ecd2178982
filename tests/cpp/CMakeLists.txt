find_package(GTest REQUIRED)
add_executable(cpgwalk_tests
  test_model.cpp
  test_standing.cpp
  test_dynamics.cpp
  test_servo.cpp
  test_determinism.cpp
  test_errors.cpp
  test_walk_command.cpp
  test_walk_state_machine.cpp
  test_leg_kinematics.cpp
  test_pfs.cpp
  test_walk_engine.cpp
  test_walking.cpp
  test_env.cpp
  test_velocity_command.cpp
)
target_link_libraries(cpgwalk_tests PRIVATE cpgwalk_sim GTest::gtest_main Threads::Threads)
target_compile_definitions(cpgwalk_tests PRIVATE
  CPGWALK_ASSETS_DIR="${CPGWALK_SOURCE_ASSETS_DIR}"
  CPGWALK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
include(GoogleTest)
gtest_discover_tests(cpgwalk_tests DISCOVERY_TIMEOUT 60)
