// A whole rollout of the learner's policy inside the batched env: T steps of every env
// with the policy evaluated in C++, no Python and no barrier between steps (each pool
// thread takes an env and runs it to the end of the rollout, then takes the next).
//
// The policy is the learner's as it acts during one rollout (rl/agent.py, PpoAgent.act):
// the frozen observation normalizer in float32, z = clamp((raw - mean) / std, +-clip),
// an MLP (hidden layers with one activation, a linear last layer) and Gaussian
// exploration, action = mean + noise * std, with the standard-normal noise drawn by the
// learner (so a run stays deterministic and the shares of Ray workers reproducible).
// Actions are returned unclipped, as the learner stores them; the env clips them to
// [-1, 1] as it does for every step (LocomotionEnv::step).
//
// Arithmetic: each layer sums its products in double, in input order, and rounds to float
// (torch's float32 layer, with less rounding); the result of a row depends only on that
// row, never on the batch, the thread or the vector unit (no reassociation), so a Ray
// worker's envs act exactly as the same envs of a local run. It equals torch's forward
// pass to float tolerance, not bit for bit (torch's kernels sum in float32 in their own
// order); the trainer computes log-probabilities and values with torch afterwards.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cpgwalk/sim/env/batched_env.h"

namespace cpgwalk::sim {

enum class Activation { kTanh, kElu, kRelu };

/// "tanh", "elu" or "relu"; std::invalid_argument naming the value and the accepted ones.
Activation activation_from_name(const std::string& name);

/// One linear layer as torch stores it: weight [outputs x inputs] row-major, bias [outputs].
struct RolloutLayer {
  int inputs = 0, outputs = 0;
  std::vector<float> weight, bias;
};

class RolloutPolicy {
 public:
  /// Throws std::invalid_argument naming the field (layer sizes that do not chain or do
  /// not match the vectors, non-finite numbers, std <= 0, clip <= 0).
  RolloutPolicy(const std::vector<RolloutLayer>& layers, Activation activation, std::vector<float> obs_mean,
                std::vector<float> obs_std, float obs_clip, std::vector<float> action_std);

  int observation_size() const { return static_cast<int>(obs_mean_.size()); }
  int action_size() const { return static_cast<int>(action_std_.size()); }

  /// Scratch a thread passes to mean()/act(): allocated once, reused for every step.
  std::vector<double> scratch() const { return std::vector<double>(2 * static_cast<std::size_t>(widest_), 0.0); }
  /// The Gaussian's mean for one raw observation (observation_size() floats).
  void mean(const float* raw_observation, float* mean_out, std::vector<double>& scratch) const;
  /// mean + noise * std: the exploring action (noise: action_size() standard normals).
  void act(const float* raw_observation, const float* noise, float* action_out, std::vector<double>& scratch) const;

 private:
  struct Layer {
    int inputs, outputs;
    std::vector<double> weight_t;  // inputs x outputs: the inner loop runs over outputs
    std::vector<double> bias;
  };
  std::vector<Layer> layers_;
  Activation activation_;
  std::vector<float> obs_mean_, obs_std_, action_std_;
  float obs_clip_;
  int widest_ = 0;
};

/// Caller-owned outputs of a rollout of T steps of N envs (row-major).
struct RolloutOutputs {
  float* observations = nullptr;       // [T, N, kObservationSize]: the observation each action was taken in
  float* actions = nullptr;            // [T, N, kActionSize]: unclipped, mean + noise * std
  float* rewards = nullptr;            // [T, N]
  std::uint8_t* terminated = nullptr;  // [T, N]
  std::uint8_t* truncated = nullptr;   // [T, N]
  float* next_observations = nullptr;  // [T, N, kObservationSize]: where the step led (the final one if it ended)
  std::int32_t* fall_reasons = nullptr;  // [T, N]
  float* episode_seconds = nullptr;      // [T, N]
  std::int32_t* conquered = nullptr;     // [T, N]
  float* last_observations = nullptr;    // [N, kObservationSize]: after the last step (where the next rollout starts)
};

/// Steps every env of `env` `steps` times from `start_observations` ([N, kObservationSize],
/// the observations of its last reset or step), acting with `policy` on `noise` ([steps, N,
/// kActionSize] standard normals); an env whose episode ends is reset in the same step, as
/// BatchedEnv::step does. Sizes and the noise (finite) are checked before any env moves
/// (std::invalid_argument). Env i's trajectory depends only on env i, the policy and its
/// noise: the same as stepping the batch with the same actions (BatchedEnv::step).
void run_policy_rollout(BatchedEnv& env, const RolloutPolicy& policy, const float* start_observations,
                        const float* noise, int steps, const RolloutOutputs& out);

/// Most steps of one rollout (its buffers are [steps, N, ...]).
inline constexpr int kMaxRolloutSteps = 1 << 20;

}  // namespace cpgwalk::sim
