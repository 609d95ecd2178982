#include "cpgwalk/sim/physics/multibody_robot.h"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cpgwalk/sim/physics/bullet_eigen.h"
#include "servo_rows.h"
#include "tree_mass_factor.h"

namespace cpgwalk::sim {
namespace {

/// Principal-axes COM frame of a body, in the body frame, and its diagonal inertia.
Eigen::Isometry3d principal_frame(const RigidBody& b, Eigen::Vector3d* inertia_diag) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(b.inertia_about_com_kgm2);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // keep it a rotation
  *inertia_diag = eig.eigenvalues();
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  f.linear() = axes;
  f.translation() = b.com_in_body_m;
  return f;
}

std::unique_ptr<btCollisionShape> make_shape(const CollisionShape& s, double margin) {
  std::unique_ptr<btCollisionShape> shape;
  switch (s.type) {
    case ShapeType::kBox:
      shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * s.box_size_m)));
      break;
    case ShapeType::kSphere:
      shape = std::make_unique<btSphereShape>(s.radius_m);
      break;
    case ShapeType::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius_m, s.radius_m, 0.5 * s.length_m));
      break;
    case ShapeType::kCapsule:
      shape = std::make_unique<btCapsuleShapeZ>(s.radius_m, s.length_m);
      break;
  }
  if (s.type != ShapeType::kSphere && s.type != ShapeType::kCapsule) shape->setMargin(margin);
  return shape;
}

Eigen::VectorXd checked(const Eigen::VectorXd& v, int n, const char* what) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(n) +
                                " values, got " + std::to_string(v.size()));
  }
  return v;
}

}  // namespace

MultiBodyRobot::MultiBodyRobot(const ArticulatedModel& model, btMultiBodyDynamicsWorld& world,
                               const PhysicsSettings& settings, const Options& options)
    : model_(model), world_(world), rows_from_mass_matrix_(settings.servo_rows_from_mass_matrix) {
  if (settings.servo_rows_from_mass_matrix && !settings.servo_rows_on_legs) {
    throw std::invalid_argument(
        "physics.servo_rows_from_mass_matrix needs physics.servo_rows_on_legs (it sets up those rows)");
  }
  const int n_bodies = static_cast<int>(model_.bodies.size());
  const int n_links = n_bodies - 1;
  inertia_diag_.resize(n_bodies);
  for (int b = 0; b < n_bodies; ++b) {
    com_frame_in_body_.push_back(principal_frame(model_.bodies[b], &inertia_diag_[b]));
    body_in_com_frame_.push_back(com_frame_in_body_.back().inverse());
  }
  const RigidBody& base = model_.bodies[0];
  mb_ = new btMultiBody(n_links, base.mass_kg, to_bt(inertia_diag_[0]), options.fixed_base,
                        /*canSleep=*/false);
  for (int b = 1; b < n_bodies; ++b) {
    const RigidBody& body = model_.bodies[b];
    const Eigen::Isometry3d& parent_com = com_frame_in_body_[body.parent];
    const Eigen::Isometry3d& com = com_frame_in_body_[b];
    // Joint frame seen from the parent's COM frame, and this COM frame in the joint frame.
    const Eigen::Isometry3d joint_in_parent_com = parent_com.inverse() * body.joint_origin;
    const Eigen::Matrix3d parent_com_to_com = joint_in_parent_com.linear() * com.linear();
    const Eigen::Quaterniond rot_parent_to_this(parent_com_to_com.transpose());
    mb_->setupRevolute(b - 1, body.mass_kg, to_bt(inertia_diag_[b]), body.parent - 1,
                       to_bt(rot_parent_to_this),
                       to_bt(Eigen::Vector3d(com.linear().transpose() * body.axis_in_body)),
                       to_bt(joint_in_parent_com.translation()),
                       to_bt(Eigen::Vector3d(com.linear().transpose() * com.translation())),
                       /*disableParentCollision=*/true);
  }
  mb_->finalizeMultiDof();
  mb_->setHasSelfCollision(true);
  mb_->setLinearDamping(0.0);
  mb_->setAngularDamping(0.0);
  mb_->setUseGyroTerm(true);
  world_.addMultiBody(mb_);

  // Collision groups: a body inherits its parent's group unless its joint roots a leg.
  std::vector<int> group(n_bodies, kGroupBody);
  auto in = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (int b = 1; b < n_bodies; ++b) {
    const std::string& j = model_.bodies[b].joint_name;
    group[b] = in(options.right_leg_roots, j)  ? kGroupRightLeg
               : in(options.left_leg_roots, j) ? kGroupLeftLeg
                                                : group[model_.bodies[b].parent];
  }
  colliders_.resize(n_bodies, nullptr);
  for (int b = 0; b < n_bodies; ++b) {
    auto compound = std::make_unique<btCompoundShape>();
    for (const CollisionShape& s : model_.bodies[b].collisions) {
      shapes_.push_back(make_shape(s, settings.collision_margin_m));
      compound->addChildShape(to_bt(Eigen::Isometry3d(body_in_com_frame_[b] * s.origin)),
                              shapes_.back().get());
    }
    compound->setMargin(settings.collision_margin_m);
    auto* col = new btMultiBodyLinkCollider(mb_, b - 1);
    col->setCollisionShape(compound.get());
    shapes_.push_back(std::move(compound));
    col->setFriction(settings.body_friction);
    col->setRestitution(0.0);
    int mask = kGroupTerrain | kGroupWater;
    if (group[b] == kGroupRightLeg) mask |= kGroupLeftLeg;
    if (group[b] == kGroupLeftLeg) mask |= kGroupRightLeg;
    world_.addCollisionObject(col, group[b], mask);
    if (b == 0) {
      mb_->setBaseCollider(col);
    } else {
      mb_->getLink(b - 1).m_collider = col;
    }
    colliders_[b] = col;
  }

  // Actuated joints in the requested order.
  std::vector<std::string> order = options.joint_order;
  if (order.empty()) {
    for (int b = 1; b < n_bodies; ++b) order.push_back(model_.bodies[b].joint_name);
  }
  for (const std::string& name : order) {
    const int b = model_.body_of_joint(name);
    if (b < 0) throw ModelError(model_.source + ": no revolute joint named '" + name + "'");
    joint_body_.push_back(b);
    joint_names_.push_back(name);
  }
  const int n = num_joints();
  for (int j = 0; j < n; ++j) tree_joint_of_.push_back(joint_body_[j] - 1);
  for (Eigen::VectorXd* v : {&command_.q_rad, &command_.qd_rad_s, &command_.target_q_rad,
                             &command_.target_qd_rad_s, &command_.kp_nm_per_rad,
                             &command_.kd_nms_per_rad, &command_.effort_nm}) {
    // Every body but the base hangs on a revolute joint; joints without a servo stay at
    // zero gain and effort.
    *v = Eigen::VectorXd::Zero(n_links);
  }
  lower_ = lower_limits();
  upper_ = upper_limits();
  target_q_ = Eigen::VectorXd::Zero(n);
  // Soft placeholder gains for test models until set_gains; World gives COMAN the gains
  // of its PhysicsSettings.
  set_gains(Eigen::VectorXd::Constant(n, 100.0), Eigen::VectorXd::Constant(n, 2.0));
  set_effort_limits(effort_limits_urdf());
  applied_torque_ = Eigen::VectorXd::Zero(n);

  std::vector<int> parents;
  for (const RigidBody& body : model_.bodies) parents.push_back(body.parent);
  dynamics_.set_structure(parents, !options.fixed_base);
  {
    // The dofs' tree: a floating base's six as a chain, each joint on its parent body's
    // last dof (the base's sixth, or the parent joint's).
    const int nb = dynamics_.base_dofs();
    std::vector<int> dof_parent;
    for (int k = 0; k < nb; ++k) dof_parent.push_back(k - 1);
    for (int b = 1; b < n_bodies; ++b) {
      const int p = model_.bodies[b].parent;
      dof_parent.push_back(p == 0 ? nb - 1 : nb + p - 1);
    }
    mass_factor_ = std::make_unique<TreeMassFactor>(std::move(dof_parent));
  }
  tree_bodies_.resize(n_bodies);
  for (int b = 0; b < n_bodies; ++b) tree_bodies_[b].mass_kg = model_.bodies[b].mass_kg;
  gravity_mps2_ = Eigen::Vector3d(0, 0, -settings.gravity_mps2);

  for (int j = 0; j < n; ++j) {
    const RigidBody& body = model_.bodies[joint_body_[j]];
    if (!body.continuous) {
      auto* limit = new btMultiBodyJointLimitConstraint(mb_, joint_body_[j] - 1, body.lower_rad,
                                                        body.upper_rad);
      world_.addMultiBodyConstraint(limit);
      limits_.push_back(limit);
    }
  }
}

MultiBodyRobot::~MultiBodyRobot() {
  set_solver_servo_joints({});
  for (auto* l : limits_) {
    world_.removeMultiBodyConstraint(l);
    delete l;
  }
  for (auto* c : colliders_) {
    world_.removeCollisionObject(c);
    delete c;
  }
  world_.removeMultiBody(mb_);
  delete mb_;
}

Eigen::VectorXd MultiBodyRobot::lower_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) {
    const RigidBody& b = model_.bodies[joint_body_[j]];
    v[j] = b.continuous ? -INFINITY : b.lower_rad;
  }
  return v;
}

Eigen::VectorXd MultiBodyRobot::upper_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) {
    const RigidBody& b = model_.bodies[joint_body_[j]];
    v[j] = b.continuous ? INFINITY : b.upper_rad;
  }
  return v;
}

Eigen::VectorXd MultiBodyRobot::effort_limits_urdf() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = model_.bodies[joint_body_[j]].effort_nm;
  return v;
}

void MultiBodyRobot::reset(const Eigen::Isometry3d& base_in_world, const Eigen::VectorXd& q_rad) {
  checked(q_rad, num_joints(), "joint positions");
  mb_->setBaseWorldTransform(to_bt(Eigen::Isometry3d(base_in_world * com_frame_in_body_[0])));
  mb_->setBaseVel(btVector3(0, 0, 0));
  mb_->setBaseOmega(btVector3(0, 0, 0));
  for (int i = 0; i < mb_->getNumLinks(); ++i) {
    mb_->setJointPos(i, 0.0);
    mb_->setJointVel(i, 0.0);
  }
  for (int j = 0; j < num_joints(); ++j) mb_->setJointPos(joint_body_[j] - 1, q_rad[j]);
  mb_->clearForcesAndTorques();
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  mb_->forwardKinematics(scratch_q, scratch_v);
  mb_->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
  set_targets(q_rad, Eigen::VectorXd::Zero(num_joints()));
}

void MultiBodyRobot::set_targets(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& qd_rad_s) {
  target_q_ = checked(q_rad, num_joints(), "joint targets")
                  .cwiseMax(lower_)
                  .cwiseMin(upper_);  // a target beyond a limit fights the limit
  to_tree_order(target_q_, &command_.target_q_rad);
  to_tree_order(checked(qd_rad_s, num_joints(), "joint velocity targets"), &command_.target_qd_rad_s);
}

void MultiBodyRobot::set_gains(const Eigen::VectorXd& kp_nm_per_rad, const Eigen::VectorXd& kd_nms_per_rad) {
  to_tree_order(checked(kp_nm_per_rad, num_joints(), "kp"), &command_.kp_nm_per_rad);
  to_tree_order(checked(kd_nms_per_rad, num_joints(), "kd"), &command_.kd_nms_per_rad);
}

void MultiBodyRobot::set_effort_limits(const Eigen::VectorXd& effort_nm) {
  to_tree_order(checked(effort_nm, num_joints(), "effort limits"), &command_.effort_nm);
}

void MultiBodyRobot::to_tree_order(const Eigen::VectorXd& per_joint, Eigen::VectorXd* per_tree_joint) const {
  for (int j = 0; j < num_joints(); ++j) (*per_tree_joint)[tree_joint_of_[j]] = per_joint[j];
}

void MultiBodyRobot::apply_servos(double dt_s, const std::vector<ContactPoint>& contacts) {
  evaluate_dynamics();
  const Eigen::VectorXd& tau = servo_.torques(dynamics_, tree_bodies_[0].com_m, command_, contacts, dt_s);
  for (int j = 0; j < num_joints(); ++j) {
    applied_torque_[j] = tau[tree_joint_of_[j]];
    mb_->addJointTorque(tree_joint_of_[j], applied_torque_[j]);
  }
  if (!servo_rows_) return;
  // Each row holds the joint to the rate the servo predicted, qd + dt qdd, as a damper of
  // the servo's implicit gain D = kd + dt kp, within what the effort limit leaves.
  const Eigen::VectorXd& qdd = servo_.predicted_accelerations();
  const Eigen::Index nb = qdd.size() - tau.size();
  for (size_t r = 0; r < servo_row_tree_joint_.size(); ++r) {
    const int t = servo_row_tree_joint_[r];
    const double damping = command_.kd_nms_per_rad[t] + dt_s * command_.kp_nm_per_rad[t];
    const double effort = command_.effort_nm[t];
    servo_rows_->set_row(static_cast<int>(r), command_.qd_rad_s[t] + dt_s * qdd[nb + t], damping,
                         (-effort - tau[t]) * dt_s, (effort - tau[t]) * dt_s);
  }
  if (!rows_from_mass_matrix_) return;
  // M here is Bullet's at the state the step starts from, in its velocity coordinates
  // (base twist about the base COM in world axes, then the joints in link order), so
  // M^-1 e_joint is the velocity change Bullet's articulated pass finds for a unit
  // impulse on that joint: one factorization serves all rows.
  if (!mass_factor_->compute(dynamics_.mass_matrix())) {
    throw std::runtime_error("servo rows: mass matrix is not positive definite");
  }
  // On a fixed base Bullet's six base entries stay zero.
  const int nd = dynamics_.num_dofs(), top = static_cast<int>(row_responses_.rows()) - nd;
  for (size_t r = 0; r < row_dof_.size(); ++r) {
    mass_factor_->solve_unit(row_dof_[r], row_responses_.col(static_cast<Eigen::Index>(r)).segment(top, nd));
  }
  servo_rows_->set_responses(&row_responses_);
}

void MultiBodyRobot::set_solver_servo_joints(const std::vector<int>& joints) {
  if (servo_rows_) {
    world_.removeMultiBodyConstraint(servo_rows_);
    delete servo_rows_;
    servo_rows_ = nullptr;
  }
  servo_row_tree_joint_.clear();
  for (int j : joints) {
    if (j < 0 || j >= num_joints()) throw std::invalid_argument("solver servo joint out of range");
    servo_row_tree_joint_.push_back(tree_joint_of_[j]);
  }
  if (servo_row_tree_joint_.empty()) return;
  // Bullet link i carries tree joint i.
  servo_rows_ = new ServoRows(mb_, servo_row_tree_joint_);
  world_.addMultiBodyConstraint(servo_rows_);
  if (!rows_from_mass_matrix_) return;
  row_dof_.clear();
  for (int t : servo_row_tree_joint_) row_dof_.push_back(dynamics_.base_dofs() + t);
  row_responses_ = Eigen::MatrixXd::Zero(6 + mb_->getNumDofs(), static_cast<Eigen::Index>(row_dof_.size()));
}

btMultiBodyConstraint* MultiBodyRobot::solver_servo_rows() { return servo_rows_; }

void MultiBodyRobot::evaluate_dynamics() {
  const int n_bodies = static_cast<int>(tree_bodies_.size());
  for (int b = 0; b < n_bodies; ++b) {
    TreeBody& t = tree_bodies_[b];
    const Eigen::Isometry3d com = com_frame_pose(b);  // principal axes at the COM
    t.com_m = com.translation();
    t.inertia_kgm2 = com.linear() * inertia_diag_[b].asDiagonal() * com.linear().transpose();
    if (b > 0) {
      const Eigen::Isometry3d frame = com * body_in_com_frame_[b];  // = joint frame
      t.joint_axis = frame.linear() * model_.bodies[b].axis_in_body;
      t.joint_point_m = frame.translation();
    }
  }
  // Reference point: the base COM, where Bullet's base velocity is given.
  Vector6d base_twist;
  base_twist << to_eigen(mb_->getBaseOmega()), to_eigen(mb_->getBaseVel());
  for (int i = 0; i < n_bodies - 1; ++i) {
    command_.q_rad[i] = mb_->getJointPos(i);
    command_.qd_rad_s[i] = mb_->getJointVel(i);
  }
  dynamics_.evaluate(tree_bodies_, tree_bodies_[0].com_m, base_twist, command_.qd_rad_s, gravity_mps2_);
}

Eigen::VectorXd MultiBodyRobot::joint_positions() const {
  Eigen::VectorXd q(num_joints());
  for (int j = 0; j < num_joints(); ++j) q[j] = mb_->getJointPos(joint_body_[j] - 1);
  return q;
}

Eigen::VectorXd MultiBodyRobot::joint_velocities() const {
  Eigen::VectorXd qd(num_joints());
  for (int j = 0; j < num_joints(); ++j) qd[j] = mb_->getJointVel(joint_body_[j] - 1);
  return qd;
}

Eigen::Isometry3d MultiBodyRobot::com_frame_pose(int body) const {
  return to_eigen(colliders_[body]->getWorldTransform());
}

Eigen::Isometry3d MultiBodyRobot::body_pose(int body) const {
  return com_frame_pose(body) * body_in_com_frame_[body];
}

Eigen::Vector3d MultiBodyRobot::base_com_velocity() const { return to_eigen(mb_->getBaseVel()); }

Eigen::Vector3d MultiBodyRobot::base_angular_velocity() const {
  return to_eigen(mb_->getBaseOmega());
}

Eigen::Vector3d MultiBodyRobot::base_point_velocity(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d com = com_frame_pose(0).translation();
  return base_com_velocity() + base_angular_velocity().cross(p - com);
}

Eigen::Vector3d MultiBodyRobot::com_position() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (size_t b = 0; b < colliders_.size(); ++b) {
    c += model_.bodies[b].mass_kg * com_frame_pose(static_cast<int>(b)).translation();
  }
  return c / model_.total_mass_kg();
}

Eigen::Vector3d MultiBodyRobot::linear_momentum() const {
  const int n = mb_->getNumLinks();
  btAlignedObjectArray<btVector3> omega, vel;
  omega.resize(n + 1);
  vel.resize(n + 1);
  mb_->compTreeLinkVelocities(&omega[0], &vel[0]);  // each in its link's COM frame
  Eigen::Vector3d p = model_.bodies[0].mass_kg * base_com_velocity();
  for (int b = 1; b <= n; ++b) {
    p += model_.bodies[b].mass_kg * (com_frame_pose(b).linear() * to_eigen(vel[b]));
  }
  return p;
}

void MultiBodyRobot::add_force(int body, const Eigen::Vector3d& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d torque = (p - com_frame_pose(body).translation()).cross(f);
  if (body == 0) {
    mb_->addBaseForce(to_bt(f));
    mb_->addBaseTorque(to_bt(torque));
  } else {
    mb_->addLinkForce(body - 1, to_bt(f));
    mb_->addLinkTorque(body - 1, to_bt(torque));
  }
}

int MultiBodyRobot::body_of(const btCollisionObject* obj) const {
  for (size_t b = 0; b < colliders_.size(); ++b) {
    if (colliders_[b] == obj) return static_cast<int>(b);
  }
  return -1;
}

bool MultiBodyRobot::state_is_finite() const {
  const btTransform t = mb_->getBaseWorldTransform();
  bool ok = std::isfinite(t.getOrigin().length2()) && std::isfinite(mb_->getBaseVel().length2()) &&
            std::isfinite(mb_->getBaseOmega().length2());
  for (int i = 0; ok && i < mb_->getNumLinks(); ++i) {
    ok = std::isfinite(mb_->getJointPos(i)) && std::isfinite(mb_->getJointVel(i));
  }
  return ok;
}

}  // namespace cpgwalk::sim
