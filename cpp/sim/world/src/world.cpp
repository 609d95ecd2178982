#include "cpgwalk/sim/world/world.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/joint_signs.h"
#include "cpgwalk/sim/physics/bullet_eigen.h"

namespace cpgwalk::sim {
namespace {

void validate(const PhysicsSettings& p) {
  if (!(p.time_step_s > 0.0 && p.time_step_s <= kMaxTimeStep_s)) {
    std::ostringstream msg;
    msg << "physics.time_step_s must be in (0, " << kMaxTimeStep_s << "] s, got " << p.time_step_s;
    throw std::invalid_argument(msg.str());
  }
  if (p.solver_iterations < 1 || p.solver_iterations > 1000) {
    throw std::invalid_argument("physics.solver_iterations must be in [1, 1000], got " +
                                std::to_string(p.solver_iterations));
  }
  // 0 (weightless tests) up to about 3 g: beyond it the servos and contacts are far outside
  // what they were tuned for, and NaN or a huge value diverges on the first step.
  if (!(p.gravity_mps2 >= 0.0 && p.gravity_mps2 <= 30.0)) {
    throw std::invalid_argument("physics.gravity_mps2 must be in [0, 30] m/s^2, got " +
                                std::to_string(p.gravity_mps2));
  }
  if (!(p.articulated_warmstarting_factor >= 0.0 && p.articulated_warmstarting_factor <= 1.0)) {
    throw std::invalid_argument("physics.articulated_warmstarting_factor must be in [0, 1], got " +
                                std::to_string(p.articulated_warmstarting_factor));
  }
  if (!(p.global_cfm >= 0.0 && p.global_cfm <= 1.0)) {
    throw std::invalid_argument("physics.global_cfm must be in [0, 1], got " + std::to_string(p.global_cfm));
  }
}

MultiBodyRobot::Options robot_options(const WorldConfig& c) {
  MultiBodyRobot::Options o;
  o.fixed_base = c.fixed_base;
  if (c.robot) {
    // The robot file: [[joints]] in vector order, [legs] roots.
    const RobotSpec& robot = *c.robot;
    for (const JointSpec& j : robot.joints) o.joint_order.push_back(j.name);
    o.right_leg_roots = {robot.right_leg_root};
    o.left_leg_roots = {robot.left_leg_root};
    if (c.physics.self_collision_below_knees_only) {
      // The leg groups start at the knees: only the shanks and feet self-collide (the
      // thighs join the body's group, which meets only the terrain).
      o.right_leg_roots = {robot.joints.at(robot.joint_with_role(kRKneeSag)).name};
      o.left_leg_roots = {robot.joints.at(robot.joint_with_role(kLKneeSag)).name};
    }
  }
  return o;
}

/// One field of the robot's servo gains per joint, in its vector order (the robot file
/// resolves each joint's own gains or the [servo] defaults).
Eigen::VectorXd servo_gains(const RobotSpec& robot, double JointSpec::*field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(robot.joints.size()));
  for (std::size_t j = 0; j < robot.joints.size(); ++j) v[static_cast<Eigen::Index>(j)] = robot.joints[j].*field;
  return v;
}


}  // namespace

World::World(const WorldConfig& config) : config_(config), rng_(config.seed) {
  validate(config_.physics);
  if (config_.observation_noise < 0.0 || config_.observation_noise >= 1.0) {
    throw std::invalid_argument("observation_noise must be in [0, 1), got " +
                                std::to_string(config_.observation_noise));
  }
  scenario_ = make_scenario(config_.scenario);  // validates the name before any work
  // The robot file's changes to its URDF's model (none for COMAN: its model is the URDF's).
  const ArticulatedModel model =
      build_articulated_model(parse_urdf_file(config_.model_path), config_.robot ? config_.robot->model : ModelOptions{});

  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  dynamics_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                         solver_.get(), collision_config_.get());
  dynamics_->setGravity(btVector3(0, 0, -config_.physics.gravity_mps2));
  btContactSolverInfo& info = dynamics_->getSolverInfo();
  info.m_numIterations = config_.physics.solver_iterations;
  info.m_erp = config_.physics.erp;
  info.m_erp2 = config_.physics.erp;
  info.m_frictionERP = config_.physics.friction_erp;
  info.m_linearSlop = config_.physics.linear_slop_m;
  info.m_warmstartingFactor = config_.physics.warmstarting_factor;
  if (config_.physics.articulated_warmstarting_factor > 0.0) {
    info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    info.m_articulatedWarmstartingFactor = config_.physics.articulated_warmstarting_factor;
  }
  info.m_globalCfm = config_.physics.global_cfm;
  info.m_leastSquaresResidualThreshold = config_.physics.residual_threshold;
  info.m_minimumSolverBatchSize = config_.physics.minimum_solver_batch_size;
  if (config_.physics.pyramid_friction) info.m_solverMode |= SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;

  scenario_->build(*dynamics_, config_.physics, rng_);
  robot_ = std::make_unique<MultiBodyRobot>(model, *dynamics_, config_.physics, robot_options(config_));

  if (config_.robot) {
    const RobotSpec& spec = *config_.robot;
    // From the model simulated here (a --model URDF included), before anything is placed.
    joint_signs_ = derive_joint_signs(spec, model);
    leg_limits_ = derive_leg_limits(spec, model, joint_signs_);
    const engine::JointTargets pose = standing_pose_rad(spec, joint_signs_, leg_limits_);
    nominal_pose_ = Eigen::Map<const Eigen::VectorXd>(pose.data(), static_cast<Eigen::Index>(pose.size()));
    right_foot_body_ = model.frame(spec.right_sole_frame).body;
    left_foot_body_ = model.frame(spec.left_sole_frame).body;
    imu_frame_ = model.frame(spec.imu_frame);
    torso_frame_ = model.frame(spec.torso_frame);
    if (imu_frame_.body != 0) {
      throw ModelError(model.source + ": the IMU frame must be on the base link");
    }
    for (int b : {right_foot_body_, left_foot_body_}) {
      auto* col = robot_->multibody()->getLink(b - 1).m_collider;
      col->setFriction(config_.physics.foot_friction);
      if (config_.physics.friction_anchor) {
        col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
      }
    }
    robot_->set_gains(servo_gains(spec, &JointSpec::kp_nm_per_rad), servo_gains(spec, &JointSpec::kd_nms_per_rad));
    if (config_.physics.servo_rows_on_legs) {
      std::vector<int> legs;
      for (int j = 0; j < kNumJoints; ++j) {
        if (is_leg_joint(j)) legs.push_back(j);
      }
      robot_->set_solver_servo_joints(legs);
    }
  } else {
    imu_frame_ = model.frames.front();
    torso_frame_ = model.frames.front();
  }
  torso_body_ = torso_frame_.body;
  reset_robot();
}

World::~World() {
  robot_.reset();
  scenario_->destroy(*dynamics_);
}

void World::reset_robot() {
  time_s_ = 0.0;
  steps_ = 0;
  diverged_ = false;
  push_steps_left_ = 0;
  contacts_scanned_at_ = -1;
  scenario_->update(0.0, 0.0);
  if (config_.robot) {
    const Eigen::Vector3d start = scenario_->start_xy_yaw();
    place_robot_on_ground(start.x(), start.y(), start.z(), nominal_pose_);
  } else {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = config_.base_position_m;
    robot_->reset(base, Eigen::VectorXd::Zero(robot_->num_joints()));
  }
  imu_prev_velocity_ = imu_velocity();
  imu_accel_world_.setZero();
}

void World::place_robot_on_ground(double x, double y, double yaw, const Eigen::VectorXd& q) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  base.translation() = Eigen::Vector3d(x, y, 0.0);
  robot_->reset(base, q);
  // Highest ground under either sole (the robot file's probe grid over each foot), lowest sole.
  const ArticulatedModel& m = robot_->model();
  double ground = -INFINITY, sole = INFINITY;
  for (const std::string& f : {config_.robot->right_sole_frame, config_.robot->left_sole_frame}) {
    const Eigen::Isometry3d s = robot_->frame_pose(m.frame(f));
    sole = std::min(sole, s.translation().z());
    for (double dx : config_.robot->ground_probe_x_m) {
      for (double dy : config_.robot->ground_probe_y_m) {
        const Eigen::Vector3d p = s * Eigen::Vector3d(dx, dy, 0.0);
        const double h = terrain_height(p.x(), p.y());
        if (std::isfinite(h)) ground = std::max(ground, h);
      }
    }
  }
  if (!std::isfinite(ground)) ground = 0.0;
  base.translation().z() = ground - sole + 1e-3;  // drop 1 mm onto the ground
  robot_->reset(base, q);
}

double World::terrain_height(double x, double y) const {
  const btVector3 from(x, y, 10.0), to(x, y, -10.0);
  btCollisionWorld::ClosestRayResultCallback hit(from, to);
  hit.m_collisionFilterGroup = -1;
  hit.m_collisionFilterMask = kGroupTerrain;
  dynamics_->rayTest(from, to, hit);
  return hit.hasHit() ? hit.m_hitPointWorld.z() : NAN;
}

Eigen::Vector3d World::imu_velocity() const {
  const Eigen::Vector3d p = robot_->frame_pose(imu_frame_).translation();
  return robot_->base_point_velocity(p);
}

int World::step(int n) {
  if (n < 0) throw std::invalid_argument("step count must be >= 0, got " + std::to_string(n));
  const double dt = time_step_s();
  int taken = 0;
  for (; taken < n && !diverged_; ++taken) {
    scenario_->update(time_s_, dt);
    if (push_steps_left_ > 0) {
      const Eigen::Vector3d point = robot_->frame_pose(torso_frame_) * push_point_in_torso_m_;
      robot_->add_force(torso_body_, push_force_n_, point);
      --push_steps_left_;
    }
    scan_contacts();  // the points that pushed last step: the servo holds them at rest
    robot_->apply_servos(dt, pushing_contacts_);
    dynamics_->stepSimulation(dt, 0, dt);
    time_s_ += dt;
    ++steps_;
    if (!robot_->state_is_finite()) {
      diverged_ = true;
      break;
    }
    const Eigen::Vector3d v = imu_velocity();
    imu_accel_world_ = (v - imu_prev_velocity_) / dt;
    imu_prev_velocity_ = v;
  }
  return taken;
}

void World::push(const Eigen::Vector3d& force_world_n, double duration_s,
                 const Eigen::Vector3d& point_in_torso_m) {
  if (!force_world_n.allFinite() || force_world_n.norm() > 1e4) {
    throw std::invalid_argument("push force must be finite and at most 10000 N");
  }
  if (!(duration_s > 0.0 && duration_s <= 10.0)) {
    throw std::invalid_argument("push duration must be in (0, 10] s, got " + std::to_string(duration_s));
  }
  if (!point_in_torso_m.allFinite() || point_in_torso_m.norm() > 1.0) {
    throw std::invalid_argument("push point must be finite and within 1 m of the torso frame");
  }
  push_force_n_ = force_world_n;
  push_point_in_torso_m_ = point_in_torso_m;
  push_steps_left_ = std::max(1, static_cast<int>(std::lround(duration_s / time_step_s())));
}

void World::scan_contacts() {
  if (contacts_scanned_at_ == steps_) return;
  contacts_scanned_at_ = steps_;
  right_contact_ = left_contact_ = FootContact{};
  water_contact_ = non_foot_contact_ = false;
  pushing_contacts_.clear();
  // Since a reset (or construction) no collision pass has run: the manifolds Bullet holds
  // are the old pose's, and the robot now hangs 1 mm above the ground.
  if (steps_ == 0) return;
  const double dt = time_step_s();
  double right_fn = 0.0, left_fn = 0.0;
  Eigen::Vector3d right_cop = Eigen::Vector3d::Zero(), left_cop = Eigen::Vector3d::Zero();
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(m);
    if (man->getNumContacts() == 0) continue;
    const btCollisionObject* a = man->getBody0();
    const btCollisionObject* b = man->getBody1();
    int body_a = robot_->body_of(a), body_b = robot_->body_of(b);
    if ((body_a < 0) == (body_b < 0)) continue;  // not robot-vs-environment
    const bool robot_is_a = body_a >= 0;
    const int body = robot_is_a ? body_a : body_b;
    const btCollisionObject* other = robot_is_a ? b : a;
    if (scenario_->is_water(other)) {
      for (int i = 0; i < man->getNumContacts(); ++i) {
        if (man->getContactPoint(i).getDistance() < 0.0) water_contact_ = true;
      }
      continue;
    }
    for (int i = 0; i < man->getNumContacts(); ++i) {
      const btManifoldPoint& pt = man->getContactPoint(i);
      if (pt.getAppliedImpulse() <= 0.0) continue;
      pushing_contacts_.push_back({body, to_eigen(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB())});
    }
    const bool right = body == right_foot_body_, left = body == left_foot_body_;
    if (!right && !left) {
      non_foot_contact_ = true;
      continue;
    }
    FootContact& fc = right ? right_contact_ : left_contact_;
    double& fn_sum = right ? right_fn : left_fn;
    Eigen::Vector3d& cop = right ? right_cop : left_cop;
    const double sign = robot_is_a ? 1.0 : -1.0;  // impulses act on body A along +normal
    for (int i = 0; i < man->getNumContacts(); ++i) {
      const btManifoldPoint& pt = man->getContactPoint(i);
      const double fn = pt.getAppliedImpulse() / dt;
      if (fn <= 0.0) continue;
      const Eigen::Vector3d f = (to_eigen(pt.m_normalWorldOnB) * pt.getAppliedImpulse() +
                                 to_eigen(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                                 to_eigen(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2) /
                                dt;
      fc.force_world_n += sign * f;
      fc.in_contact = true;
      fn_sum += fn;
      cop += fn * to_eigen(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
    }
  }
  if (right_fn > 0.0) right_contact_.cop_world_m = right_cop / right_fn;
  if (left_fn > 0.0) left_contact_.cop_world_m = left_cop / left_fn;
}

btCollisionWorld& World::collision_world() { return *dynamics_; }

ContactCounts World::contact_counts() const {
  ContactCounts c;
  for (int m = 0; m < dispatcher_->getNumManifolds(); ++m) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(m);
    const int n = man->getNumContacts();
    if (n == 0) continue;
    const int body_a = robot_->body_of(man->getBody0()), body_b = robot_->body_of(man->getBody1());
    if ((body_a >= 0) != (body_b >= 0) && scenario_->is_water(body_a >= 0 ? man->getBody1() : man->getBody0())) {
      continue;  // water is a trigger, not a contact: no solver rows
    }
    ++c.manifolds;
    if (body_a >= 0 && body_b >= 0) {
      c.self_points += n;
    } else if (body_a < 0 && body_b < 0) {
      c.environment_points += n;
    } else {
      const int body = body_a >= 0 ? body_a : body_b;
      (body == right_foot_body_ || body == left_foot_body_ ? c.foot_points : c.other_robot_points) += n;
    }
  }
  return c;
}

SensorReadings World::sensors(bool noisy) {
  if (!config_.robot) throw std::logic_error("sensors() needs a robot spec (IMU and feet)");
  SensorReadings s;
  s.time_s = time_s_;
  s.joint_pos_rad = robot_->joint_positions();
  s.joint_vel_rad_s = robot_->joint_velocities();
  s.joint_torque_nm = robot_->joint_torques();
  const Eigen::Isometry3d imu = robot_->frame_pose(imu_frame_);
  const Eigen::Matrix3d world_to_imu = imu.linear().transpose();
  s.imu_orientation = Eigen::Quaterniond(imu.linear());
  s.imu_angular_velocity_rad_s = world_to_imu * robot_->base_angular_velocity();
  const Eigen::Vector3d gravity(0, 0, -config_.physics.gravity_mps2);
  s.imu_linear_acceleration_mps2 = world_to_imu * (imu_accel_world_ - gravity);
  scan_contacts();
  s.right_foot = right_contact_;
  s.left_foot = left_contact_;
  if (noisy && config_.observation_noise > 0.0) {
    std::uniform_real_distribution<double> u(1.0 - config_.observation_noise,
                                             1.0 + config_.observation_noise);
    auto scale = [&](auto& v) {
      for (Eigen::Index i = 0; i < v.size(); ++i) v[i] *= u(rng_);
    };
    scale(s.joint_pos_rad);
    scale(s.joint_vel_rad_s);
    scale(s.joint_torque_nm);
    scale(s.imu_angular_velocity_rad_s);
    scale(s.imu_linear_acceleration_mps2);
    scale(s.right_foot.force_world_n);
    scale(s.left_foot.force_world_n);
  }
  return s;
}

BaseState World::base_state() const {
  BaseState b;
  const Eigen::Isometry3d pose = robot_->body_pose(0);
  b.position_m = pose.translation();
  b.orientation = Eigen::Quaterniond(pose.linear());
  b.linear_velocity_mps = robot_->base_point_velocity(b.position_m);
  b.angular_velocity_rad_s = robot_->base_angular_velocity();
  return b;
}

bool World::touching_water() {
  scan_contacts();
  return water_contact_;
}

bool World::non_foot_contact() {
  scan_contacts();
  return non_foot_contact_;
}

}  // namespace cpgwalk::sim
