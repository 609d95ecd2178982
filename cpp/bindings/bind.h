// One function per binding file; module.cpp calls them in dependency order (a class is
// registered before the signatures that mention it).
#pragma once

#include <pybind11/pybind11.h>

namespace cpgwalk::bindings {

namespace py = pybind11;

void bind_world(pybind11::module_& m);          // bind_world.cpp: World
void bind_engine_types(pybind11::module_& m);   // bind_engine_types.cpp: command, enums, Pose2, parameters
void bind_pfs(pybind11::module_& m);            // bind_pfs.cpp: PfsOscillator
void bind_kinematics(pybind11::module_& m);     // bind_kinematics.cpp: leg IK/FK
void bind_walk_engine(pybind11::module_& m);    // bind_walk_engine.cpp: WalkEngine and its output
void bind_controller(pybind11::module_& m);     // bind_controller.cpp: sim::WalkController
void bind_env(pybind11::module_& m);            // bind_env.cpp: BatchedEnv, layouts, symmetries
void bind_scene(pybind11::module_& m);          // bind_scene.cpp: scene snapshots on BatchedEnv (after bind_env)
void bind_rollout(pybind11::module_& m);        // bind_rollout.cpp: RolloutPolicy, BatchedEnv.rollout (after bind_env)
void bind_bench(pybind11::module_& m);          // bind_bench.cpp: physics, engine, controller benchmarks

}  // namespace cpgwalk::bindings
