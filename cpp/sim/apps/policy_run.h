// cpgwalk-gait --policy: a trained residual policy (plain-text MLP export) driving the
// learning environment, i.e. the paper's full framework, without Python.
#pragma once

#include <string>

#include "gait_options.h"

namespace cpgwalk::apps {

struct PolicySummary {
  bool fell = false;
  std::string fall_reason;
  double episode_s = 0.0, reward = 0.0, reward_per_s = 0.0;
  int objectives_conquered = 0;
  double distance_m = 0.0;
  double wall_seconds = 0.0, real_time_factor = 0.0;
};

/// Runs one episode of `options.seconds` (the time cap) in the scenario, with pushes of
/// `options.push_force_n` every 4 s and the observation noise. Throws std::runtime_error
/// for an unreadable or mismatched policy file.
PolicySummary run_policy(const GaitOptions& options, const std::string& model_path, std::ostream* progress);

std::string policy_summary_json(const PolicySummary& s, const GaitOptions& o, const std::string& model_path);

}  // namespace cpgwalk::apps
