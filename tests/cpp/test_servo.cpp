// The joint servos: the tree dynamics against Bullet's own forward dynamics, and the
// stable PD's two promises (stability beyond explicit PD, fixed contact points).
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <cmath>
#include <random>

#include "cpgwalk/sim/physics/stable_pd.h"
#include "cpgwalk/sim/physics/tree_dynamics.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

/// The tree-dynamics state of a robot, read from its URDF body frames.
std::vector<TreeBody> tree_state(const MultiBodyRobot& r) {
  const ArticulatedModel& m = r.model();
  std::vector<TreeBody> bodies(m.bodies.size());
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const Eigen::Isometry3d pose = r.body_pose(static_cast<int>(b));
    const RigidBody& rb = m.bodies[b];
    bodies[b].mass_kg = rb.mass_kg;
    bodies[b].com_m = pose * rb.com_in_body_m;
    bodies[b].inertia_kgm2 = pose.linear() * rb.inertia_about_com_kgm2 * pose.linear().transpose();
    bodies[b].joint_axis = pose.linear() * rb.axis_in_body;
    bodies[b].joint_point_m = pose.translation();
  }
  return bodies;
}

std::vector<int> parents(const MultiBodyRobot& r) {
  std::vector<int> p;
  for (const RigidBody& b : r.model().bodies) p.push_back(b.parent);
  return p;
}

struct FloatingComan {
  World world{test::coman_config("a")};
  btMultiBody* mb = nullptr;
  int n = 0;
  Vector6d base_twist;
  Eigen::VectorXd qd;

  FloatingComan() {
    MultiBodyRobot& r = world.robot();
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::Isometry3d lifted = r.body_pose(0);
    lifted.translation().z() += 1.0;
    Eigen::VectorXd q = r.joint_positions();
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] += 0.2 * g(rng);
    r.reset(lifted, q);
    mb = r.multibody();
    n = mb->getNumLinks();
    const btVector3 v(0.3, -0.2, 0.1), w(0.5, 0.2, -0.4);
    mb->setBaseVel(v);
    mb->setBaseOmega(w);
    qd.resize(n);
    for (int i = 0; i < n; ++i) {
      qd[i] = g(rng);
      mb->setJointVel(i, qd[i]);
    }
    base_twist << w.x(), w.y(), w.z(), v.x(), v.y(), v.z();
  }
};

TEST(TreeDynamics, MatchesBulletsForwardDynamicsOnAFloatingComan) {
  FloatingComan f;
  const std::vector<TreeBody> bodies = tree_state(f.world.robot());
  TreeDynamics dyn;
  dyn.set_structure(parents(f.world.robot()), /*floating_base=*/true);
  const Eigen::Vector3d gravity(0, 0, -9.81);
  dyn.evaluate(bodies, bodies[0].com_m, f.base_twist, f.qd, gravity);

  // Bullet: accelerations under random joint torques and gravity, from one tiny step of
  // its articulated-body algorithm (base velocity: COM velocity, world frame).
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 5.0);
  Eigen::VectorXd tau(f.n);
  for (int i = 0; i < f.n; ++i) {
    tau[i] = g(rng);
    f.mb->addJointTorque(i, tau[i]);
    f.mb->addLinkForce(i, btVector3(0, 0, -9.81 * f.mb->getLinkMass(i)));
  }
  f.mb->addBaseForce(btVector3(0, 0, -9.81 * f.mb->getBaseMass()));
  auto velocities = [&] {
    Eigen::VectorXd x(6 + f.n);
    const btVector3 w = f.mb->getBaseOmega(), v = f.mb->getBaseVel();
    x.head<6>() << w.x(), w.y(), w.z(), v.x(), v.y(), v.z();
    for (int i = 0; i < f.n; ++i) x[6 + i] = f.mb->getJointVel(i);
    return x;
  };
  const double dt = 1e-7;
  const Eigen::VectorXd before = velocities();
  btAlignedObjectArray<btScalar> sr;
  btAlignedObjectArray<btVector3> sv;
  btAlignedObjectArray<btMatrix3x3> sm;
  f.mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, sr, sv, sm, false, false, true);
  Eigen::VectorXd qdd = (velocities() - before) / dt;
  // Bullet's base acceleration is the COM's classical one; ours is spatial (about a
  // fixed point): a_spatial = a_com - w x v_com.
  qdd.segment<3>(3) -= f.base_twist.head<3>().cross(f.base_twist.tail<3>());

  const Eigen::VectorXd residual = dyn.mass_matrix() * qdd + dyn.bias() -
                                   (Eigen::VectorXd(6 + f.n) << Eigen::VectorXd::Zero(6), tau).finished();
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-4) << residual.transpose();
  const Eigen::MatrixXd& m = dyn.mass_matrix();
  EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(m).info(), Eigen::Success);
}

TEST(StablePd, PredictsTheContactPointsAtRest) {
  World w(test::coman_config("a"));
  w.step(400);
  const MultiBodyRobot& r = w.robot();
  const std::vector<TreeBody> bodies = tree_state(r);
  TreeDynamics dyn;
  dyn.set_structure(parents(r), true);
  const btMultiBody* mb = const_cast<MultiBodyRobot&>(r).multibody();
  Vector6d twist;
  twist << r.base_angular_velocity(), r.base_com_velocity();
  Eigen::VectorXd q(mb->getNumLinks()), qd(mb->getNumLinks());
  for (int i = 0; i < mb->getNumLinks(); ++i) {
    q[i] = mb->getJointPos(i);
    qd[i] = mb->getJointVel(i);
  }
  const Eigen::Vector3d o = bodies[0].com_m;
  dyn.evaluate(bodies, o, twist, qd, Eigen::Vector3d(0, 0, -9.81));

  // Servo command: a deliberate 0.05 rad error on every joint, so the PD pushes hard.
  ServoCommand c;
  c.q_rad = q;
  c.qd_rad_s = qd;
  c.target_q_rad = q.array() + 0.05;
  c.target_qd_rad_s = Eigen::VectorXd::Zero(q.size());
  c.kp_nm_per_rad = Eigen::VectorXd::Constant(q.size(), 2000.0);
  c.kd_nms_per_rad = Eigen::VectorXd::Constant(q.size(), 20.0);
  c.effort_nm = Eigen::VectorXd::Constant(q.size(), 1e4);
  // The four corners of the right sole, one corner of the left: a foot on one point.
  const auto& m = r.model();
  const NamedFrame right = m.frame("r_sole"), left = m.frame("l_sole");
  std::vector<ContactPoint> contacts;
  for (double dx : {-0.07, 0.13}) {
    for (double dy : {-0.05, 0.05}) contacts.push_back({right.body, r.frame_pose(right) * Eigen::Vector3d(dx, dy, 0)});
  }
  contacts.push_back({left.body, r.frame_pose(left) * Eigen::Vector3d(0.13, 0.05, 0)});
  StablePd servo;
  const double dt = w.time_step_s();
  const Eigen::VectorXd tau = servo.torques(dyn, o, c, contacts, dt);
  ASSERT_TRUE(tau.allFinite());
  EXPECT_GT(tau.cwiseAbs().maxCoeff(), 10.0);
  // At the end of the step every contact point is predicted at rest.
  Eigen::VectorXd v_next(6 + q.size());
  v_next << twist, qd;
  v_next += dt * servo.predicted_accelerations();
  Eigen::MatrixXd jac(6, dyn.num_dofs());
  for (const ContactPoint& p : contacts) {
    dyn.body_jacobian(p.body, jac);
    const Vector6d body_twist = jac * v_next;
    const Eigen::Vector3d v_point = body_twist.tail<3>() + body_twist.head<3>().cross(p.point_m - o);
    EXPECT_LT(v_point.norm(), 1e-6) << v_point.transpose();
  }
  // And the left foot still turns about its one point: its twist is not zero.
  dyn.body_jacobian(left.body, jac);
  EXPECT_GT((jac * v_next).head<3>().norm(), 1e-3);
}

// kp 1e6 N m/rad on a 0.5 kg m^2 pendulum: omega dt = sqrt(kp / I) dt = 3.5 at 400 Hz,
// where explicit PD (stable only for omega dt < 2) diverges. The stable PD settles.
TEST(StablePd, StaysStableBeyondTheExplicitLimit) {
  World w(test::pendulum_config());
  const double kp = 1e6, inertia = 2.0 * 0.5 * 0.5 + 0.001;
  ASSERT_GT(std::sqrt(kp / inertia) * w.time_step_s(), 2.0);
  w.robot().set_gains(Eigen::VectorXd::Constant(1, kp), Eigen::VectorXd::Constant(1, 100.0));
  w.robot().set_effort_limits(Eigen::VectorXd::Constant(1, 1e5));
  Eigen::VectorXd target(1), zero = Eigen::VectorXd::Zero(1);
  target << 0.3;
  w.robot().reset(w.robot().body_pose(0), Eigen::VectorXd::Constant(1, 0.29));
  w.robot().set_targets(target, zero);
  w.step(400);
  ASSERT_FALSE(w.diverged());
  EXPECT_NEAR(w.robot().joint_positions()[0], 0.3, 1e-4);
  EXPECT_LT(std::abs(w.robot().joint_velocities()[0]), 1e-3);
}

// A force the servo does not know of (its prediction has gravity and the last contacts
// only). Without a solver row Bullet turns the joint under the servo's torque, fixed for
// the step, as if the servo were limp: the rate changes by dt tau / I. With a row the
// servo's implicit law tau = kp (q* - q - dt qd') + kd (qd* - qd') holds at the rate Bullet
// reaches, and the push meets the servo's damping D = kd + dt kp: dt tau / (I + dt D).
// Without the push the row applies nothing.
TEST(ServoRows, HoldTheServoLawUnderAForceItDidNotPredict) {
  const double kp = 1e4, kd = 100.0, inertia = 2.0 * 0.5 * 0.5 + 0.001;
  double dt = 0.0, torque = 0.0;
  auto rate_change = [&](bool rows, double force_n) {
    World w(test::pendulum_config());
    dt = w.time_step_s();
    w.robot().set_gains(Eigen::VectorXd::Constant(1, kp), Eigen::VectorXd::Constant(1, kd));
    w.robot().set_effort_limits(Eigen::VectorXd::Constant(1, 1e5));
    if (rows) w.robot().set_solver_servo_joints({0});
    w.robot().set_targets(Eigen::VectorXd::Constant(1, 0.1), Eigen::VectorXd::Zero(1));
    w.step(10);
    const double before = w.robot().joint_velocities()[0];
    const Eigen::Isometry3d joint = w.robot().body_pose(1);
    const Eigen::Vector3d arm_com = joint * Eigen::Vector3d(0.5, 0, 0), f(0, 0, force_n);
    w.robot().add_force(1, f, arm_com);
    torque = (joint.linear() * Eigen::Vector3d::UnitY()).dot((arm_com - joint.translation()).cross(f));
    w.step(1);
    return w.robot().joint_velocities()[0] - before;
  };
  const double idle_free = rate_change(false, 0.0), idle_rows = rate_change(true, 0.0);
  EXPECT_NEAR(idle_rows, idle_free, 1e-9);
  const double free = rate_change(false, 50.0) - idle_free;
  const double held = rate_change(true, 50.0) - idle_rows;
  const double damping = kd + dt * kp;
  EXPECT_NEAR(free, dt * torque / inertia, 1e-3 * std::abs(free));
  EXPECT_NEAR(held / free, inertia / (inertia + dt * damping), 1e-3);
}

}  // namespace
}  // namespace cpgwalk::sim
