// The leg servo rows filled from the mass matrix (PhysicsSettings::servo_rows_from_mass_matrix)
// against Bullet's own fill of the same rows (fillMultiBodyConstraint, one articulated-body
// pass per row): two COMAN worlds in the same state, one under dt200_pruned and one under
// dt200_fast, each sets up its rows as Bullet's solver would at the start of a step, and
// every field the solver reads must agree.
#include <gtest/gtest.h>

#include <BulletDynamics/ConstraintSolver/btContactSolverInfo.h>
#include <BulletDynamics/ConstraintSolver/btSolverBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodySolverConstraint.h>

#include <cmath>
#include <random>

#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/physics/physics_settings.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

/// Relative tolerance of every response entry (to its column's largest) and of each row's
/// effective mass, right-hand side and mixing: the two computations differ only by
/// rounding (a Cholesky factorization of M against Bullet's recursion over the tree).
constexpr double kTol = 1e-10;

WorldConfig config(const std::string& preset) {
  WorldConfig c = test::coman_config("a", 3);
  c.physics = physics_preset(preset);
  return c;
}

/// Bullet's rows of one step's set-up, kept with the buffers they index into.
struct SetUp {
  btMultiBodyConstraintArray rows;
  btAlignedObjectArray<btSolverBody> pool;
  btMultiBodyJacobianData data;
};

/// Computes the servo for a step, then does what Bullet's step does before the solver
/// sets up its rows: forward kinematics and the articulated-body pass over the applied
/// forces (whose cached factors fillMultiBodyConstraint reads), then the rows.
void set_up(World& w, SetUp* s) {
  MultiBodyRobot& r = w.robot();
  btMultiBody* mb = r.multibody();
  const double dt = w.time_step_s();
  r.apply_servos(dt, {});
  btAlignedObjectArray<btQuaternion> q;
  btAlignedObjectArray<btVector3> v;
  mb->forwardKinematics(q, v);
  btAlignedObjectArray<btScalar> sr;
  btAlignedObjectArray<btVector3> sv;
  btAlignedObjectArray<btMatrix3x3> sm;
  mb->computeAccelerationsArticulatedBodyAlgorithmMultiDof(dt, sr, sv, sm, false, false, true);
  mb->setCompanionId(-1);
  btSolverBody& fixed = s->pool.expandNonInitializing();  // the world, as Bullet's fixed body
  fixed.m_worldTransform.setIdentity();
  fixed.m_originalBody = nullptr;
  s->data.m_solverBodyPool = &s->pool;
  s->data.m_fixedBodyId = 0;
  btContactSolverInfo info;
  info.m_timeStep = dt;
  btMultiBodyConstraint* rows = r.solver_servo_rows();
  ASSERT_NE(rows, nullptr);
  rows->createConstraintRows(s->rows, s->data, info);
}

/// The state of `from` (base pose and twist, every joint's angle and rate) in `to`.
void copy_state(btMultiBody* from, btMultiBody* to) {
  to->setBaseWorldTransform(from->getBaseWorldTransform());
  to->setBaseVel(from->getBaseVel());
  to->setBaseOmega(from->getBaseOmega());
  for (int i = 0; i < from->getNumLinks(); ++i) {
    to->setJointPos(i, from->getJointPos(i));
    to->setJointVel(i, from->getJointVel(i));
  }
  btAlignedObjectArray<btQuaternion> q;
  btAlignedObjectArray<btVector3> v;
  to->forwardKinematics(q, v);
  to->updateCollisionObjectWorldTransforms(q, v);
}

double rel(double a, double b, double scale) { return std::abs(a - b) / scale; }

/// Puts both worlds in `state` with the same servo targets, sets up their rows and expects
/// them equal; returns the largest relative difference of a response entry.
double expect_same_rows(btMultiBody* state, const Eigen::VectorXd& targets, World& bullet, World& ours) {
  for (World* w : {&bullet, &ours}) {
    copy_state(state, w->robot().multibody());
    w->robot().set_targets(targets, Eigen::VectorXd::Zero(targets.size()));
  }
  SetUp a, b;
  set_up(bullet, &a);
  set_up(ours, &b);
  EXPECT_EQ(a.rows.size(), 12);
  EXPECT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.data.m_jacobians.size(), b.data.m_jacobians.size());
  EXPECT_EQ(a.data.m_deltaVelocities.size(), b.data.m_deltaVelocities.size());
  const int ndof = bullet.robot().multibody()->getNumDofs() + 6;
  double worst = 0.0;
  for (int i = 0; i < a.rows.size() && i < b.rows.size(); ++i) {
    const btMultiBodySolverConstraint &x = a.rows[i], &y = b.rows[i];
    EXPECT_EQ(x.m_jacAindex, y.m_jacAindex);
    EXPECT_EQ(x.m_deltaVelAindex, y.m_deltaVelAindex);
    EXPECT_EQ(x.m_linkA, y.m_linkA);
    EXPECT_EQ(x.m_linkB, y.m_linkB);
    EXPECT_EQ(y.m_multiBodyA, ours.robot().multibody());
    EXPECT_EQ(y.m_multiBodyB, nullptr);
    EXPECT_EQ(x.m_orgDofIndex, y.m_orgDofIndex);
    double scale = 0.0;
    for (int k = 0; k < ndof; ++k) {
      EXPECT_EQ(a.data.m_jacobians[x.m_jacAindex + k], b.data.m_jacobians[y.m_jacAindex + k]);
      scale = std::max(scale, std::abs(a.data.m_deltaVelocitiesUnitImpulse[x.m_jacAindex + k]));
    }
    EXPECT_GT(scale, 0.0);
    for (int k = 0; k < ndof; ++k) {
      const double d = rel(a.data.m_deltaVelocitiesUnitImpulse[x.m_jacAindex + k],
                           b.data.m_deltaVelocitiesUnitImpulse[y.m_jacAindex + k], scale);
      worst = std::max(worst, d);
      EXPECT_LT(d, kTol) << "row " << i << " dof " << k;
    }
    EXPECT_LT(rel(x.m_jacDiagABInv, y.m_jacDiagABInv, std::abs(x.m_jacDiagABInv)), kTol) << "row " << i;
    EXPECT_LT(rel(x.m_cfm, y.m_cfm, std::abs(x.m_cfm)), kTol) << "row " << i;
    EXPECT_LE(std::abs(x.m_rhs - y.m_rhs), kTol * (std::abs(x.m_rhs) + 1e-12)) << "row " << i;
    EXPECT_EQ(x.m_rhsPenetration, y.m_rhsPenetration);
    EXPECT_EQ(x.m_lowerLimit, y.m_lowerLimit);
    EXPECT_EQ(x.m_upperLimit, y.m_upperLimit);
    EXPECT_EQ(x.m_appliedImpulse, y.m_appliedImpulse);
    EXPECT_EQ(x.m_friction, y.m_friction);
  }
  return worst;
}

TEST(ServoRowsFromMassMatrix, EqualBulletsOwnRowsInRandomConfigurations) {
  World state(config("dt200_pruned")), bullet(config("dt200_pruned")), ours(config("dt200_fast"));
  MultiBodyRobot& r = state.robot();
  btMultiBody* mb = r.multibody();
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::VectorXd lo = r.lower_limits(), hi = r.upper_limits();
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    // Any joint angles within the limits, any base attitude and place, random rates.
    Eigen::VectorXd q(r.num_joints()), target(r.num_joints());
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      const double a = std::isfinite(lo[j]) ? lo[j] : -M_PI, b = std::isfinite(hi[j]) ? hi[j] : M_PI;
      q[j] = a + u(rng) * (b - a);
      target[j] = q[j] + 0.1 * g(rng);
    }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    base.translation() << g(rng), g(rng), 1.0 + u(rng);
    r.reset(base, q);
    mb->setBaseVel(btVector3(g(rng), g(rng), g(rng)));
    mb->setBaseOmega(btVector3(g(rng), g(rng), g(rng)));
    for (int i = 0; i < mb->getNumLinks(); ++i) mb->setJointVel(i, 2.0 * g(rng));
    worst = std::max(worst, expect_same_rows(mb, target, bullet, ours));
  }
  std::printf("largest relative difference of a response entry: %.3g\n", worst);
}

TEST(ServoRowsFromMassMatrix, EqualBulletsOwnRowsWhileWalking) {
  World walking(config("dt200_pruned")), bullet(config("dt200_pruned")), ours(config("dt200_fast"));
  WalkController controller(walking);
  const int stand = static_cast<int>(1.0 / controller.update_period_s());
  for (int i = 0; i < stand; ++i) controller.step();
  controller.engine().set_command(engine::command_from_velocity(0.2, 0.0, 0.0, 0.3));
  controller.engine().set_walking(true);
  double worst = 0.0;
  // Every quarter second of 4 s of walking: double and single support, swing, touch-down.
  const int quarter = static_cast<int>(0.25 / controller.update_period_s());
  for (int k = 0; k < 16; ++k) {
    for (int i = 0; i < quarter; ++i) controller.step();
    worst = std::max(worst, expect_same_rows(walking.robot().multibody(), walking.robot().target_positions(),
                                             bullet, ours));
  }
  EXPECT_GT(walking.base_state().position_m.z(), 0.3);  // still walking, not fallen
  std::printf("largest relative difference of a response entry: %.3g\n", worst);
}

// On a fixed base (the pendulum of tests/cpp/data), where Bullet's six base entries are
// zero: one step under a push it did not predict ends at the same rate either way.
TEST(ServoRowsFromMassMatrix, HoldTheSameRateOnAFixedBase) {
  auto rate_after_push = [](bool from_mass_matrix) {
    WorldConfig c = test::pendulum_config();
    c.physics.servo_rows_on_legs = from_mass_matrix;  // the setting needs it; no legs here
    c.physics.servo_rows_from_mass_matrix = from_mass_matrix;
    World w(c);
    w.robot().set_gains(Eigen::VectorXd::Constant(1, 1e4), Eigen::VectorXd::Constant(1, 100.0));
    w.robot().set_effort_limits(Eigen::VectorXd::Constant(1, 1e5));
    w.robot().set_solver_servo_joints({0});
    w.robot().set_targets(Eigen::VectorXd::Constant(1, 0.1), Eigen::VectorXd::Zero(1));
    w.step(10);
    const Eigen::Isometry3d joint = w.robot().body_pose(1);
    w.robot().add_force(1, Eigen::Vector3d(0, 0, 50.0), joint * Eigen::Vector3d(0.5, 0, 0));
    w.step(1);
    return w.robot().joint_velocities()[0];
  };
  const double bullet = rate_after_push(false), ours = rate_after_push(true);
  EXPECT_NE(bullet, 0.0);
  EXPECT_NEAR(ours, bullet, 1e-10 * std::abs(bullet));
}

TEST(ServoRowsFromMassMatrix, NeedTheServoRows) {
  WorldConfig c = config("dt200_pruned");
  c.physics.servo_rows_from_mass_matrix = true;
  c.physics.servo_rows_on_legs = false;
  try {
    World w(c);
    FAIL() << "accepted servo_rows_from_mass_matrix without servo_rows_on_legs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("physics.servo_rows_from_mass_matrix needs physics.servo_rows_on_legs"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cpgwalk::sim
