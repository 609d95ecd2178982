// N learning environments stepped together by a thread pool, with automatic reset.
// Results are written into caller-owned arrays (the numpy buffers of the Python side),
// so a step allocates nothing.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/env/thread_pool.h"

namespace cpgwalk::sim {

/// Caller-owned output arrays of one batched step (row-major, one row per env).
struct BatchOutputs {
  float* observations = nullptr;        // [N, kObservationSize]: after auto-reset
  float* rewards = nullptr;             // [N]
  std::uint8_t* terminated = nullptr;   // [N]
  std::uint8_t* truncated = nullptr;    // [N]
  float* final_observations = nullptr;  // [N, kObservationSize]: last obs of an ended episode
  std::int32_t* fall_reasons = nullptr; // [N]: FallReason of an ended episode, else 0
  float* episode_seconds = nullptr;     // [N]: episode time (before the reset)
  std::int32_t* conquered = nullptr;    // [N]: objectives conquered in the episode
};

/// Most envs in one batch. Each env holds a world of about 7.6 MB, so a batch stays under
/// about 8 GB. (Its threads: at most kMaxThreads, thread_pool.h.)
constexpr int kMaxEnvs = 1024;

class BatchedEnv {
 public:
  /// Env i gets seed `seed + i`. Throws like LocomotionEnv, or std::invalid_argument for
  /// num_envs outside [1, kMaxEnvs] or num_threads outside [1, kMaxThreads], before any
  /// thread is started or world built.
  BatchedEnv(const EnvConfig& config, int num_envs, int num_threads, std::uint64_t seed);
  /// One config per env (env i runs configs[i], seed `seed + i`): a batch that mixes
  /// scenarios or push forces, e.g. to keep flat-ground walking in a policy trained on (b).
  BatchedEnv(const std::vector<EnvConfig>& configs, int num_threads, std::uint64_t seed);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int num_threads() const { return pool_.num_threads(); }
  LocomotionEnv& env(int i) { return *envs_.at(i); }

  /// Resets every env (rebuilding worlds from seed + i if a seed is given).
  void reset(std::optional<std::uint64_t> seed, float* observations);
  /// `actions` is [N, kActionSize]. An env whose episode ends is reset in the same call:
  /// its final observation goes to `final_observations`, the first one of the next
  /// episode to `observations`. Non-finite actions throw before any env is stepped.
  void step(const float* actions, const BatchOutputs& out);
  /// What step() does for env i alone: steps it with its action row (kActionSize floats)
  /// and writes row i of `out`, resetting it if its episode ended. Safe to call for
  /// different envs on different threads (policy_rollout.h runs each env on its own).
  void step_env(int i, const float* action, const BatchOutputs& out);
  /// task(i) for every env index, on the pool's threads (each takes the next index).
  void for_each_env(const std::function<void(int)>& task);
  /// Every env's settled pushes since the last call, with the env's index (record_pushes).
  std::vector<std::pair<int, PushEvent>> take_push_events();
  // reset(), step(), for_each_env() and take_push_events() throw std::runtime_error if another thread is in
  // any of them.

 private:
  std::vector<std::unique_ptr<LocomotionEnv>> envs_;
  ThreadPool pool_;
  // Set while reset(), step() or for_each_env() runs: a second caller at once (another thread) gets a
  // std::runtime_error instead of stepping the same worlds and buffers concurrently.
  std::atomic<bool> busy_{false};
};

}  // namespace cpgwalk::sim
