#include "cpgwalk/sim/env/batched_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cpgwalk::sim {
namespace {

std::size_t checked_envs(long long num_envs) {
  if (num_envs < 1 || num_envs > kMaxEnvs) {
    throw std::invalid_argument("batched env: num_envs must be in [1, " + std::to_string(kMaxEnvs) + "], got " +
                                std::to_string(num_envs));
  }
  return static_cast<std::size_t>(num_envs);
}

// Checked before the pool starts its threads (it is initialized before the body runs).
int checked_threads(std::size_t num_envs, int num_threads) {
  checked_envs(static_cast<long long>(num_envs));
  if (num_threads < 1 || num_threads > kMaxThreads) {
    throw std::invalid_argument("batched env: num_threads must be in [1, " + std::to_string(kMaxThreads) +
                                "], got " + std::to_string(num_threads));
  }
  return num_threads;
}

}  // namespace

BatchedEnv::BatchedEnv(const EnvConfig& config, int num_envs, int num_threads, std::uint64_t seed)
    : BatchedEnv(std::vector<EnvConfig>(checked_envs(num_envs), config), num_threads, seed) {}

BatchedEnv::BatchedEnv(const std::vector<EnvConfig>& configs, int num_threads, std::uint64_t seed)
    : pool_(checked_threads(configs.size(), num_threads)) {
  const int n = static_cast<int>(configs.size());
  envs_.resize(n);
  // Building worlds is independent per env: do it in parallel too.
  pool_.parallel_for(n, [&](int i) { envs_[i] = std::make_unique<LocomotionEnv>(configs[i], seed + i); });
}

namespace {

// Marks a BatchedEnv busy for one reset(), step() or for_each_env() (a C++ rollout);
// refuses a concurrent second one.
class BusyScope {
 public:
  explicit BusyScope(std::atomic<bool>& busy) : busy_(busy) {
    if (busy_.exchange(true, std::memory_order_acquire)) {
      throw std::runtime_error("BatchedEnv used from two threads at once (reset/step of one env must not "
                               "overlap; give each thread its own env)");
    }
  }
  ~BusyScope() { busy_.store(false, std::memory_order_release); }
  BusyScope(const BusyScope&) = delete;
  BusyScope& operator=(const BusyScope&) = delete;

 private:
  std::atomic<bool>& busy_;
};

}  // namespace

void BatchedEnv::reset(std::optional<std::uint64_t> seed, float* observations) {
  const BusyScope scope(busy_);
  pool_.parallel_for(num_envs(), [&](int i) {
    envs_[i]->reset(seed ? std::optional<std::uint64_t>(*seed + i) : std::nullopt,
                    observations + static_cast<std::size_t>(i) * kObservationSize);
  });
}

std::vector<std::pair<int, PushEvent>> BatchedEnv::take_push_events() {
  const BusyScope scope(busy_);
  std::vector<std::pair<int, PushEvent>> all;
  for (int i = 0; i < num_envs(); ++i) {
    for (const PushEvent& e : envs_[i]->take_push_events()) all.emplace_back(i, e);
  }
  return all;
}

void BatchedEnv::step(const float* actions, const BatchOutputs& out) {
  const BusyScope scope(busy_);
  const std::size_t total = static_cast<std::size_t>(num_envs()) * kActionSize;
  for (std::size_t k = 0; k < total; ++k) {
    if (!std::isfinite(actions[k])) {
      throw std::invalid_argument("actions[" + std::to_string(k / kActionSize) + ", " +
                                  std::to_string(k % kActionSize) + "] is not finite");
    }
  }
  pool_.parallel_for(num_envs(), [&](int i) { step_env(i, actions + static_cast<std::size_t>(i) * kActionSize, out); });
}

void BatchedEnv::for_each_env(const std::function<void(int)>& task) {
  const BusyScope scope(busy_);
  pool_.parallel_for(num_envs(), task);
}

void BatchedEnv::step_env(int i, const float* action, const BatchOutputs& out) {
  const std::size_t o = static_cast<std::size_t>(i) * kObservationSize;
  bool terminated = false, truncated = false;
  StepInfo info;
  const double r = envs_[i]->step(action, out.observations + o, terminated, truncated, info);
  out.rewards[i] = static_cast<float>(r);
  out.terminated[i] = terminated;
  out.truncated[i] = truncated;
  out.episode_seconds[i] = static_cast<float>(info.episode_s);
  out.conquered[i] = info.conquered;
  out.fall_reasons[i] = static_cast<std::int32_t>(info.fall);
  if (terminated || truncated) {
    std::copy(out.observations + o, out.observations + o + kObservationSize, out.final_observations + o);
    envs_[i]->reset(std::nullopt, out.observations + o);
  }
}

}  // namespace cpgwalk::sim
