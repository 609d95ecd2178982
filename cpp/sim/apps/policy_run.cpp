#include "policy_run.h"

#include <array>
#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/env/mlp_policy.h"
#include "gait_run.h"
#include "gait_summary.h"
#include "json_writer.h"

namespace cpgwalk::apps {

PolicySummary run_policy(const GaitOptions& o, const std::string& model_path, std::ostream* progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::MlpPolicy policy(o.policy_path);
  if (policy.observation_size() != sim::kObservationSize || policy.action_size() != sim::kActionSize) {
    throw std::runtime_error(o.policy_path + ": policy takes " + std::to_string(policy.observation_size()) +
                             " observations and gives " + std::to_string(policy.action_size()) +
                             " actions; this build's environment has " + std::to_string(sim::kObservationSize) +
                             " and " + std::to_string(sim::kActionSize));
  }
  sim::EnvConfig cfg;
  cfg.scenario = o.scenario;
  cfg.robot = o.robot_spec;
  cfg.model_path = model_path;
  cfg.physics = gait_physics(o);
  cfg.max_episode_s = o.seconds;
  cfg.push_force_n = o.push_force_n;
  cfg.observation_noise = o.noise;
  cfg.step_adjustment = o.step_adjustment;
  sim::LocomotionEnv env(cfg, o.seed);
  std::array<float, sim::kObservationSize> obs{};
  env.reset(o.seed, obs.data());
  PolicySummary s;
  Eigen::VectorXd raw(sim::kObservationSize);
  std::array<float, sim::kActionSize> action{};
  Eigen::Vector3d last = env.robot_xy_yaw();
  double next_report = o.progress_every_s;
  for (;;) {
    for (int i = 0; i < sim::kObservationSize; ++i) raw[i] = obs[i];
    const Eigen::VectorXd a = policy.act(raw);
    for (int i = 0; i < sim::kActionSize; ++i) action[i] = static_cast<float>(a[i]);
    bool terminated = false, truncated = false;
    sim::StepInfo info;
    s.reward += env.step(action.data(), obs.data(), terminated, truncated, info);
    const Eigen::Vector3d now = env.robot_xy_yaw();
    s.distance_m += std::hypot(now.x() - last.x(), now.y() - last.y());
    last = now;
    s.episode_s = info.episode_s;
    s.objectives_conquered = info.conquered;
    if (progress && info.episode_s >= next_report) {
      *progress << "t " << info.episode_s << " s, reward " << s.reward << ", objectives " << info.conquered << "\n";
      next_report += o.progress_every_s;
    }
    if (terminated || truncated) {
      s.fell = terminated;
      s.fall_reason = terminated ? std::string(sim::to_string(info.fall)) : "";
      break;
    }
  }
  s.reward_per_s = s.episode_s > 0 ? s.reward / s.episode_s : 0.0;
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.real_time_factor = s.wall_seconds > 0 ? s.episode_s / s.wall_seconds : 0.0;
  return s;
}

std::string policy_summary_json(const PolicySummary& s, const GaitOptions& o, const std::string& model_path) {
  JsonWriter w;
  w.begin_object();
  w.key("mode").value("policy");
  w.key("policy").value(o.policy_path);
  w.key("scenario").value(o.scenario);
  w.key("seed").value(static_cast<unsigned long long>(o.seed));
  w.key("robot").value(o.robot_spec->name);
  w.key("model").value(model_path);
  w.key("physics_preset").value(o.physics_preset);
  w.key("push_force_n").value(o.push_force_n);
  w.key("observation_noise").value(o.noise);
  write_step_adjustment(w, o.step_adjustment);
  w.key("time_cap_s").value(o.seconds);
  w.key("fell").value(s.fell);
  w.key("fall_reason").value(s.fall_reason);
  w.key("sim_seconds").value(s.episode_s);
  w.key("reward").value(s.reward);
  w.key("reward_per_s").value(s.reward_per_s);
  w.key("objectives_conquered").value(s.objectives_conquered);
  w.key("distance_m").value(s.distance_m);
  w.key("wall_seconds").value(s.wall_seconds);
  w.key("real_time_factor").value(s.real_time_factor);
  w.end_object();
  return w.str();
}

}  // namespace cpgwalk::apps
