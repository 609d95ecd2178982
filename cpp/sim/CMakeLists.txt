# The simulator in wings, bottom to top. Each wing is a static library that links only
# the wings below it, and its headers live under cpgwalk/sim/<wing>/, so an include of a
# wing above fails to compile (docs/architecture_cpp.md draws the graph):
#
#   model    URDF, articulated model, robot files, COMAN spec    (engine, tinyxml2, toml++)
#   physics  settings and presets, tree dynamics, stable PD,
#            servo rows, MultiBodyRobot                          (model, Bullet)
#   terrain  scenario registry, scenarios a-d, terrain parts     (physics)
#   world    World: robot + terrain + sensors + pushes           (terrain)
#   control  WalkController, fall rule, gait meter               (world)
#   env      observation terms and layouts, task, steering,
#            LocomotionEnv, BatchedEnv, thread pool, MlpPolicy   (control)
#   replay   scene snapshots                                     (env)
#   bench    physics and engine benchmarks                       (env); linked only by
#            the bindings (_core), never by a wing, the apps or the tests.

# cpgwalk_wing(<wing> DEPS <targets...> [PRIVATE_DEPS <targets...>]): the library
# cpgwalk_sim_<wing> from <wing>/src/*.cpp, headers in <wing>/include.
function(cpgwalk_wing wing)
  cmake_parse_arguments(W "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${wing}/src/*.cpp)
  set(target cpgwalk_sim_${wing})
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${wing}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${wing}/src)
  target_link_libraries(${target} PUBLIC ${W_DEPS} PRIVATE ${W_PRIVATE_DEPS})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# PkgConfig::BULLET carries -DBT_USE_DOUBLE_PRECISION; as an imported target its headers
# are SYSTEM, so -Wextra stays readable.
cpgwalk_wing(model   DEPS cpgwalk_engine Eigen3::Eigen PRIVATE_DEPS PkgConfig::TINYXML2)
# toml++ header-only, for robot_file.cpp alone (SYSTEM: its headers are not ours to warn on).
target_include_directories(cpgwalk_sim_model SYSTEM PRIVATE ${CPGWALK_TOMLPP_INCLUDE_DIR})
# COMAN's robot file compiled into the model wing (coman_robot.h): an edit of the file
# re-runs the configure step, which regenerates the source.
set(_coman_robot_file ${PROJECT_SOURCE_DIR}/robots/coman.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_coman_robot_file})
file(READ ${_coman_robot_file} CPGWALK_COMAN_ROBOT_FILE_TEXT)
if(CPGWALK_COMAN_ROBOT_FILE_TEXT MATCHES "\\)robot_toml")
  message(FATAL_ERROR "robots/coman.toml contains the raw-string delimiter )robot_toml")
endif()
configure_file(model/src/coman_robot_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/coman_robot_text.cpp @ONLY)
target_sources(cpgwalk_sim_model PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/coman_robot_text.cpp)
# COMAN's URDF compiled in as well: its joint axes are the roles' directions, against which
# every robot's joint signs are derived (joint_signs.h), with no file looked up at run time.
set(_coman_urdf_file ${PROJECT_SOURCE_DIR}/assets/coman/coman.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_coman_urdf_file})
file(READ ${_coman_urdf_file} CPGWALK_COMAN_URDF_TEXT)
if(CPGWALK_COMAN_URDF_TEXT MATCHES "\\)coman_urdf")
  message(FATAL_ERROR "assets/coman/coman.urdf contains the raw-string delimiter )coman_urdf")
endif()
configure_file(model/src/coman_urdf_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/coman_urdf_text.cpp @ONLY)
target_sources(cpgwalk_sim_model PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/coman_urdf_text.cpp)
cpgwalk_wing(physics DEPS cpgwalk_sim_model PkgConfig::BULLET)
cpgwalk_wing(terrain DEPS cpgwalk_sim_physics)
cpgwalk_wing(world   DEPS cpgwalk_sim_terrain)
cpgwalk_wing(control DEPS cpgwalk_sim_world)
cpgwalk_wing(env     DEPS cpgwalk_sim_control PRIVATE_DEPS Threads::Threads)
cpgwalk_wing(replay  DEPS cpgwalk_sim_env)
cpgwalk_wing(bench   DEPS cpgwalk_sim_env PRIVATE_DEPS Threads::Threads)

# Everything but the benchmarks, for the apps and tests.
add_library(cpgwalk_sim INTERFACE)
target_link_libraries(cpgwalk_sim INTERFACE cpgwalk_sim_replay)
