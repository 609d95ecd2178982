# The walk engine: Eigen only. It knows nothing of Bullet and could drive a real COMAN.
add_library(cpgwalk_engine STATIC
  src/walk_command.cpp
  src/walk_state_machine.cpp
  src/walk_parameters.cpp
  src/leg_kinematics.cpp
  src/pfs.cpp
  src/footstep_planner.cpp
  src/stabilizer.cpp
  src/walk_engine.cpp
  src/velocity_command.cpp
)
target_include_directories(cpgwalk_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cpgwalk_engine PUBLIC Eigen3::Eigen)
target_compile_options(cpgwalk_engine PRIVATE -Wall -Wextra)
