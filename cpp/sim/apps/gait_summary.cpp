#include "gait_summary.h"

#include <cmath>

#include "cpgwalk/sim/physics/physics_settings.h"
#include "json_writer.h"

namespace cpgwalk::apps {
namespace {

std::vector<double> as_list(const engine::BodyVelocity& v) { return {v.vx_mps, v.vy_mps, v.vtheta_rad_s}; }

}  // namespace

void write_step_adjustment(JsonWriter& j, const engine::StepAdjustment& sa) {
  if (!sa.enabled()) return;
  j.key("step_adjustment").begin_object();
  j.key("gain").value(sa.gain);
  j.key("max_m").value(sa.max_m);
  j.key("deadband_m").value(sa.deadband_m);
  j.end_object();
}

std::string gait_summary_json(const GaitSummary& s, const GaitOptions& o, const std::string& model_path) {
  JsonWriter j;
  j.begin_object();
  j.key("fell").value(s.fell);
  j.key("fall_reason");
  if (s.fell) j.value(s.fall_reason); else j.null();
  j.key("fall_detail");
  if (s.fell) j.value(s.fall_detail); else j.null();
  j.key("fall_time_s");
  if (s.fell) j.value(s.fall_time_s); else j.null();
  j.key("sim_seconds").value(s.sim_seconds);
  j.key("walk_seconds").value(s.walk_seconds);
  j.key("mean_velocity").numbers(as_list(s.mean_velocity));
  j.key("commanded_velocity").numbers(as_list(s.commanded_velocity));
  j.key("planned_velocity").numbers(as_list(s.planned_velocity));
  j.key("velocity_error").numbers({s.mean_velocity.vx_mps - s.commanded_velocity.vx_mps,
                                   s.mean_velocity.vy_mps - s.commanded_velocity.vy_mps,
                                   s.mean_velocity.vtheta_rad_s - s.commanded_velocity.vtheta_rad_s});
  j.key("distance_m").value(s.distance_m);
  j.key("net_distance_m").value(std::hypot(s.displacement_world_m[0], s.displacement_world_m[1]));
  j.key("displacement_world_m").numbers({s.displacement_world_m[0], s.displacement_world_m[1]});
  j.key("yaw_change_rad").value(s.yaw_change_rad);
  j.key("steps_taken").value(s.steps_taken);
  j.key("mean_step_duration_s").value(s.mean_step_duration_s);
  j.key("step_duration_std_s").value(s.step_duration_std_s);
  j.key("early_touchdowns").value(s.early_touchdowns);
  j.key("ik_failures").value(s.ik_failures);
  j.key("last_ik_failure");
  if (s.last_ik_failure.empty()) j.null(); else j.value(s.last_ik_failure);
  j.key("max_fit_rms_zmp_error_m").value(s.max_fit_rms_zmp_error_m);
  j.key("standing_base_height_m").value(s.standing_base_height_m);
  j.key("final_base_xyz_yaw").numbers({s.final_base[0], s.final_base[1], s.final_base[2], s.final_base[3]});
  j.key("segments").begin_array();
  for (const SegmentStats& seg : s.segments) {
    j.begin_object();
    j.key("t_start_s").value(seg.t_start_s);
    j.key("t_end_s").value(seg.t_end_s);
    j.key("schedule_line");
    if (seg.schedule_line > 0) j.value(seg.schedule_line); else j.null();
    j.key("commanded_velocity").numbers(as_list(seg.commanded));
    j.key("planned_velocity").numbers(as_list(seg.planned));
    j.key("mean_velocity").numbers(as_list(seg.measured));
    j.end_object();
  }
  j.end_array();
  j.key("scenario").value(o.scenario);
  j.key("seed").value(static_cast<unsigned long long>(o.seed));
  j.key("wall_seconds").value(s.wall_seconds);
  j.key("setup_seconds").value(s.setup_seconds);
  j.key("real_time_factor").value(s.real_time_factor);
  j.key("engine_updates").value(s.engine_updates);
  j.key("settings").begin_object();
  j.key("seconds").value(o.seconds);
  j.key("stand_seconds").value(o.stand_seconds);
  j.key("step_duration_s").value(o.step_duration_s);
  j.key("physics_dt_s").value(o.physics_dt_s);
  j.key("physics_steps_per_update").value(s.physics_steps_per_update);
  j.key("physics_preset").value(o.physics_preset);
  j.key("solver_iterations").value(o.solver_iterations);
  j.key("engine_period_s").value(s.engine_period_s);
  j.key("noise").value(o.noise);
  write_step_adjustment(j, o.step_adjustment);
  j.key("schedule");
  if (o.schedule_path.empty()) j.null(); else j.value(o.schedule_path);
  j.key("robot").value(o.robot_spec->name);
  j.key("model").value(model_path);
  j.key("params").begin_object();
  for (const auto& [name, value] : o.params) j.key(name).value(value);
  j.end_object();
  j.end_object();
  j.end_object();
  return j.str();
}

}  // namespace cpgwalk::apps
