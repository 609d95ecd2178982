# The simulator: Bullet, the robot model, scenarios and worlds.
add_library(cpgwalk_sim STATIC
  src/urdf_model.cpp
  src/articulated_model.cpp
  src/tree_dynamics.cpp
  src/stable_pd.cpp
  src/multibody_robot.cpp
  src/servo_rows.cpp
  src/coman_spec.cpp
  src/terrain_parts.cpp
  src/scenarios.cpp
  src/physics_settings.cpp
  src/world.cpp
  src/benchmark.cpp
  src/walk_controller.cpp
  src/engine_bench.cpp
  src/fall_detector.cpp
  src/gait_meter.cpp
  src/env_layout.cpp
  src/objective_task.cpp
  src/steering.cpp
  src/locomotion_env.cpp
  src/thread_pool.cpp
  src/batched_env.cpp
  src/scene_snapshot.cpp
  src/mlp_policy.cpp
)
target_include_directories(cpgwalk_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# PkgConfig::BULLET carries -DBT_USE_DOUBLE_PRECISION; as an imported target its headers
# are SYSTEM, so -Wextra stays readable.
target_link_libraries(cpgwalk_sim PUBLIC cpgwalk_engine Eigen3::Eigen PkgConfig::BULLET
                                  PRIVATE PkgConfig::TINYXML2 Threads::Threads)
target_compile_options(cpgwalk_sim PRIVATE -Wall -Wextra)
