// Rollouts in C++ (policy_rollout.h): the policy's arithmetic against a plain reference,
// its checks, and the rollout against the batch stepped one step at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "cpgwalk/sim/env/batched_env.h"
#include "cpgwalk/sim/env/policy_rollout.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

struct Net {
  std::vector<RolloutLayer> layers;
  std::vector<float> mean, std, action_std;
};

Net random_net(int obs, std::vector<int> hidden, int act, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n;
  Net net;
  int width = obs;
  hidden.push_back(act);
  for (int out : hidden) {
    RolloutLayer l{width, out, std::vector<float>(static_cast<std::size_t>(width) * out), std::vector<float>(out)};
    for (float& w : l.weight) w = n(rng) / std::sqrt(static_cast<float>(width));
    for (float& b : l.bias) b = 0.1f * n(rng);
    net.layers.push_back(l);
    width = out;
  }
  for (int k = 0; k < obs; ++k) {
    net.mean.push_back(0.3f * n(rng));
    net.std.push_back(0.5f + std::abs(n(rng)));
  }
  for (int k = 0; k < act; ++k) net.action_std.push_back(0.05f + 0.01f * k);
  return net;
}

// The same network in double throughout (no float rounding between layers).
std::vector<double> reference_mean(const Net& net, const std::vector<float>& raw, float clip) {
  std::vector<double> x;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    x.push_back(std::clamp((double(raw[k]) - net.mean[k]) / net.std[k], -double(clip), double(clip)));
  }
  for (std::size_t l = 0; l < net.layers.size(); ++l) {
    const RolloutLayer& L = net.layers[l];
    std::vector<double> y(L.outputs);
    for (int j = 0; j < L.outputs; ++j) {
      double s = L.bias[j];
      for (int k = 0; k < L.inputs; ++k) s += double(L.weight[std::size_t(j) * L.inputs + k]) * x[k];
      y[j] = l + 1 < net.layers.size() ? std::tanh(s) : s;
    }
    x = y;
  }
  return x;
}

TEST(RolloutPolicy, MeanAndActionMatchAPlainReference) {
  const Net net = random_net(20, {32, 16}, 5, 7);
  const RolloutPolicy p(net.layers, Activation::kTanh, net.mean, net.std, 3.0f, net.action_std);
  EXPECT_EQ(p.observation_size(), 20);
  EXPECT_EQ(p.action_size(), 5);
  std::mt19937 rng(1);
  std::normal_distribution<float> n;
  std::vector<double> scratch = p.scratch();
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<float> raw(20), noise(5), mean(5), action(5);
    for (float& v : raw) v = 2.0f * n(rng);  // some beyond the clip
    for (float& v : noise) v = n(rng);
    p.mean(raw.data(), mean.data(), scratch);
    p.act(raw.data(), noise.data(), action.data(), scratch);
    const std::vector<double> ref = reference_mean(net, raw, 3.0f);
    for (int j = 0; j < 5; ++j) {
      worst = std::max(worst, std::abs(mean[j] - ref[j]));
      EXPECT_EQ(action[j], mean[j] + noise[j] * net.action_std[j]);
    }
  }
  EXPECT_LT(worst, 1e-5);  // float32 rounding of three layers
  EXPECT_GT(worst, 0.0);   // the policy does round like torch's float32 layers, not in double
}

TEST(RolloutPolicy, RefusesBadInputsByName) {
  const Net net = random_net(4, {3}, 2, 1);
  auto message = [&](auto mutate) {
    Net bad = net;
    float clip = 10.0f;
    mutate(bad, clip);
    try {
      RolloutPolicy(bad.layers, Activation::kTanh, bad.mean, bad.std, clip, bad.action_std);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([](Net& b, float&) { b.layers[0].weight[2] = NAN; }).find("layer 0 weight[2] is not finite"),
            std::string::npos);
  EXPECT_NE(message([](Net& b, float&) { b.std[1] = 0; }).find("obs_std[1]"), std::string::npos);
  EXPECT_NE(message([](Net& b, float&) { b.action_std.pop_back(); }).find("action_std has 1"), std::string::npos);
  EXPECT_NE(message([](Net& b, float&) { b.layers[1].inputs = 4; }).find("layer 1 takes 4 inputs"), std::string::npos);
  EXPECT_NE(message([](Net&, float& c) { c = -1; }).find("obs_clip"), std::string::npos);
  EXPECT_THROW(activation_from_name("sigmoid"), std::invalid_argument);
}

std::vector<EnvConfig> mixed_configs() {
  std::vector<EnvConfig> cs;
  for (const char* s : {"a", "b", "b"}) {
    EnvConfig c;
    c.scenario = s;
    c.model_path = test::coman_urdf();
    c.physics = test::test_physics();
    c.max_episode_s = 0.5;  // episodes end inside the rollout: the auto-reset is exercised
    cs.push_back(c);
  }
  cs[2].push_force_n = 200.0;
  cs[2].push_interval_s = 0.2;
  return cs;
}

// The rollout is the batch stepped step by step with the same actions, bit for bit, and
// it does not depend on the number of threads.
TEST(PolicyRollout, EqualsSteppingTheBatchAndIgnoresThreads) {
  const Net net = random_net(kObservationSize, {24}, kActionSize, 3);
  const RolloutPolicy policy(net.layers, Activation::kTanh, net.mean, net.std, 10.0f, net.action_std);
  const int T = 60, N = 3, O = kObservationSize, A = kActionSize;
  std::mt19937 rng(5);
  std::normal_distribution<float> n;
  std::vector<float> noise(std::size_t(T) * N * A);
  for (float& v : noise) v = n(rng);

  struct Result {
    std::vector<float> obs, act, rew, next, last;
    std::vector<std::uint8_t> term, trunc;
  };
  auto rollout = [&](int threads) {
    BatchedEnv env(mixed_configs(), threads, 11);
    std::vector<float> start(std::size_t(N) * O);
    env.reset(std::nullopt, start.data());
    Result r{std::vector<float>(std::size_t(T) * N * O), std::vector<float>(std::size_t(T) * N * A),
             std::vector<float>(std::size_t(T) * N), std::vector<float>(std::size_t(T) * N * O),
             std::vector<float>(std::size_t(N) * O), std::vector<std::uint8_t>(std::size_t(T) * N),
             std::vector<std::uint8_t>(std::size_t(T) * N)};
    std::vector<std::int32_t> falls(std::size_t(T) * N), conq(std::size_t(T) * N);
    std::vector<float> secs(std::size_t(T) * N);
    run_policy_rollout(env, policy, start.data(), noise.data(), T,
                       {r.obs.data(), r.act.data(), r.rew.data(), r.term.data(), r.trunc.data(), r.next.data(),
                        falls.data(), secs.data(), conq.data(), r.last.data()});
    return r;
  };
  const Result one = rollout(1), two = rollout(2);
  EXPECT_EQ(one.obs, two.obs);
  EXPECT_EQ(one.act, two.act);
  EXPECT_EQ(one.rew, two.rew);
  EXPECT_EQ(one.next, two.next);
  EXPECT_EQ(one.term, two.term);
  EXPECT_EQ(one.trunc, two.trunc);

  // The same envs stepped by BatchedEnv::step with the policy's actions.
  BatchedEnv env(mixed_configs(), 2, 11);
  std::vector<float> obs(std::size_t(N) * O), rew(N), fin(std::size_t(N) * O), secs(N), actions(std::size_t(N) * A);
  std::vector<std::uint8_t> term(N), trunc(N);
  std::vector<std::int32_t> falls(N), conq(N);
  env.reset(std::nullopt, obs.data());
  std::vector<double> scratch = policy.scratch();
  int ended = 0;
  for (int t = 0; t < T; ++t) {
    for (int i = 0; i < N; ++i) {
      const std::size_t row = std::size_t(t) * N + i;
      ASSERT_TRUE(std::equal(obs.begin() + i * O, obs.begin() + (i + 1) * O, one.obs.begin() + row * O)) << t << " " << i;
      policy.act(obs.data() + i * O, noise.data() + row * A, actions.data() + i * A, scratch);
    }
    env.step(actions.data(), {obs.data(), rew.data(), term.data(), trunc.data(), fin.data(), falls.data(), secs.data(),
                              conq.data()});
    for (int i = 0; i < N; ++i) {
      const std::size_t row = std::size_t(t) * N + i;
      ASSERT_EQ(rew[i], one.rew[row]);
      ASSERT_EQ(term[i], one.term[row]);
      ASSERT_EQ(trunc[i], one.trunc[row]);
      const bool done = term[i] || trunc[i];
      ended += done;
      const float* next = (done ? fin.data() : obs.data()) + i * O;
      ASSERT_TRUE(std::equal(next, next + O, one.next.begin() + row * O)) << t << " " << i;
      for (int k = 0; k < A; ++k) ASSERT_EQ(actions[i * A + k], one.act[row * A + k]);
    }
  }
  EXPECT_EQ(obs, one.last);
  EXPECT_GE(ended, N);  // every env ended an episode (0.5 s = 25 steps) and was reset
}

TEST(PolicyRollout, RefusesNonFiniteNoiseBeforeStepping) {
  const Net net = random_net(kObservationSize, {8}, kActionSize, 3);
  const RolloutPolicy policy(net.layers, Activation::kTanh, net.mean, net.std, 10.0f, net.action_std);
  EnvConfig c;
  c.model_path = test::coman_urdf();
  c.physics = test::test_physics();
  BatchedEnv env(c, 1, 1, 2);
  std::vector<float> start(kObservationSize), noise(2 * kActionSize, 0.0f), buf(2 * kObservationSize),
      act(2 * kActionSize), small(2), last(kObservationSize);
  std::vector<std::uint8_t> flags(2);
  std::vector<std::int32_t> ints(2);
  env.reset(std::nullopt, start.data());
  noise[kActionSize + 3] = INFINITY;
  const RolloutOutputs out{buf.data(), act.data(), small.data(), flags.data(), flags.data(), buf.data(), ints.data(),
                           small.data(), ints.data(), last.data()};
  try {
    run_policy_rollout(env, policy, start.data(), noise.data(), 2, out);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("noise[1, 0, 3] is not finite"), std::string::npos) << e.what();
  }
  EXPECT_EQ(env.env(0).world().time_s(), 0.0);  // nothing moved
}

}  // namespace
}  // namespace cpgwalk::sim
