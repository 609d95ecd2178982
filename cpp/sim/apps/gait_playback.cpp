// cpgwalk-gait: COMAN walking in a scenario under the baseline walk engine, from the
// command line, without Python. Writes a JSON summary and optionally a per-update CSV.
// See gait_options.cpp (gait_usage) for the flags, the schedule format and the fall rule.
#include <exception>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "asset_locator.h"
#include "atomic_file.h"
#include "gait_options.h"
#include "gait_run.h"
#include "gait_summary.h"
#include "policy_run.h"
#include "schedule.h"

namespace {

constexpr int kExitRuntimeError = 1;
constexpr int kExitUsage = 2;

int run(int argc, char** argv) {
  using namespace cpgwalk::apps;
  const GaitOptions o = parse_gait_options(std::vector<std::string>(argv + 1, argv + argc));
  if (o.help) {
    std::cout << gait_usage();
    return 0;
  }

  std::vector<ScheduleEntry> schedule;
  if (o.schedule_path.empty()) {
    schedule.push_back({0.0, {o.vx_mps, o.vy_mps, o.vtheta_rad_s}, 0});
  } else {
    const double t_step = o.step_duration_s;
    const cpgwalk::engine::CommandLimits& limits = o.robot_spec->command_limits;
    schedule = load_schedule(o.schedule_path, [t_step, &limits](const cpgwalk::engine::BodyVelocity& v) {
      return velocity_violation(v.vx_mps, v.vy_mps, v.vtheta_rad_s, t_step, limits);
    });
  }

  std::string model = o.model_path;
  if (model.empty() && o.robot_spec->name != "coman") {
    // The URDF the robot file names. (COMAN keeps the search below, with its
    // $CPGWALK_ASSETS override: the binary as it was before robots could be chosen.)
    model = o.robot_spec->resolved_urdf_path();
    if (!is_regular_file(model)) {
      throw UsageError("--robot " + o.robot + ": its URDF '" + model + "' (" + o.robot_spec->source +
                       ") is not a readable file; pass --model PATH");
    }
  } else if (model.empty()) {
    std::vector<std::string> searched;
    model = find_coman_model(&searched);
    if (model.empty()) {
      std::ostringstream msg;
      msg << "cannot find the COMAN model (pass --model PATH or set CPGWALK_ASSETS to the assets "
             "directory); looked for:";
      for (const std::string& s : searched) msg << "\n  " << s;
      throw UsageError(msg.str());
    }
  } else {
    std::ifstream probe(model);
    if (!is_regular_file(model) || !probe) throw UsageError("--model: cannot read '" + model + "'");
  }

  // An output that is also an input (or another output) would be destroyed: refuse it first.
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"--policy", o.policy_path}, {"--schedule", o.schedule_path}, {"--model", model}};
  const std::vector<std::pair<std::string, std::string>> outputs = {{"--csv", o.csv_path},
                                                                    {"--summary", o.summary_path}};
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, path] = outputs[i];
    if (path.empty()) continue;
    for (const auto& [in_flag, in_path] : inputs) {
      if (!in_path.empty() && same_file(path, in_path)) {
        throw UsageError(flag + " " + path + ": is the input " + in_flag + " " + in_path +
                         "; writing it would destroy it (give another output file)");
      }
    }
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      if (!outputs[j].second.empty() && same_file(path, outputs[j].second)) {
        throw UsageError(flag + " " + path + " and " + outputs[j].first + " " + outputs[j].second +
                         ": the same file for two outputs");
      }
    }
  }

  // Open the outputs before the run, so that a bad path fails in a second, not after it.
  auto open_output = [](const std::string& flag, const std::string& path) -> std::unique_ptr<AtomicFile> {
    if (path.empty()) return nullptr;
    try {
      return std::make_unique<AtomicFile>(path);
    } catch (const std::runtime_error& e) {
      throw UsageError(flag + ": " + e.what());
    }
  };
  const std::unique_ptr<AtomicFile> csv_file = open_output("--csv", o.csv_path);
  const std::unique_ptr<AtomicFile> summary_file = open_output("--summary", o.summary_path);

  if (!o.policy_path.empty()) {
    if (!o.quiet) std::cerr << "cpgwalk-gait: policy " << o.policy_path << ", scenario " << o.scenario << "\n";
    PolicySummary ps;
    try {
      ps = run_policy(o, model, o.quiet ? nullptr : &std::cerr);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--policy: ") + e.what());
    }
    const std::string json = policy_summary_json(ps, o, model);
    if (summary_file) {
      summary_file->stream() << json;
      summary_file->commit();
    } else {
      std::cout << json << std::flush;
    }
    return 0;
  }
  if (!o.quiet) {
    std::cerr << "cpgwalk-gait: scenario " << o.scenario << ", seed " << o.seed << ", " << o.seconds
              << " s, model " << model << "\n";
  }
  const GaitSummary summary =
      run_gait(o, schedule, model, csv_file ? &csv_file->stream() : nullptr, o.quiet ? nullptr : &std::cerr);
  const std::string json = gait_summary_json(summary, o, model);
  if (csv_file) csv_file->commit();
  if (summary_file) {
    summary_file->stream() << json;
    summary_file->commit();
  } else {
    std::cout << json << std::flush;
  }
  if (!o.quiet) {
    std::cerr << "cpgwalk-gait: " << (summary.fell ? "FELL (" + summary.fall_reason + ") at " +
                                                         std::to_string(summary.fall_time_s) + " s"
                                                   : std::string("did not fall"))
              << ", distance " << summary.distance_m << " m, mean vx " << summary.mean_velocity.vx_mps
              << " m/s, real-time factor " << summary.real_time_factor << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const cpgwalk::apps::UsageError& e) {
    std::cerr << "cpgwalk-gait: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "cpgwalk-gait: runtime error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
}
