# The pybind11 module cpgwalk._core: binds the engine and the simulator, adds nothing else.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core
  module.cpp
  checks.cpp
  convert.cpp
  bind_world.cpp
  bind_engine_types.cpp
  bind_pfs.cpp
  bind_kinematics.cpp
  bind_walk_engine.cpp
  bind_controller.cpp
  bind_env.cpp
  bind_scene.cpp
  bind_rollout.cpp
  bind_bench.cpp
)
target_link_libraries(_core PRIVATE cpgwalk_sim cpgwalk_sim_bench)
if(DEFINED SKBUILD)
  install(TARGETS _core DESTINATION cpgwalk)
endif()
