#include "cpgwalk/sim/model/urdf_model.h"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace cpgwalk::sim {
namespace {

using tinyxml2::XMLElement;

/// Builds error messages of the form "<file>: <element description>: <problem>".
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw ModelError(source_ + ": " + where + ": " + what);
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string describe(const XMLElement* e) {
  std::string d = std::string("<") + e->Name();
  if (const char* n = e->Attribute("name")) d += std::string(" name=\"") + n + "\"";
  d += ">";
  for (const XMLElement* p = e->Parent() ? e->Parent()->ToElement() : nullptr; p;
       p = p->Parent() ? p->Parent()->ToElement() : nullptr) {
    if (const char* n = p->Attribute("name")) {
      d = std::string("<") + p->Name() + " name=\"" + n + "\"> " + d;
      break;
    }
  }
  return d;
}

double parse_double(const Context& ctx, const XMLElement* e, const char* attr,
                    bool required, double fallback) {
  const char* text = e->Attribute(attr);
  if (!text) {
    if (required) ctx.fail(describe(e), std::string("missing attribute '") + attr + "'");
    return fallback;
  }
  std::istringstream in(text);
  double v = 0.0;
  in >> v;
  std::string rest;
  if (in.fail() || (in >> rest) || !std::isfinite(v)) {
    ctx.fail(describe(e), std::string("attribute '") + attr + "' is not a finite number: '" +
                              text + "'");
  }
  return v;
}

Eigen::Vector3d parse_vec3(const Context& ctx, const XMLElement* e, const char* attr,
                           const Eigen::Vector3d& fallback) {
  const char* text = e->Attribute(attr);
  if (!text) return fallback;
  std::istringstream in(text);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    in >> v[i];
    if (in.fail() || !std::isfinite(v[i])) {
      ctx.fail(describe(e), std::string("attribute '") + attr +
                                "' must hold three finite numbers, got '" + text + "'");
    }
  }
  std::string rest;
  if (in >> rest) {
    ctx.fail(describe(e), std::string("attribute '") + attr +
                              "' must hold three numbers, got '" + text + "'");
  }
  return v;
}

Eigen::Isometry3d parse_origin(const Context& ctx, const XMLElement* parent) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (const XMLElement* o = parent->FirstChildElement("origin")) {
    t.translation() = parse_vec3(ctx, o, "xyz", Eigen::Vector3d::Zero());
    t.linear() = rotation_from_rpy(parse_vec3(ctx, o, "rpy", Eigen::Vector3d::Zero()));
  }
  return t;
}

double positive(const Context& ctx, const XMLElement* e, const char* attr) {
  double v = parse_double(ctx, e, attr, true, 0.0);
  if (v <= 0.0) ctx.fail(describe(e), std::string("'") + attr + "' must be positive");
  return v;
}

/// One <collision> into the link: a primitive into `collisions`, a mesh into `meshes`.
void parse_collision(const Context& ctx, const XMLElement* col, UrdfLink& link) {
  CollisionShape s;
  s.origin = parse_origin(ctx, col);
  const XMLElement* geom = col->FirstChildElement("geometry");
  if (!geom) ctx.fail(describe(col), "missing <geometry>");
  if (const XMLElement* mesh = geom->FirstChildElement("mesh")) {
    MeshCollision m;
    const char* file = mesh->Attribute("filename");
    if (!file || !*file) ctx.fail(describe(mesh), "missing attribute 'filename'");
    m.filename = file;
    m.scale = parse_vec3(ctx, mesh, "scale", Eigen::Vector3d::Ones());
    m.origin = s.origin;
    link.meshes.push_back(std::move(m));
    return;
  }
  if (const XMLElement* b = geom->FirstChildElement("box")) {
    s.type = ShapeType::kBox;
    if (!b->Attribute("size")) ctx.fail(describe(b), "missing attribute 'size'");
    s.box_size_m = parse_vec3(ctx, b, "size", Eigen::Vector3d::Zero());
    if ((s.box_size_m.array() <= 0.0).any()) ctx.fail(describe(b), "box sizes must be positive");
  } else if (const XMLElement* sp = geom->FirstChildElement("sphere")) {
    s.type = ShapeType::kSphere;
    s.radius_m = positive(ctx, sp, "radius");
  } else if (const XMLElement* c = geom->FirstChildElement("cylinder")) {
    s.type = ShapeType::kCylinder;
    s.radius_m = positive(ctx, c, "radius");
    s.length_m = positive(ctx, c, "length");
  } else if (const XMLElement* c2 = geom->FirstChildElement("capsule")) {
    s.type = ShapeType::kCapsule;
    s.radius_m = positive(ctx, c2, "radius");
    s.length_m = positive(ctx, c2, "length");
  } else {
    ctx.fail(describe(geom), "unsupported geometry (use box, sphere, cylinder, capsule or mesh)");
  }
  link.collisions.push_back(s);
}

UrdfLink parse_link(const Context& ctx, const XMLElement* e) {
  UrdfLink link;
  const char* name = e->Attribute("name");
  if (!name || !*name) ctx.fail(describe(e), "link without a name");
  link.name = name;
  if (const XMLElement* in = e->FirstChildElement("inertial")) {
    link.has_inertial = true;
    link.inertial_origin = parse_origin(ctx, in);
    const XMLElement* m = in->FirstChildElement("mass");
    if (!m) ctx.fail(describe(in), "missing <mass>");
    link.mass_kg = parse_double(ctx, m, "value", true, 0.0);
    if (link.mass_kg <= 0.0) ctx.fail(describe(m), "mass must be positive");
    const XMLElement* i = in->FirstChildElement("inertia");
    if (!i) ctx.fail(describe(in), "missing <inertia>");
    const double ixx = parse_double(ctx, i, "ixx", true, 0.0);
    const double iyy = parse_double(ctx, i, "iyy", true, 0.0);
    const double izz = parse_double(ctx, i, "izz", true, 0.0);
    const double ixy = parse_double(ctx, i, "ixy", false, 0.0);
    const double ixz = parse_double(ctx, i, "ixz", false, 0.0);
    const double iyz = parse_double(ctx, i, "iyz", false, 0.0);
    link.inertia_kgm2 << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertia_kgm2);
    if (eig.eigenvalues().minCoeff() <= 0.0) {
      ctx.fail(describe(i), "inertia tensor is not positive definite");
    }
  }
  for (const XMLElement* c = e->FirstChildElement("collision"); c;
       c = c->NextSiblingElement("collision")) {
    parse_collision(ctx, c, link);
  }
  return link;
}

JointType parse_joint_type(const Context& ctx, const XMLElement* e) {
  static const std::map<std::string, JointType> kTypes = {
      {"fixed", JointType::kFixed},         {"revolute", JointType::kRevolute},
      {"continuous", JointType::kContinuous}, {"prismatic", JointType::kPrismatic},
      {"floating", JointType::kFloating},   {"planar", JointType::kPlanar}};
  const char* t = e->Attribute("type");
  if (!t) ctx.fail(describe(e), "missing attribute 'type'");
  auto it = kTypes.find(t);
  if (it == kTypes.end()) ctx.fail(describe(e), std::string("unknown joint type '") + t + "'");
  return it->second;
}

UrdfJoint parse_joint(const Context& ctx, const XMLElement* e) {
  UrdfJoint j;
  const char* name = e->Attribute("name");
  if (!name || !*name) ctx.fail(describe(e), "joint without a name");
  j.name = name;
  j.type = parse_joint_type(ctx, e);
  const XMLElement* p = e->FirstChildElement("parent");
  const XMLElement* c = e->FirstChildElement("child");
  if (!p || !p->Attribute("link")) ctx.fail(describe(e), "missing <parent link=...>");
  if (!c || !c->Attribute("link")) ctx.fail(describe(e), "missing <child link=...>");
  j.parent = p->Attribute("link");
  j.child = c->Attribute("link");
  j.origin = parse_origin(ctx, e);
  if (const XMLElement* a = e->FirstChildElement("axis")) {
    j.axis = parse_vec3(ctx, a, "xyz", Eigen::Vector3d::UnitX());
    // A fixed joint never turns, so its axis means nothing (iCub's fixed joints write
    // xyz="0 0 0"); a moving joint needs a direction.
    if (j.axis.norm() < 1e-9) {
      if (j.type != JointType::kFixed) ctx.fail(describe(a), "joint axis has zero length");
    } else {
      j.axis.normalize();
    }
  }
  if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
    const XMLElement* l = e->FirstChildElement("limit");
    if (!l) ctx.fail(describe(e), "revolute joint needs a <limit>");
    j.has_limits = true;
    j.lower_rad = parse_double(ctx, l, "lower", false, 0.0);
    j.upper_rad = parse_double(ctx, l, "upper", false, 0.0);
    j.effort_nm = parse_double(ctx, l, "effort", true, 0.0);
    j.velocity_rad_s = parse_double(ctx, l, "velocity", true, 0.0);
    if (j.lower_rad > j.upper_rad) {
      char values[96];
      std::snprintf(values, sizeof values, "lower %.4f above upper %.4f (lower <= upper required)", j.lower_rad, j.upper_rad);
      ctx.fail(describe(l), std::string("limit ") + values);
    }
    if (j.effort_nm <= 0.0) ctx.fail(describe(l), "effort limit must be positive");
  }
  return j;
}

UrdfModel parse_document(tinyxml2::XMLDocument& doc, const Context& ctx) {
  const XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) ctx.fail("document", "no <robot> element");
  UrdfModel model;
  model.source = ctx.source();
  if (const char* n = robot->Attribute("name")) model.name = n;
  std::set<std::string> link_names;
  for (const XMLElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    model.links.push_back(parse_link(ctx, e));
    if (!link_names.insert(model.links.back().name).second) {
      ctx.fail(describe(e), "duplicate link name");
    }
  }
  if (model.links.empty()) ctx.fail("<robot>", "no <link> elements");
  std::set<std::string> joint_names, children;
  for (const XMLElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    UrdfJoint j = parse_joint(ctx, e);
    if (!joint_names.insert(j.name).second) ctx.fail(describe(e), "duplicate joint name");
    if (!link_names.count(j.parent)) ctx.fail(describe(e), "unknown parent link '" + j.parent + "'");
    if (!link_names.count(j.child)) ctx.fail(describe(e), "unknown child link '" + j.child + "'");
    if (!children.insert(j.child).second) {
      ctx.fail(describe(e), "link '" + j.child + "' has two parent joints");
    }
    model.joints.push_back(std::move(j));
  }
  model.root_link();  // validates the tree has exactly one root
  return model;
}

}  // namespace

const UrdfLink* UrdfModel::find_link(const std::string& n) const {
  for (const auto& l : links) {
    if (l.name == n) return &l;
  }
  return nullptr;
}

std::string UrdfModel::root_link() const {
  std::set<std::string> children;
  for (const auto& j : joints) children.insert(j.child);
  std::vector<std::string> roots;
  for (const auto& l : links) {
    if (!children.count(l.name)) roots.push_back(l.name);
  }
  if (roots.size() != 1) {
    throw ModelError(source + ": <robot>: expected one root link, found " +
                     std::to_string(roots.size()) + (roots.empty() ? " (a cycle?)" : ""));
  }
  return roots.front();
}

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

UrdfModel parse_urdf_string(const std::string& xml, const std::string& source) {
  Context ctx(source);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    ctx.fail("line " + std::to_string(doc.ErrorLineNum()), std::string("XML error: ") + doc.ErrorStr());
  }
  return parse_document(doc, ctx);
}

UrdfModel parse_urdf_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open model file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parse_urdf_string(buf.str(), path);
}

}  // namespace cpgwalk::sim
