#include "cpgwalk/sim/model/articulated_model.h"

#include <Eigen/Geometry>

#include <map>
#include <set>

namespace cpgwalk::sim {
namespace {

/// Adds a link's inertial, given in `link_in_body`, to a body (parallel-axis theorem).
void merge_inertial(RigidBody& body, const UrdfLink& link, const Eigen::Isometry3d& link_in_body) {
  if (!link.has_inertial) return;
  const Eigen::Isometry3d inertial = link_in_body * link.inertial_origin;
  const Eigen::Matrix3d r = inertial.linear();
  const Eigen::Matrix3d inertia_body_axes = r * link.inertia_kgm2 * r.transpose();
  const double m_old = body.mass_kg, m_new = link.mass_kg, m = m_old + m_new;
  const Eigen::Vector3d c_old = body.com_in_body_m, c_new = inertial.translation();
  const Eigen::Vector3d c = (m_old * c_old + m_new * c_new) / m;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  body.inertia_about_com_kgm2 = body.inertia_about_com_kgm2 + shift(m_old, c_old - c) +
                                inertia_body_axes + shift(m_new, c_new - c);
  body.mass_kg = m;
  body.com_in_body_m = c;
}

/// "<robot file> [section] field" or, without a robot file, "the model options' field".
std::string option_field(const ModelOptions& o, const std::string& field) {
  return (o.source.empty() ? std::string("model options") : o.source) + " " + field;
}

const UrdfJoint* find_joint(const UrdfModel& urdf, const std::string& name) {
  for (const auto& j : urdf.joints) {
    if (j.name == name) return &j;
  }
  return nullptr;
}

/// Every name the options give must be the URDF's, so that a typo fails before any work.
void check_options(const UrdfModel& urdf, const ModelOptions& o) {
  std::set<std::string> locked;
  for (const LockedJoint& l : o.locked) {
    const UrdfJoint* j = find_joint(urdf, l.joint);
    const std::string field = option_field(o, "[lock] " + l.joint);
    if (!j) throw ModelError(field + ": no joint '" + l.joint + "' in " + urdf.source);
    if (j->type != JointType::kRevolute && j->type != JointType::kContinuous) {
      throw ModelError(field + ": joint '" + l.joint + "' is not revolute or continuous (only a moving joint can be locked)");
    }
    if (j->type == JointType::kRevolute && (l.angle_rad < j->lower_rad || l.angle_rad > j->upper_rad)) {
      throw ModelError(field + " = " + std::to_string(l.angle_rad) + ": outside the joint's URDF limits [" +
                       std::to_string(j->lower_rad) + ", " + std::to_string(j->upper_rad) + "] rad");
    }
    if (!locked.insert(l.joint).second) throw ModelError(field + ": locked twice");
  }
  std::set<std::string> boxed;
  for (const CollisionBox& b : o.boxes) {
    if (!urdf.find_link(b.link)) {
      throw ModelError(option_field(o, "[collision] boxes") + ": no link '" + b.link + "' in " + urdf.source);
    }
    boxed.insert(b.link);
  }
  for (const std::string& d : o.drop_collisions) {
    const std::string field = option_field(o, "[collision] drop");
    if (!urdf.find_link(d)) throw ModelError(field + ": no link '" + d + "' in " + urdf.source);
    if (boxed.count(d)) throw ModelError(field + ": link '" + d + "' also has boxes (a link is boxed or dropped)");
  }
  for (const AddedFrame& f : o.frames) {
    const std::string field = option_field(o, "[frames] " + f.name);
    if (!urdf.find_link(f.parent)) throw ModelError(field + ": no parent link '" + f.parent + "' in " + urdf.source);
    if (urdf.find_link(f.name)) throw ModelError(field + ": the URDF already has a link named '" + f.name + "'");
  }
}

/// A link's collisions as the body will carry them, in the link frame: the robot file's
/// boxes if it gives any, nothing if it drops the link, else the URDF's primitives. A
/// <mesh> left over is an error (Bullet would need a triangle mesh on a moving body).
std::vector<CollisionShape> link_collisions(const UrdfModel& urdf, const UrdfLink& link, const ModelOptions& o) {
  std::vector<CollisionShape> out;
  bool boxed = false;
  for (const CollisionBox& b : o.boxes) {
    if (b.link != link.name) continue;
    boxed = true;
    CollisionShape s;
    s.type = ShapeType::kBox;
    s.box_size_m = b.size_m;
    s.origin = b.pose_in_link;
    out.push_back(s);
  }
  if (boxed) return out;
  for (const std::string& d : o.drop_collisions) {
    if (d == link.name) return out;
  }
  if (!link.meshes.empty()) {
    throw ModelError(urdf.source + ": <link name=\"" + link.name + "\">: mesh collision '" + link.meshes.front().filename +
                     "' has no replacement (" +
                     (o.source.empty() ? std::string("a robot file") : o.source) +
                     " [collision]: give the link boxes or list it in drop)");
  }
  return link.collisions;
}

/// Re-expresses everything on body 0 in the frame `base_in_root` (given in the old base
/// frame): the base's mass properties, shapes and frames, and its children's joint origins.
void rebase(ArticulatedModel& model, const Eigen::Isometry3d& base_in_root) {
  const Eigen::Isometry3d to_new = base_in_root.inverse();
  const Eigen::Matrix3d r = to_new.linear();
  RigidBody& base = model.bodies[0];
  base.com_in_body_m = to_new * base.com_in_body_m;
  base.inertia_about_com_kgm2 = r * base.inertia_about_com_kgm2 * r.transpose();
  for (CollisionShape& s : base.collisions) s.origin = to_new * s.origin;
  for (RigidBody& b : model.bodies) {
    if (b.parent == 0) b.joint_origin = to_new * b.joint_origin;
  }
  for (NamedFrame& f : model.frames) {
    if (f.body == 0) f.pose_in_body = to_new * f.pose_in_body;
  }
}

}  // namespace

double ArticulatedModel::total_mass_kg() const {
  double m = 0.0;
  for (const auto& b : bodies) m += b.mass_kg;
  return m;
}

int ArticulatedModel::body_index(const std::string& n) const {
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == n) return static_cast<int>(i);
  }
  return -1;
}

int ArticulatedModel::body_of_joint(const std::string& n) const {
  for (size_t i = 1; i < bodies.size(); ++i) {
    if (bodies[i].joint_name == n) return static_cast<int>(i);
  }
  return -1;
}

const NamedFrame& ArticulatedModel::frame(const std::string& n) const {
  for (const auto& f : frames) {
    if (f.name == n) return f;
  }
  throw ModelError(source + ": no link or frame named '" + n + "'");
}

ArticulatedModel build_articulated_model(const UrdfModel& urdf, const ModelOptions& options) {
  check_options(urdf, options);
  std::map<std::string, double> locked;
  for (const LockedJoint& l : options.locked) locked[l.joint] = l.angle_rad;
  ArticulatedModel model;
  model.name = urdf.name;
  model.source = urdf.source;
  std::multimap<std::string, const UrdfJoint*> children_of;
  for (const auto& j : urdf.joints) children_of.emplace(j.parent, &j);

  struct Pending {
    std::string link;
    int body;
    Eigen::Isometry3d pose_in_body;
  };
  const std::string root = urdf.root_link();
  model.bodies.push_back(RigidBody{});
  model.bodies[0].name = root;
  std::vector<Pending> stack{{root, 0, Eigen::Isometry3d::Identity()}};
  // Depth-first so that each body's parent is created before it.
  while (!stack.empty()) {
    const Pending cur = stack.back();
    stack.pop_back();
    const UrdfLink& link = *urdf.find_link(cur.link);
    RigidBody& body = model.bodies[cur.body];
    merge_inertial(body, link, cur.pose_in_body);
    for (CollisionShape s : link_collisions(urdf, link, options)) {
      s.origin = cur.pose_in_body * s.origin;
      body.collisions.push_back(s);
    }
    body.merged_links.push_back(link.name);
    model.frames.push_back({link.name, cur.body, cur.pose_in_body});

    auto range = children_of.equal_range(cur.link);
    std::vector<const UrdfJoint*> kids;
    for (auto it = range.first; it != range.second; ++it) kids.push_back(it->second);
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) {  // keep file order on the stack
      const UrdfJoint& j = **it;
      const Eigen::Isometry3d child_pose = cur.pose_in_body * j.origin;
      if (j.type == JointType::kFixed) {
        stack.push_back({j.child, cur.body, child_pose});
      } else if (const auto lock = locked.find(j.name); lock != locked.end()) {
        // The child turned by the locked angle about the joint axis, then merged.
        stack.push_back({j.child, cur.body, child_pose * Eigen::Isometry3d(Eigen::AngleAxisd(lock->second, j.axis))});
      } else if (j.type == JointType::kRevolute || j.type == JointType::kContinuous) {
        RigidBody nb;
        nb.name = j.child;
        nb.parent = cur.body;
        nb.joint_name = j.name;
        nb.joint_origin = child_pose;
        nb.axis_in_body = j.axis;
        nb.lower_rad = j.lower_rad;
        nb.upper_rad = j.upper_rad;
        nb.effort_nm = j.effort_nm;
        nb.velocity_rad_s = j.velocity_rad_s;
        nb.continuous = j.type == JointType::kContinuous;
        model.bodies.push_back(nb);
        stack.push_back({j.child, static_cast<int>(model.bodies.size()) - 1,
                         Eigen::Isometry3d::Identity()});
      } else {
        throw ModelError(urdf.source + ": <joint name=\"" + j.name +
                         "\">: only fixed, revolute and continuous joints are supported");
      }
    }
  }
  for (const AddedFrame& f : options.frames) {
    const NamedFrame parent = model.frame(f.parent);  // a copy: the push_back may move frames
    model.frames.push_back({f.name, parent.body, parent.pose_in_body * f.pose_in_parent});
  }
  if (options.rebase) rebase(model, options.base_in_root);
  // A body is appended when its joint is reached from an existing body, so every
  // parent index is smaller than its children's: Bullet's link order needs that.
  for (const auto& b : model.bodies) {
    if (b.mass_kg <= 0.0) {
      throw ModelError(urdf.source + ": <link name=\"" + b.name +
                       "\">: a moving body needs mass (no <inertial> on it or its fixed children)");
    }
  }
  return model;
}

}  // namespace cpgwalk::sim
