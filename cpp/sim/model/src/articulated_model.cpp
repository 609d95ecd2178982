#include "cpgwalk/sim/model/articulated_model.h"

#include <map>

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

ArticulatedModel build_articulated_model(const UrdfModel& urdf) {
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
    for (CollisionShape s : link.collisions) {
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
