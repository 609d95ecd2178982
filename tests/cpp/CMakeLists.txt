find_package(GTest REQUIRED)
include(GoogleTest)

# The walk engine's tests: Eigen only, so they build and run on a machine without Bullet.
add_executable(cpgwalk_engine_tests
  test_walk_command.cpp
  test_walk_state_machine.cpp
  test_leg_kinematics.cpp
  test_pfs.cpp
  test_walk_engine.cpp
  test_step_adjustment.cpp
  test_velocity_command.cpp
)
target_link_libraries(cpgwalk_engine_tests PRIVATE cpgwalk_engine GTest::gtest_main Threads::Threads)
gtest_discover_tests(cpgwalk_engine_tests DISCOVERY_TIMEOUT 60)

if(CPGWALK_WITH_SIM)
  add_executable(cpgwalk_tests
    test_model.cpp
    test_robot_file.cpp
    test_icub_model.cpp
    test_robot_wiring.cpp
    test_env_robot.cpp
    test_standing.cpp
    test_dynamics.cpp
    test_servo.cpp
    test_servo_rows_mass.cpp
    test_determinism.cpp
    test_errors.cpp
    test_walking.cpp
    test_env.cpp
    test_policy_rollout.cpp
    test_push_log.cpp
  )
  target_link_libraries(cpgwalk_tests PRIVATE cpgwalk_sim GTest::gtest_main Threads::Threads)
  target_compile_definitions(cpgwalk_tests PRIVATE
    CPGWALK_ASSETS_DIR="${CPGWALK_SOURCE_ASSETS_DIR}"
    CPGWALK_ROBOTS_DIR="${CPGWALK_SOURCE_ROBOTS_DIR}"
    CPGWALK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(cpgwalk_tests DISCOVERY_TIMEOUT 60)

  # The physical proofs again under each preset besides the defaults: standing on every
  # scenario, the time-step halvings, the IMU at rest, COMAN's mirror test, the anchors' stand
  # and the zero action as the baseline (test_util.h reads CPGWALK_TEST_PHYSICS).
  set(CPGWALK_PHYSICS_PROOFS
      "*/StandingTest.*:TimeStep.*:WalkingTimeStep.*:Imu.*:Robots/MirrorTest.Mirrored*/Coman:FrictionAnchors.Hold*:LocomotionEnv.TheZeroAction*")
  foreach(preset iterations20 anchor dt200_rows dt200_pruned dt200_fast)
    add_test(NAME PhysicsProofs.${preset}
             COMMAND cpgwalk_tests --gtest_filter=${CPGWALK_PHYSICS_PROOFS} --gtest_brief=1)
    set_tests_properties(PhysicsProofs.${preset} PROPERTIES ENVIRONMENT CPGWALK_TEST_PHYSICS=${preset}
                         LABELS physics TIMEOUT 900)
  endforeach()
endif()

# The engine alone, configured as a machine without Bullet sees it (engine_only_build.cmake).
# Not under the sanitizers: the nested build is a plain one, the same as without them.
if(CPGWALK_WITH_SIM AND NOT CPGWALK_SANITIZE)
  add_test(NAME EngineOnlyBuild
           COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${CMAKE_CURRENT_BINARY_DIR}/engine_only
                   -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/engine_only_build.cmake)
  set_tests_properties(EngineOnlyBuild PROPERTIES TIMEOUT 900 LABELS build)
endif()
