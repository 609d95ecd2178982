// cpgwalk-footholds: the walk of cpgwalk-gait (its options, a constant command) with one
// CSV row per engine update that says where the distance walked comes from: the soles'
// measured world poses beside the engine's plan, and the swing sole in the support sole's
// frame four ways (the engine's plan, the leg FK of the joint targets, the leg FK of the
// measured joint angles, the measured world poses). A difference between the targets' and
// the measured angles' placement is the servos' tracking error; between the measured
// angles' and the world's, the model's FK error; a support sole moving in the world, slip.
// Each leg joint's own share of the tracking error is in its *_dx/_dy columns.
// tools/foothold_budget.py sums a file up step by step. A diagnostic of the build tree,
// not installed.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "asset_locator.h"
#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/leg_kinematics.h"
#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/world/world.h"
#include "gait_options.h"

namespace {

using namespace cpgwalk;

// A leg joint's role without its side: the right leg's joint name less its leading 'R'.
std::string leg_role(int k) { return std::string(kJointNames[kRightLegFirst + k].substr(1)); }

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0))};
}

double yaw_of(const Eigen::Isometry3d& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }

void header() {
  std::printf("t_s,state,support,steps,step_started,early_touchdown");
  for (const char* f : {"r", "l"}) {
    for (const char* c : {"x", "y", "z", "roll", "pitch", "yaw", "ref_x", "ref_y", "ref_z", "fz"}) std::printf(",%s_%s", f, c);
  }
  for (const char* c : {"base_x", "base_y", "base_z", "base_roll", "base_pitch", "base_yaw", "com_x", "com_y", "com_z",
                        "com_ref_x", "com_ref_y"}) {
    std::printf(",%s", c);
  }
  for (const char* c : {"plan_x", "plan_y", "plan_yaw", "target_x", "target_y", "target_z", "target_yaw", "measured_x",
                        "measured_y", "measured_z", "measured_yaw", "world_x", "world_y", "world_z", "world_yaw"}) {
    std::printf(",rel_%s", c);
  }
  for (const char* leg : {"sup", "sw"}) {
    for (int k = 0; k < kLegJointCount; ++k) {
      const std::string role = leg_role(k);
      const char* j = role.c_str();
      std::printf(",%s%s_dx,%s%s_dy,%s%s_tau_share,%s%s_err", leg, j, leg, j, leg, j, leg, j);
    }
  }
  std::printf("\n");
}

int run(int argc, char** argv) {
  const apps::GaitOptions o = apps::parse_gait_options(std::vector<std::string>(argv + 1, argv + argc));
  if (o.help) {
    std::cout << "cpgwalk-footholds: cpgwalk-gait's flags (a constant command; --summary, --csv and --policy\n"
                 "are not used); one CSV row per engine update on stdout (see the source's header).\n";
    return 0;
  }
  std::string model = o.model_path;
  if (model.empty()) model = o.robot_spec->name == "coman" ? apps::find_coman_model(nullptr) : o.robot_spec->resolved_urdf_path();
  sim::WorldConfig wc;
  wc.scenario = o.scenario;
  wc.seed = o.seed;
  wc.model_path = model;
  wc.robot = o.robot_spec.get();
  wc.physics = apps::gait_physics(o);
  wc.observation_noise = o.noise;
  sim::World world(wc);
  sim::WalkController ctl(world, sim::WalkControllerConfig{});
  for (const auto& [name, value] : o.params) ctl.engine().parameters().set(engine::WalkParameters::from_name(name), value);
  ctl.reset();

  const auto& m = world.robot().model();
  const sim::NamedFrame& right_sole = m.frame(o.robot_spec->right_sole_frame);
  const sim::NamedFrame& left_sole = m.frame(o.robot_spec->left_sole_frame);
  const engine::JointSigns& sign = world.joint_signs();
  const engine::LegGeometry& legs = ctl.engine().config().robot.legs;
  const Eigen::VectorXd effort = world.robot().effort_limits_urdf();
  const long n = std::lround(o.seconds / ctl.update_period_s());
  const long n_stand = std::lround(o.stand_seconds / ctl.update_period_s());
  header();
  for (long k = 0; k < n; ++k) {
    ctl.engine().set_command(engine::command_from_velocity(o.vx_mps, o.vy_mps, o.vtheta_rad_s, o.step_duration_s));
    ctl.engine().set_walking(k >= n_stand);
    ctl.step();
    const engine::EngineOutput& out = ctl.last_output();
    const sim::SensorReadings s = world.sensors(false);
    const bool right_support = out.support_foot == engine::Foot::kRight;
    std::printf("%.4f,%d,%d,%ld,%d,%d", world.time_s(), static_cast<int>(out.state), right_support ? 0 : 1, out.steps,
                out.step_started ? 1 : 0, out.early_touchdown ? 1 : 0);
    for (int f = 0; f < 2; ++f) {
      const Eigen::Isometry3d p = world.robot().frame_pose(f == 0 ? right_sole : left_sole);
      const Eigen::Vector3d rpy = rpy_of(p.linear());
      const engine::FootReference& ref = f == 0 ? out.right_foot : out.left_foot;
      const Eigen::Vector2d r = ctl.plan_to_world(ref.pose.position());
      std::printf(",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3f", p.translation().x(), p.translation().y(),
                  p.translation().z(), rpy.x(), rpy.y(), rpy.z(), r.x(), r.y(), ref.z_m,
                  (f == 0 ? s.right_foot : s.left_foot).force_world_n.z());
    }
    const sim::BaseState b = world.base_state();
    const Eigen::Vector3d brpy = rpy_of(b.orientation.toRotationMatrix());
    const Eigen::Vector3d c = world.robot().com_position();
    const Eigen::Vector2d cr = ctl.plan_to_world(out.com_m);
    std::printf(",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", b.position_m.x(), b.position_m.y(),
                b.position_m.z(), brpy.x(), brpy.y(), brpy.z(), c.x(), c.y(), c.z(), cr.x(), cr.y());

    // The swing sole in the support sole's frame. `measured_joint` (a vector index, or -1)
    // takes that one joint's measured angle into the targets' FK.
    int measured_joint = -1;
    auto sole_in_waist = [&](bool targets, bool right) {
      engine::LegAngles q;
      const int first = right ? kRightLegFirst : kLeftLegFirst;
      for (int i = 0; i < kLegJointCount; ++i) {
        const int j = first + i;
        const bool target = targets && j != measured_joint;
        q[i] = sign[j] * (target ? ctl.last_targets()[j] : s.joint_pos_rad[j]);  // role space
      }
      return engine::leg_fk(q, right ? -1 : 1, legs);
    };
    auto swing_in_support = [&](bool targets) {
      return Eigen::Isometry3d(sole_in_waist(targets, right_support).inverse() * sole_in_waist(targets, !right_support));
    };
    const Eigen::Isometry3d target = swing_in_support(true), measured = swing_in_support(false);
    const Eigen::Isometry3d sup_world = world.robot().frame_pose(right_support ? right_sole : left_sole);
    const Eigen::Isometry3d sw_world = world.robot().frame_pose(right_support ? left_sole : right_sole);
    const Eigen::Isometry3d in_world = sup_world.inverse() * sw_world;
    const engine::Pose2 plan = (right_support ? out.right_foot : out.left_foot)
                                   .pose.inverse()
                                   .compose((right_support ? out.left_foot : out.right_foot).pose);
    std::printf(",%.6f,%.6f,%.6f", plan.x_m, plan.y_m, plan.yaw_rad);
    for (const Eigen::Isometry3d* p : {&target, &measured, &in_world}) {
      std::printf(",%.6f,%.6f,%.6f,%.6f", p->translation().x(), p->translation().y(), p->translation().z(), yaw_of(*p));
    }
    const Eigen::VectorXd& tau = world.robot().joint_torques();
    for (int leg = 0; leg < 2; ++leg) {
      const bool right = leg == 0 ? right_support : !right_support;
      for (int i = 0; i < kLegJointCount; ++i) {
        const int j = (right ? kRightLegFirst : kLeftLegFirst) + i;
        measured_joint = j;
        const Eigen::Vector3d d = swing_in_support(true).translation() - target.translation();
        std::printf(",%.6f,%.6f,%.4f,%.6f", d.x(), d.y(), tau[j] / effort[j],
                    sign[j] * (s.joint_pos_rad[j] - ctl.last_targets()[j]));
      }
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cpgwalk-footholds: " << e.what() << "\n";
    return 1;
  }
}
