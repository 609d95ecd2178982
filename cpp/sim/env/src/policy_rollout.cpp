#include "cpgwalk/sim/env/policy_rollout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cpgwalk::sim {
namespace {

[[noreturn]] void bad(const std::string& why) { throw std::invalid_argument("rollout policy: " + why); }

void check_finite(const std::vector<float>& v, const std::string& name) {
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) bad(name + "[" + std::to_string(k) + "] is not finite");
  }
}

}  // namespace

Activation activation_from_name(const std::string& name) {
  if (name == "tanh") return Activation::kTanh;
  if (name == "elu") return Activation::kElu;
  if (name == "relu") return Activation::kRelu;
  throw std::invalid_argument("activation '" + name + "': must be one of tanh, elu, relu");
}

RolloutPolicy::RolloutPolicy(const std::vector<RolloutLayer>& layers, Activation activation,
                             std::vector<float> obs_mean, std::vector<float> obs_std, float obs_clip,
                             std::vector<float> action_std)
    : activation_(activation),
      obs_mean_(std::move(obs_mean)),
      obs_std_(std::move(obs_std)),
      action_std_(std::move(action_std)),
      obs_clip_(obs_clip) {
  if (layers.empty()) bad("needs at least one layer");
  if (obs_mean_.empty() || obs_std_.size() != obs_mean_.size()) {
    bad("obs_mean has " + std::to_string(obs_mean_.size()) + " entries and obs_std " +
        std::to_string(obs_std_.size()) + "; they must be the same non-zero size");
  }
  check_finite(obs_mean_, "obs_mean");
  check_finite(obs_std_, "obs_std");
  check_finite(action_std_, "action_std");
  for (std::size_t k = 0; k < obs_std_.size(); ++k) {
    if (!(obs_std_[k] > 0)) bad("obs_std[" + std::to_string(k) + "] = " + std::to_string(obs_std_[k]) + " must be > 0");
  }
  for (std::size_t k = 0; k < action_std_.size(); ++k) {
    if (!(action_std_[k] > 0)) {
      bad("action_std[" + std::to_string(k) + "] = " + std::to_string(action_std_[k]) + " must be > 0");
    }
  }
  if (!(obs_clip_ > 0) || !std::isfinite(obs_clip_)) bad("obs_clip = " + std::to_string(obs_clip_) + " must be finite and > 0");
  int width = observation_size();
  widest_ = width;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const RolloutLayer& in = layers[l];
    const std::string name = "layer " + std::to_string(l);
    if (in.inputs != width) {
      bad(name + " takes " + std::to_string(in.inputs) + " inputs, the " +
          (l == 0 ? "observation has " : "previous layer gives ") + std::to_string(width));
    }
    if (in.outputs < 1) bad(name + " has " + std::to_string(in.outputs) + " outputs");
    if (in.weight.size() != static_cast<std::size_t>(in.inputs) * in.outputs || in.bias.size() != static_cast<std::size_t>(in.outputs)) {
      bad(name + ": weight has " + std::to_string(in.weight.size()) + " entries and bias " + std::to_string(in.bias.size()) +
          ", expected " + std::to_string(in.outputs) + " x " + std::to_string(in.inputs) + " and " + std::to_string(in.outputs));
    }
    check_finite(in.weight, name + " weight");
    check_finite(in.bias, name + " bias");
    Layer out{in.inputs, in.outputs, std::vector<double>(in.weight.size()), std::vector<double>(in.bias.begin(), in.bias.end())};
    for (int j = 0; j < in.outputs; ++j) {
      for (int k = 0; k < in.inputs; ++k) out.weight_t[static_cast<std::size_t>(k) * in.outputs + j] = in.weight[static_cast<std::size_t>(j) * in.inputs + k];
    }
    layers_.push_back(std::move(out));
    width = in.outputs;
    widest_ = std::max(widest_, width);
  }
  if (width != action_size()) {
    bad("the last layer gives " + std::to_string(width) + " outputs, action_std has " + std::to_string(action_size()));
  }
}

void RolloutPolicy::mean(const float* raw, float* mean_out, std::vector<double>& scratch) const {
  if (scratch.size() < 2 * static_cast<std::size_t>(widest_)) scratch = this->scratch();
  double* x = scratch.data();
  double* y = scratch.data() + widest_;
  // The learner's frozen normalizer, in float32 as torch does it.
  for (int k = 0; k < observation_size(); ++k) {
    const float z = (raw[k] - obs_mean_[k]) / obs_std_[k];
    x[k] = std::min(std::max(z, -obs_clip_), obs_clip_);
  }
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const Layer& layer = layers_[l];
    const int outs = layer.outputs;
    std::fill(y, y + outs, 0.0);
    // Over outputs inside, inputs outside: every output sums in input order whatever
    // the compiler vectorizes, so the result never depends on the build's vector width.
    for (int k = 0; k < layer.inputs; ++k) {
      const double xk = x[k];
      const double* w = layer.weight_t.data() + static_cast<std::size_t>(k) * outs;
      for (int j = 0; j < outs; ++j) y[j] += w[j] * xk;
    }
    const bool last = l + 1 == layers_.size();
    for (int j = 0; j < outs; ++j) {
      // Each layer's output is a float32, as torch's.
      float v = static_cast<float>(y[j] + layer.bias[j]);
      if (!last) {
        switch (activation_) {
          case Activation::kTanh: v = static_cast<float>(std::tanh(static_cast<double>(v))); break;
          case Activation::kRelu: v = std::max(v, 0.0f); break;
          case Activation::kElu: v = v > 0 ? v : static_cast<float>(std::expm1(static_cast<double>(v))); break;
        }
      }
      y[j] = v;
    }
    std::swap(x, y);
  }
  for (int j = 0; j < action_size(); ++j) mean_out[j] = static_cast<float>(x[j]);
}

void RolloutPolicy::act(const float* raw, const float* noise, float* action_out, std::vector<double>& scratch) const {
  mean(raw, action_out, scratch);
  for (int j = 0; j < action_size(); ++j) {
    const float step = noise[j] * action_std_[j];  // rounded before the sum, as torch's mean + eps * std
    action_out[j] = action_out[j] + step;
  }
}

void run_policy_rollout(BatchedEnv& env, const RolloutPolicy& policy, const float* start_observations,
                        const float* noise, int steps, const RolloutOutputs& out) {
  if (policy.observation_size() != kObservationSize || policy.action_size() != kActionSize) {
    throw std::invalid_argument("rollout: the policy takes " + std::to_string(policy.observation_size()) +
                                " observations and gives " + std::to_string(policy.action_size()) +
                                " actions; the env has " + std::to_string(kObservationSize) + " and " +
                                std::to_string(kActionSize));
  }
  if (steps < 1 || steps > kMaxRolloutSteps) {
    throw std::invalid_argument("rollout: steps must be in [1, " + std::to_string(kMaxRolloutSteps) + "], got " +
                                std::to_string(steps));
  }
  const std::size_t N = static_cast<std::size_t>(env.num_envs());
  const std::size_t O = kObservationSize, A = kActionSize;
  const std::size_t total = static_cast<std::size_t>(steps) * N * A;
  for (std::size_t k = 0; k < total; ++k) {
    if (!std::isfinite(noise[k])) {
      throw std::invalid_argument("rollout: noise[" + std::to_string(k / (N * A)) + ", " + std::to_string(k / A % N) +
                                  ", " + std::to_string(k % A) + "] is not finite");
    }
  }
  std::copy(start_observations, start_observations + N * O, out.observations);
  env.for_each_env([&](int i) {
    std::vector<double> scratch = policy.scratch();
    for (int t = 0; t < steps; ++t) {
      const std::size_t tn = static_cast<std::size_t>(t) * N;
      float* action = out.actions + (tn + i) * A;
      policy.act(out.observations + (tn + i) * O, noise + (tn + i) * A, action, scratch);
      // Step t of the batch, as BatchedEnv::step writes it: the observation after the
      // step (or after the reset) is where step t + 1 acts; the final observation of an
      // ended episode is the step's next observation.
      BatchOutputs step{t + 1 < steps ? out.observations + (tn + N) * O : out.last_observations,
                        out.rewards + tn,
                        out.terminated + tn,
                        out.truncated + tn,
                        out.next_observations + tn * O,
                        out.fall_reasons + tn,
                        out.episode_seconds + tn,
                        out.conquered + tn};
      env.step_env(i, action, step);
      if (!step.terminated[i] && !step.truncated[i]) {
        const float* next = step.observations + i * O;
        std::copy(next, next + O, step.final_observations + i * O);
      }
    }
  });
}

}  // namespace cpgwalk::sim
