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
# cpgwalk_embed_text(<target> <file> <template> <variable> <delimiter>): <file>'s text compiled
# into <target> through <template> (a .cpp.in holding @<variable>@ inside a raw string ended
# by )<delimiter>"), so that nothing is looked up at run time. An edit of the file re-runs
# the configure step, which regenerates the source; a file holding the delimiter is refused.
function(cpgwalk_embed_text target file template variable delimiter)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} ${variable})
  if(${variable} MATCHES "\\)${delimiter}")
    message(FATAL_ERROR "${file} contains the raw-string delimiter )${delimiter}")
  endif()
  get_filename_component(name ${template} NAME_WE)
  configure_file(${template} ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp @ONLY)
  target_sources(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
endfunction()
# COMAN's robot file compiled into the model wing (coman_robot.h).
cpgwalk_embed_text(cpgwalk_sim_model ${PROJECT_SOURCE_DIR}/robots/coman.toml
                   model/src/coman_robot_text.cpp.in CPGWALK_COMAN_ROBOT_FILE_TEXT robot_toml)
# COMAN's URDF compiled in as well: its joint axes are the roles' directions, against which
# every robot's joint signs are derived (joint_signs.h), with no file looked up at run time.
cpgwalk_embed_text(cpgwalk_sim_model ${PROJECT_SOURCE_DIR}/assets/coman/coman.urdf
                   model/src/coman_urdf_text.cpp.in CPGWALK_COMAN_URDF_TEXT coman_urdf)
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
