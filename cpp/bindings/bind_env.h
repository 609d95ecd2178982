// PyBatchedEnv, shared by bind_env.cpp (which binds it) and bind_scene.cpp (which adds
// the scene snapshot methods to it).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>

#include "bind.h"
#include "cpgwalk/sim/env/batched_env.h"
#include "cpgwalk/sim/env/env_layout.h"

namespace cpgwalk::bindings {

/// BatchedEnv plus its output buffers. The arrays returned by reset/step are these
/// buffers: they are overwritten by the next call (copy what you keep).
struct PyBatchedEnv {
  std::unique_ptr<sim::BatchedEnv> env;
  py::array_t<float> obs, rewards, final_obs, episode_s;
  py::array_t<bool> terminated, truncated;
  py::array_t<std::int32_t> fall_reasons, conquered;

  PyBatchedEnv(const std::vector<sim::EnvConfig>& configs, int threads, std::uint64_t seed) {
    const int n = static_cast<int>(configs.size());
    {
      py::gil_scoped_release release;
      env = std::make_unique<sim::BatchedEnv>(configs, threads, seed);
    }
    obs = py::array_t<float>({n, sim::kObservationSize});
    final_obs = py::array_t<float>({n, sim::kObservationSize});
    std::fill(final_obs.mutable_data(), final_obs.mutable_data() + final_obs.size(), 0.0f);
    rewards = py::array_t<float>(n);
    episode_s = py::array_t<float>(n);
    terminated = py::array_t<bool>(n);
    truncated = py::array_t<bool>(n);
    fall_reasons = py::array_t<std::int32_t>(n);
    conquered = py::array_t<std::int32_t>(n);
  }

  /// Env i, or IndexError naming the index and the valid range.
  sim::LocomotionEnv& env_at(int i) {
    const int n = env->num_envs();
    if (i < 0 || i >= n) {
      throw py::index_error("env index " + std::to_string(i) + " is outside [0, " + std::to_string(n - 1) +
                            "] (num_envs = " + std::to_string(n) + ")");
    }
    return env->env(i);
  }
};

}  // namespace cpgwalk::bindings
