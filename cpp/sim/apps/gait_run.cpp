#include "gait_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/control/gait_meter.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/world/world.h"
#include "csv_writer.h"

namespace cpgwalk::apps {
namespace {

using Clock = std::chrono::steady_clock;


double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Heading of the base: the yaw of its x axis projected on the ground plane.
double heading_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

/// Angle between the base z axis and the world vertical.
double tilt_of(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0));
}

const char* foot_name(engine::Foot f) { return f == engine::Foot::kRight ? "right" : "left"; }

/// One schedule segment's walking: the shared gait meter (body-frame velocity, steps)
/// plus the time integrals of the commanded and of the engine's latched velocity.
struct Segment {
  sim::GaitMeter meter;
  double t_first_s = NAN, t_last_s = NAN, seconds = 0.0;
  // long double: 12000 sums of 0.2 * 0.005 still divide back to 0.2.
  long double cmd[3] = {0, 0, 0}, planned[3] = {0, 0, 0};
  int line = 0;

  /// Before the first update of the segment: the meter's reference pose.
  void start(const sim::BaseState& base, double t_s) {
    if (std::isfinite(t_first_s)) return;
    t_first_s = t_s;
    meter.record(base, engine::EngineOutput{}, t_s);  // no step starts in it: a baseline only
  }
  void add(const sim::BaseState& base, const engine::EngineOutput& out, double t_end_s,
           const engine::BodyVelocity& c, const engine::BodyVelocity& p, double dt_s) {
    meter.record(base, out, t_end_s);
    t_last_s = t_end_s;
    seconds += dt_s;
    const double cv[3] = {c.vx_mps, c.vy_mps, c.vtheta_rad_s}, pv[3] = {p.vx_mps, p.vy_mps, p.vtheta_rad_s};
    for (int i = 0; i < 3; ++i) {
      cmd[i] += static_cast<long double>(cv[i]) * dt_s;
      planned[i] += static_cast<long double>(pv[i]) * dt_s;
    }
  }
  engine::BodyVelocity measured() const {
    const Eigen::Vector3d v = meter.mean_body_velocity();
    return {v.x(), v.y(), v.z()};
  }
  engine::BodyVelocity average(const long double (&v)[3]) const {
    if (!(seconds > 0)) return {};
    const long double t = seconds;
    return {static_cast<double>(v[0] / t), static_cast<double>(v[1] / t), static_cast<double>(v[2] / t)};
  }
};

/// The steady velocity of the command the engine latched for the step in progress.
engine::BodyVelocity planned_velocity(const sim::WalkController& ctl) {
  const engine::StepPlan& step = ctl.engine().step_plan();
  if (ctl.last_output().state == engine::WalkState::kIdle || !(step.command.duration_s > 0)) return {};
  return engine::velocity_of_command(step.command);
}

/// The project's fall rule (sim::check_fall); fills the reason and returns true on a fall.
bool detect_fall(sim::World& world, GaitSummary& s) {
  const sim::FallRule rule;
  const sim::FallReason reason = sim::check_fall(world, rule);
  if (reason == sim::FallReason::kNone) return false;
  switch (reason) {
    case sim::FallReason::kDiverged: s.fall_reason = "diverged"; break;
    case sim::FallReason::kWater: s.fall_reason = "water"; break;
    case sim::FallReason::kNonFootContact: s.fall_reason = "non_foot_contact"; break;
    case sim::FallReason::kTooLow: s.fall_reason = "base_low"; break;
    case sim::FallReason::kTilted: s.fall_reason = "tilt"; break;
    case sim::FallReason::kNone: break;
  }
  // The measured values, for the reader of the summary.
  const sim::BaseState base = world.base_state();
  const double ground = world.terrain_height(base.position_m.x(), base.position_m.y());
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s (base %.3f m above the terrain, limit %.2f m; tilt %.3f rad, limit %.2f rad)",
                std::string(sim::to_string(reason)).c_str(), base.position_m.z() - ground,
                sim::min_base_height_m(world), tilt_of(base.orientation), rule.max_tilt_rad);
  s.fall_detail = buf;
  return true;
}

void write_csv_row(CsvWriter& csv, sim::WalkController& ctl, const engine::BodyVelocity& cmd,
                   double ground_at_start_m) {
  sim::World& world = ctl.world();
  const engine::EngineOutput& out = ctl.last_output();
  const engine::Pose2& plan = ctl.plan_in_world();
  const engine::BodyVelocity planned = planned_velocity(ctl);
  csv.cell(world.time_s()).cell(engine::to_string(out.state)).cell(foot_name(out.support_foot)).cell(out.phase);
  csv.cell(cmd.vx_mps).cell(cmd.vy_mps).cell(cmd.vtheta_rad_s);
  csv.cell(planned.vx_mps).cell(planned.vy_mps).cell(planned.vtheta_rad_s);
  const Eigen::Vector2d com = ctl.plan_to_world(out.com_m), zmp = ctl.plan_to_world(out.zmp_m);
  csv.cell(com.x()).cell(com.y()).cell(zmp.x()).cell(zmp.y());
  for (const engine::FootReference* f : {&out.right_foot, &out.left_foot}) {
    const Eigen::Vector2d p = ctl.plan_to_world(f->pose.position());
    csv.cell(p.x()).cell(p.y()).cell(ground_at_start_m + f->z_m)
        .cell(std::remainder(plan.yaw_rad + f->pose.yaw_rad, 2 * M_PI));
  }
  const sim::BaseState base = world.base_state();
  csv.cell(base.position_m.x()).cell(base.position_m.y()).cell(base.position_m.z())
      .cell(heading_of(base.orientation));
  const Eigen::Vector3d c = world.robot().com_position();
  csv.cell(c.x()).cell(c.y()).cell(c.z());
  // Ground truth (no noise): the CSV is for judging the gait, not what the engine saw.
  const sim::SensorReadings s = world.sensors(false);
  for (const sim::FootContact* f : {&s.right_foot, &s.left_foot}) {
    csv.cell(static_cast<long long>(f->in_contact)).cell(f->force_world_n.z());
    csv.cell(f->in_contact ? f->cop_world_m.x() : NAN).cell(f->in_contact ? f->cop_world_m.y() : NAN);
  }
  // The columns are named by role, so they hold role-space angles: the robot's joint angles
  // times its joint signs (COMAN's are +1, and x * 1.0 == x leaves its CSV as it was).
  const engine::JointTargets& targets = ctl.last_targets();
  const engine::JointSigns& sign = world.joint_signs();
  for (std::size_t j = 0; j < kJointCount; ++j) csv.cell(sign[j] * targets[j]);
  for (std::size_t j = 0; j < kJointCount; ++j) csv.cell(sign[j] * s.joint_pos_rad[static_cast<Eigen::Index>(j)]);
  csv.end_row();
}

}  // namespace

std::vector<std::string> gait_csv_columns() {
  std::vector<std::string> c = {"time_s", "state", "support_foot", "phase",
                                "cmd_vx_mps", "cmd_vy_mps", "cmd_vtheta_rad_s",
                                "plan_vx_mps", "plan_vy_mps", "plan_vtheta_rad_s",
                                "com_ref_x_m", "com_ref_y_m", "zmp_ref_x_m", "zmp_ref_y_m"};
  for (const char* f : {"rfoot", "lfoot"}) {
    for (const char* axis : {"_ref_x_m", "_ref_y_m", "_ref_z_m", "_ref_yaw_rad"}) c.push_back(std::string(f) + axis);
  }
  for (const char* n : {"base_x_m", "base_y_m", "base_z_m", "base_yaw_rad", "com_x_m", "com_y_m", "com_z_m"}) {
    c.push_back(n);
  }
  for (const char* f : {"r", "l"}) {
    c.push_back(std::string(f) + "foot_contact");
    c.push_back(std::string(f) + "foot_fz_n");
    c.push_back(std::string(f) + "cop_x_m");
    c.push_back(std::string(f) + "cop_y_m");
  }
  for (const std::string_view j : kJointNames) c.push_back("target_" + std::string(j) + "_rad");
  for (const std::string_view j : kJointNames) c.push_back("q_" + std::string(j) + "_rad");
  return c;
}

GaitSummary run_gait(const GaitOptions& o, const std::vector<ScheduleEntry>& schedule,
                     const std::string& model_path, std::ostream* csv_out, std::ostream* progress) {
  const Clock::time_point t_setup = Clock::now();
  GaitSummary s;

  sim::WorldConfig wc;
  wc.scenario = o.scenario;
  wc.seed = o.seed;
  wc.model_path = model_path;
  wc.robot = o.robot_spec.get();
  wc.physics = gait_physics(o);
  wc.observation_noise = o.noise;
  sim::World world(wc);

  sim::WalkControllerConfig cc;  // physics steps per update: derived from the time step
  cc.engine.step_adjustment = o.step_adjustment;
  sim::WalkController ctl(world, cc);
  // Parameters first, then reset: the standing pose depends on them (com_height, ...).
  for (const auto& [name, value] : o.params) {
    ctl.engine().parameters().set(engine::WalkParameters::from_name(name), value);
  }
  ctl.reset();

  const double period = ctl.update_period_s();
  s.engine_period_s = period;
  s.physics_steps_per_update = ctl.config().physics_steps_per_update;
  const long n_updates = std::max(1L, std::lround(o.seconds / period));
  const long n_stand = std::lround(o.stand_seconds / period);
  const Eigen::Vector3d start = world.scenario().start_xy_yaw();
  double ground_at_start = world.terrain_height(start.x(), start.y());
  if (!std::isfinite(ground_at_start)) ground_at_start = 0.0;

  std::unique_ptr<CsvWriter> csv;
  if (csv_out) csv = std::make_unique<CsvWriter>(*csv_out, gait_csv_columns());

  // Meters per schedule index (-1: the zero command before the first entry) and in total.
  std::map<int, Segment> segments;
  Segment total;
  sim::BaseState prev = world.base_state();
  Eigen::Vector2d walk_start_xy = prev.position_m.head<2>();
  double next_progress = o.progress_every_s;

  s.setup_seconds = seconds_since(t_setup);
  const Clock::time_point t0 = Clock::now();
  long k = 0;
  for (; k < n_updates; ++k) {
    const double t = k * period;  // sim time at the start of this update
    const bool walking = k >= n_stand;
    const int index = schedule_index_at(schedule, t);
    const engine::BodyVelocity cmd = index >= 0 ? schedule[index].velocity : engine::BodyVelocity{};
    if (k == n_stand) {
      const double ground = world.terrain_height(prev.position_m.x(), prev.position_m.y());
      s.standing_base_height_m = prev.position_m.z() - (std::isfinite(ground) ? ground : ground_at_start);
      walk_start_xy = prev.position_m.head<2>();
    }
    Segment& segment = segments[index];
    if (walking) {
      total.start(prev, t);
      segment.start(prev, t);
      segment.line = index >= 0 ? schedule[index].line : 0;
    }
    ctl.engine().set_command(engine::command_from_velocity(cmd.vx_mps, cmd.vy_mps, cmd.vtheta_rad_s, o.step_duration_s));
    ctl.engine().set_walking(walking);
    ctl.step();
    const engine::EngineOutput& out = ctl.last_output();
    if (out.step_started) {
      s.max_fit_rms_zmp_error_m = std::max(s.max_fit_rms_zmp_error_m, ctl.engine().step_plan().fit_rms_zmp_error_m);
    }
    const sim::BaseState now = world.base_state();
    if (walking) {
      const engine::BodyVelocity planned = planned_velocity(ctl);
      total.add(now, out, t + period, cmd, planned, period);
      segment.add(now, out, t + period, cmd, planned, period);
    }
    prev = now;

    if (csv && k % o.csv_every == 0) write_csv_row(*csv, ctl, cmd, ground_at_start);

    if (detect_fall(world, s)) {
      s.fell = true;
      s.fall_time_s = world.time_s();
      ++k;
      break;
    }
    if (progress && world.time_s() >= next_progress - 1e-9) {
      char line[200];
      std::snprintf(line, sizeof line, "t=%8.2f s  distance=%7.3f m  state=%-18s steps=%ld  base_z=%.3f m\n",
                    world.time_s(), total.meter.distance_m(), std::string(engine::to_string(out.state)).c_str(),
                    out.steps, now.position_m.z());
      *progress << line << std::flush;
      next_progress += o.progress_every_s;
    }
  }
  s.wall_seconds = seconds_since(t0);
  s.engine_updates = k;
  s.sim_seconds = world.time_s();
  s.real_time_factor = s.wall_seconds > 0 ? s.sim_seconds / s.wall_seconds : NAN;

  const engine::EngineOutput& out = ctl.last_output();
  s.ik_failures = out.ik_failures;
  s.last_ik_failure = out.last_ik_failure;
  s.walk_seconds = total.seconds;
  s.mean_velocity = total.measured();
  s.commanded_velocity = total.average(total.cmd);
  s.planned_velocity = total.average(total.planned);
  s.distance_m = total.meter.distance_m();
  s.yaw_change_rad = s.mean_velocity.vtheta_rad_s * total.seconds;
  const Eigen::Vector2d disp = total.seconds > 0 ? Eigen::Vector2d(prev.position_m.head<2>() - walk_start_xy)
                                                 : Eigen::Vector2d::Zero();
  s.displacement_world_m[0] = disp.x();
  s.displacement_world_m[1] = disp.y();
  s.final_base[0] = prev.position_m.x();
  s.final_base[1] = prev.position_m.y();
  s.final_base[2] = prev.position_m.z();
  s.final_base[3] = heading_of(prev.orientation);
  s.steps_taken = total.meter.steps();
  s.early_touchdowns = total.meter.early_touchdowns();
  // Step durations come from consecutive step starts; fewer than two starts: undefined.
  const bool timed = s.steps_taken >= 2;
  s.mean_step_duration_s = timed ? total.meter.mean_step_duration_s() : NAN;
  s.step_duration_std_s = timed ? total.meter.step_duration_std_s() : NAN;

  for (const auto& [index, seg] : segments) {
    if (!(seg.seconds > 0)) continue;  // a segment entirely within the standing phase
    SegmentStats st;
    st.t_start_s = seg.t_first_s;
    st.t_end_s = seg.t_last_s;
    st.schedule_line = seg.line;
    st.commanded = seg.average(seg.cmd);
    st.planned = seg.average(seg.planned);
    st.measured = seg.measured();
    s.segments.push_back(st);
  }
  return s;
}

}  // namespace cpgwalk::apps
