// The robot file's sections that change its URDF's model ([urdf], [base], [frames],
// [lock], [collision]); robot_file.cpp reads the rest. Every bad value is refused here,
// naming the file, line, field, value and what is accepted, before any model is built;
// names that must be the URDF's are checked when the model is built (articulated_model.cpp).
#include <Eigen/Geometry>

#include <set>
#include <string>

#include "cpgwalk/sim/model/package_urdf.h"
#include "cpgwalk/sim/model/urdf_model.h"
#include "robot_file_reader.h"

namespace cpgwalk::sim::robot_file_detail {
namespace {

/// A model name is a folder of the package, never a path out of it.
bool is_plain_name(const std::string& s) {
  return s.find('/') == std::string::npos && s.find('\0') == std::string::npos && s != "." && s != "..";
}

bool is_ascii_alnum(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

/// A pip distribution's or extra's name (PEP 508: letters and digits, with '.', '_' and
/// '-' inside), so that the pip command a message prints is that and nothing else.
bool is_distribution_name(const std::string& s) {
  if (s.empty() || !is_ascii_alnum(s.front()) || !is_ascii_alnum(s.back())) return false;
  for (char c : s) {
    if (!is_ascii_alnum(c) && c != '.' && c != '_' && c != '-') return false;
  }
  return true;
}

/// An ASCII Python identifier: [A-Za-z_][A-Za-z0-9_]*.
bool is_identifier(const std::string& s) {
  if (s.empty() || (s.front() >= '0' && s.front() <= '9')) return false;
  for (char c : s) {
    if (!is_ascii_alnum(c) && c != '_') return false;
  }
  return true;
}

/// Identifiers joined by '.' (icub_models, a.b): what importlib takes as an absolute module
/// name, with no relative import, path or expression in it.
bool is_dotted_identifier(const std::string& s) {
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = s.find('.', start);
    if (!is_identifier(s.substr(start, dot == std::string::npos ? std::string::npos : dot - start))) return false;
    if (dot == std::string::npos) return true;
    start = dot + 1;
  }
}

/// A path below an install prefix: names joined by '/', none empty, "." or "..", so that it
/// cannot leave the prefix.
bool is_relative_path_below(const std::string& s) {
  if (s.empty() || s.find('\\') != std::string::npos || s.find('\0') != std::string::npos) return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = s.find('/', start);
    const std::string part = s.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == "..") return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

/// [urdf] with package: the fields that find the URDF in an installed package, each checked
/// (package_urdf.h says what each is for).
void read_urdf_package(Reader& u, const toml::table& t, RobotSpec& spec) {
  // Each field: read, then refused with what it must be unless `ok`.
  const auto checked = [&](const char* key, const char* what, bool (*ok)(const std::string&), const char* must) {
    std::string v = u.string(key, what);
    if (!ok(v)) u.fail(t.get(key), key, "'" + v + "' must be " + must);
    return v;
  };
  UrdfPackage& p = spec.urdf_package;
  p.name = checked("package", "the pip distribution that provides the URDF, as icub-models", is_distribution_name,
                   "a pip distribution's name (ASCII letters and digits, with '.', '_' or '-' inside)");
  spec.urdf_model = checked("model", "the package's model name, as iCubErzelli02", is_plain_name,
                            "a model's name, not a path");
  p.python_module = checked("python_module", "the module Python imports to ask the package, as icub_models",
                            is_dotted_identifier,
                            "an absolute module name: ASCII identifiers joined by '.' (it is imported)");
  p.python_getter = checked("python_getter", "the module's function that returns a model's URDF path",
                            [](const std::string& v) { return is_identifier(v) && v.front() != '_'; },
                            "a public function's name: an ASCII identifier not starting with '_'");
  p.share_dir = checked("share_dir", "where the package installs its models below the prefix, as share/iCub/robots",
                        is_relative_path_below,
                        "a relative path below the install prefix: names joined by '/', none empty, '.' or '..'");
  if (u.has("install_extra")) {
    p.install_extra = checked("install_extra", "the extra of cpgwalk that installs the package, as icub",
                              is_distribution_name,
                              "an extra's name (ASCII letters and digits, with '.', '_' or '-' inside)");
  }
}

/// Three numbers in [lo, hi] (an integer is taken too).
Eigen::Vector3d vec3(Reader& r, const std::string& key, double lo, double hi, const char* unit, bool open_lo = false) {
  const toml::array& a = r.array(key, "three numbers");
  if (a.size() != 3) r.fail(&a, key, "expected three numbers, got " + std::to_string(a.size()));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = r.number_of(&a[static_cast<std::size_t>(i)], key, lo, hi, unit, open_lo);
  return v;
}

/// The optional xyz (m) and rpy (rad, URDF convention) of a pose; identity when absent.
Eigen::Isometry3d pose(Reader& r) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (r.has("xyz")) t.translation() = vec3(r, "xyz", -10.0, 10.0, "m");
  if (r.has("rpy")) t.linear() = rotation_from_rpy(vec3(r, "rpy", -kPi, kPi, "rad"));
  return t;
}

/// One [frames] entry: a URDF frame's name, or a table { parent, xyz, rpy } that adds a
/// frame named after the key (iCub's contact soles lie 10.5 mm below its r_sole/l_sole).
std::string frame_entry(Reader& f, const toml::table& frames, const std::string& key, const char* what,
                        RobotSpec& spec) {
  const toml::node* n = frames.get(key);
  if (n && n->as_table()) {
    const toml::table& t = f.table(key);
    Reader r(f.source(), t, "[frames] " + key);
    AddedFrame added;
    added.name = key;
    added.parent = r.string("parent", "the URDF link the frame is fixed on");
    added.pose_in_parent = pose(r);
    r.finish();
    spec.model.frames.push_back(added);
    return key;
  }
  if (n && !n->as_string()) {
    f.fail(n, key, std::string("expected a string (a URDF frame's name: ") + what +
                       ") or a table { parent, xyz, rpy } (a frame added on that link), got " + Reader::type_name(*n));
  }
  return f.string(key, what);
}

}  // namespace

void read_urdf_source(Reader& top, RobotSpec& spec) {
  const toml::table& t = top.table("urdf");
  Reader u(top.source(), t, "[urdf]");
  constexpr const char* kPackageFields[] = {"package", "model", "python_module", "python_getter", "share_dir",
                                            "install_extra"};
  if (u.has("path")) {
    for (const char* key : kPackageFields) {
      if (u.has(key)) {
        u.fail(t.get("path"), "path", std::string("give either path or package + model, not both (") + key +
                                                  " is given too)");
      }
    }
    spec.urdf_path = u.string("path", "the URDF, relative to this file");
  } else if (u.has("package")) {
    read_urdf_package(u, t, spec);
  } else {
    u.fail(nullptr, "path", "missing (the URDF: path = \"...\" relative to this file, or an installed package's "
                            "model: package, model, python_module, python_getter, share_dir and optionally "
                            "install_extra, as robots/icub.toml)");
  }
  u.finish();
}

void read_base(Reader& top, RobotSpec& spec) {
  Reader b(top.source(), top.table("base"), "[base]");
  spec.base_link = b.string("link", "the floating base's link");
  if (b.has("xyz") || b.has("rpy")) {
    spec.model.rebase = true;
    spec.model.base_in_root = pose(b);
  }
  b.finish();
}

void read_frames(Reader& top, RobotSpec& spec) {
  const toml::table& t = top.table("frames");
  Reader f(top.source(), t, "[frames]");
  spec.right_sole_frame = frame_entry(f, t, "right_sole", "the right foot's contact plane", spec);
  spec.left_sole_frame = frame_entry(f, t, "left_sole", "the left foot's contact plane", spec);
  spec.imu_frame = frame_entry(f, t, "imu", "a frame on the base link", spec);
  spec.torso_frame = frame_entry(f, t, "torso", "the frame pushes are applied in", spec);
  f.finish();
}

void read_lock(Reader& top, RobotSpec& spec) {
  if (!top.has("lock")) return;
  const toml::table& t = top.table("lock");
  Reader r(top.source(), t, "[lock]");
  for (const auto& [k, v] : t) {
    const std::string joint(k.str());
    if (spec.joint_index(joint) >= 0) {
      r.fail(&v, joint, "joint '" + joint + "' is in [[joints]]: a joint is actuated or locked, not both");
    }
    spec.model.locked.push_back({joint, r.number(joint, -kPi, kPi, "rad (the angle it is held at)")});
  }
  r.finish();
}

void read_collision(Reader& top, RobotSpec& spec) {
  if (!top.has("collision")) return;
  const toml::table& t = top.table("collision");
  Reader r(top.source(), t, "[collision]");
  std::set<std::string> named;
  if (r.has("boxes")) {
    const toml::array& boxes = r.array("boxes", "tables { link, size, xyz, rpy }");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string where = "[collision] boxes #" + std::to_string(i + 1);
      const auto* bt = boxes[i].as_table();
      if (!bt) r.fail(&boxes[i], "boxes", where + ": expected a table { link, size, xyz, rpy }");
      Reader b(top.source(), *bt, where);
      CollisionBox box;
      box.link = b.string("link", "the URDF link whose collisions the box replaces");
      box.size_m = vec3(b, "size", 0.0, 2.0, "m (full extents)", true);
      box.pose_in_link = pose(b);
      b.finish();
      named.insert(box.link);
      spec.model.boxes.push_back(box);
    }
  }
  if (r.has("drop")) {
    const toml::array& drop = r.array("drop", "URDF link names");
    for (const toml::node& n : drop) {
      const auto* s = n.as_string();
      if (!s || s->get().empty()) r.fail(&n, "drop", "expected a URDF link's name, got " + Reader::type_name(n));
      if (named.count(s->get())) {
        r.fail(&n, "drop", "link '" + s->get() + "' is named twice (in boxes or drop): a link is boxed or dropped");
      }
      named.insert(s->get());
      spec.model.drop_collisions.push_back(s->get());
    }
  }
  r.finish();
}

}  // namespace cpgwalk::sim::robot_file_detail
