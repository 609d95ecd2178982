// The cpgwalk-gait run loop: builds the world and the baseline WalkController, stands,
// walks under a command schedule, detects falls (sim::check_fall), streams CSV rows and
// measures what the summary reports (sim::GaitMeter, in total and per segment).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "cpgwalk/engine/velocity_command.h"
#include "gait_options.h"
#include "schedule.h"

namespace cpgwalk::apps {

/// Measured over one schedule segment (or the zero-command time before the first).
struct SegmentStats {
  double t_start_s = 0.0, t_end_s = 0.0;  // the walking part of the segment, sim time
  int schedule_line = 0;                   // 0: before the first entry / constant command
  engine::BodyVelocity commanded, planned, measured;
};

struct GaitSummary {
  bool fell = false;
  /// "" or one of diverged, water, non_foot_contact, base_low, tilt (sim::check_fall's
  /// reasons, checked in that order after every engine update).
  std::string fall_reason;
  std::string fall_detail;  // a sentence with the measured values
  double fall_time_s = 0.0;
  double sim_seconds = 0.0, walk_seconds = 0.0;
  engine::BodyVelocity mean_velocity, commanded_velocity;
  /// Time average of the engine's latched command (after its lag filter) as a velocity:
  /// the gap to commanded_velocity is the filter's ramp, the rest is tracking error.
  engine::BodyVelocity planned_velocity;
  double distance_m = 0.0;           // path length of the base while walking (sim::GaitMeter)
  double displacement_world_m[2] = {0.0, 0.0};  // base, walk start to end, world frame
  double yaw_change_rad = 0.0;       // unwrapped, over the walking time
  long steps_taken = 0;
  double mean_step_duration_s = 0.0, step_duration_std_s = 0.0;  // NaN with < 2 step starts
  long early_touchdowns = 0, ik_failures = 0;
  std::string last_ik_failure;
  double max_fit_rms_zmp_error_m = 0.0;
  double standing_base_height_m = 0.0;  // base above the terrain when walking started
  double final_base[4] = {0.0, 0.0, 0.0, 0.0};  // x, y, z (m), yaw (rad), world
  long engine_updates = 0;
  double engine_period_s = 0.0;
  int physics_steps_per_update = 0;
  double wall_seconds = 0.0, setup_seconds = 0.0, real_time_factor = 0.0;
  std::vector<SegmentStats> segments;
};


/// The CSV header, in column order (see --help).
std::vector<std::string> gait_csv_columns();

/// Runs the scenario. `schedule` must be non-empty and already validated (a constant
/// command is one entry at t = 0). `csv` (may be null) receives the header and the rows;
/// `progress` (may be null) the progress lines. Throws std::runtime_error on a failure
/// of the simulation itself (model file unreadable, engine exception).
GaitSummary run_gait(const GaitOptions& options, const std::vector<ScheduleEntry>& schedule,
                     const std::string& model_path, std::ostream* csv, std::ostream* progress);

}  // namespace cpgwalk::apps
