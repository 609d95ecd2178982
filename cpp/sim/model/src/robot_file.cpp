#include "cpgwalk/sim/model/robot_file.h"

#include "robot_file_reader.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/sim/model/package_urdf.h"

namespace cpgwalk::sim {
namespace {

using robot_file_detail::fmt;
using robot_file_detail::kPi;
using robot_file_detail::Reader;
using robot_file_detail::read_base;
using robot_file_detail::read_collision;
using robot_file_detail::read_frames;
using robot_file_detail::read_lock;
using robot_file_detail::read_urdf_source;

int role_from_name(const std::string& name) {
  for (std::size_t r = 0; r < kJointCount; ++r) {
    if (kJointNames[r] == name) return static_cast<int>(r);
  }
  return -1;
}

std::string role_names() {
  std::string s;
  for (auto n : kJointNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

void read_joints(Reader& top, RobotSpec& spec) {
  const toml::array& arr = top.array("joints", "[[joints]] tables, in vector order");
  if (arr.empty()) top.fail(top.get("joints", ""), "joints", "no joints (at least one [[joints]] table)");
  std::set<std::string> names;
  std::vector<int> role_owner(kJointCount, -1);
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string where = "[[joints]] #" + std::to_string(i + 1);
    const auto* t = arr[i].as_table();
    if (!t) top.fail(&arr[i], "joints", where + ": expected a table, got " + Reader::type_name(arr[i]));
    Reader r(top.source(), *t, where);
    JointSpec j;
    j.name = r.string("name", "the URDF joint's name");
    if (!names.insert(j.name).second) r.fail(t->get("name"), "name", "joint '" + j.name + "' is listed twice");
    if (r.has("role")) {
      const std::string role = r.string("role", "a role name");
      j.role = role_from_name(role);
      if (j.role < 0) r.fail(t->get("role"), "role", "unknown role '" + role + "' (accepted: " + role_names() + ")");
      if (role_owner[j.role] >= 0) {
        r.fail(t->get("role"), "role", "role '" + role + "' already belongs to joint '" +
                                           spec.joints[role_owner[j.role]].name + "'");
      }
      role_owner[j.role] = static_cast<int>(i);
    }
    j.kp_nm_per_rad = r.has("kp") ? r.number("kp", 0.0, 1e5, "N m/rad", true) : spec.default_kp_nm_per_rad;
    j.kd_nms_per_rad = r.has("kd") ? r.number("kd", 0.0, 1e4, "N m s/rad") : spec.default_kd_nms_per_rad;
    r.finish();
    spec.joints.push_back(j);
  }
}

std::string joint_name_of(Reader& r, const std::string& key, const RobotSpec& spec, const toml::table& t) {
  const std::string name = r.string(key, "a joint of [[joints]]");
  if (spec.joint_index(name) < 0) r.fail(t.get(key), key, "'" + name + "' is not a joint of [[joints]]");
  return name;
}

/// An array of `min_count` to `max_count` numbers, each in [lo, hi] `unit`.
std::vector<double> numbers(Reader& r, const std::string& key, std::size_t min_count, std::size_t max_count,
                            double lo, double hi, const char* unit) {
  const std::string count = min_count == max_count ? std::to_string(min_count)
                                                   : std::to_string(min_count) + " to " + std::to_string(max_count);
  const std::string expected = "an array of " + count + " numbers in " + unit;
  const toml::array& a = r.array(key, expected.c_str());
  if (a.size() < min_count || a.size() > max_count) {
    r.fail(&a, key, "expected " + expected + ", got " + std::to_string(a.size()) + (a.size() == 1 ? " value" : " values"));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(r.number_of(&a[i], key + "[" + std::to_string(i) + "]", lo, hi, unit));
  return out;
}

/// [legs.ground_probe]: the grid, in the sole frame, over which World finds the ground
/// under a foot when it puts the robot down (it should span the foot's contact surface).
void read_ground_probe(Reader& legs, RobotSpec& spec) {
  const toml::table& t = legs.table("ground_probe");
  Reader r(legs.source(), t, "[legs.ground_probe]");
  spec.ground_probe_x_m = numbers(r, "x", 1, 16, -1.0, 1.0, "m");
  spec.ground_probe_y_m = numbers(r, "y", 1, 16, -1.0, 1.0, "m");
  r.finish();
}

/// [engine.command_limits]: [lower, upper] of each step command component. The range must
/// hold the command the engine starts from (no motion, WalkCommand's default height and
/// duration), which it clamps into them.
void read_command_limits(Reader& eng, RobotSpec& spec) {
  const toml::table& t = eng.table("command_limits");
  Reader r(eng.source(), t, "[engine.command_limits]");
  const engine::WalkCommand start{0.0, 0.0, engine::WalkCommand{}.step_height_m, 0.0, engine::WalkCommand{}.duration_s};
  struct Component {
    const char* key;
    double lo, hi;
    const char* unit;
    double engine::WalkCommand::*field;
  };
  const Component components[] = {
      {"step_length", -1.0, 1.0, "m", &engine::WalkCommand::step_length_m},
      {"step_width", -1.0, 1.0, "m", &engine::WalkCommand::step_width_m},
      {"step_height", 0.0, 1.0, "m", &engine::WalkCommand::step_height_m},
      {"rotation", -kPi, kPi, "rad", &engine::WalkCommand::rotation_rad},
      {"duration", 0.0, 10.0, "s", &engine::WalkCommand::duration_s},
  };
  for (const Component& c : components) {
    const std::vector<double> v = numbers(r, c.key, 2, 2, c.lo, c.hi, c.unit);
    const toml::node* at = t.get(c.key);
    if (!(v[0] <= v[1])) r.fail(at, c.key, "lower " + fmt(v[0]) + " must not be above upper " + fmt(v[1]));
    const double s0 = start.*c.field;
    if (s0 < v[0] || s0 > v[1]) {
      r.fail(at, c.key, "[" + fmt(v[0]) + ", " + fmt(v[1]) + "] must hold the engine's starting command " + fmt(s0));
    }
    if (c.field == &engine::WalkCommand::duration_s && !(v[0] > 0.0)) {
      r.fail(at, c.key, "lower " + fmt(v[0]) + " must be above 0 s");
    }
    spec.command_limits.lower.*c.field = v[0];
    spec.command_limits.upper.*c.field = v[1];
  }
  r.finish();
}

void read_legs(Reader& top, RobotSpec& spec) {
  const toml::table& t = top.table("legs");
  Reader r(top.source(), t, "[legs]");
  const std::string order = r.string("ankle_order", "roll_pitch or pitch_roll");
  if (order == "roll_pitch") spec.leg_geometry.ankle_order = engine::AnkleOrder::kRollPitch;
  else if (order == "pitch_roll") spec.leg_geometry.ankle_order = engine::AnkleOrder::kPitchRoll;
  else r.fail(t.get("ankle_order"), "ankle_order", "'" + order + "' is not roll_pitch or pitch_roll");
  spec.right_leg_root = joint_name_of(r, "right_root", spec, t);
  spec.left_leg_root = joint_name_of(r, "left_root", spec, t);
  const toml::table& gt = r.table("geometry");
  Reader g(top.source(), gt, "[legs.geometry]");
  engine::LegGeometry& lg = spec.leg_geometry;
  lg.hip_centre_x_m = g.number("hip_centre_x", -1.0, 1.0, "m");
  lg.hip_centre_z_m = g.number("hip_centre_z", -1.0, 1.0, "m");
  lg.hip_pitch_offset_y_m = g.number("hip_pitch_offset_y", 0.0, 1.0, "m");
  lg.hip_roll_offset_y_m = g.number("hip_roll_offset_y", 0.0, 1.0, "m");
  lg.thigh_upper_m = g.number("thigh_upper", 0.0, 1.0, "m");
  lg.thigh_lower_m = g.number("thigh_lower", 0.0, 1.0, "m");
  lg.shank_m = g.number("shank", 0.0, 1.0, "m", true);
  lg.ankle_to_sole_m = g.number("ankle_to_sole", 0.0, 1.0, "m");
  g.finish();
  read_ground_probe(r, spec);
  r.finish();
}

void read_standing(Reader& top, RobotSpec& spec) {
  const toml::table& t = top.table("standing");
  Reader r(top.source(), t, "[standing]");
  spec.fall_height_m = r.number("fall_height", 0.0, 2.0, "m", true);
  spec.com_above_base_m = r.number("com_above_base", -1.0, 1.0, "m");
  const toml::table& pose = r.table("upper_body_pose");
  Reader p(top.source(), pose, "[standing.upper_body_pose]");
  for (const auto& [k, v] : pose) {
    const std::string role(k.str());
    const int j = role_from_name(role);
    if (j < 0) p.fail(&v, role, "unknown role (accepted: " + role_names() + ")");
    spec.upper_body_pose_rad[j] = p.number(role, -kPi, kPi, "rad");
  }
  p.finish();
  r.finish();
}

void read_engine(Reader& top, RobotSpec& spec) {
  const toml::table& t = top.table("engine");
  Reader r(top.source(), t, "[engine]");
  std::string accepted;
  for (const auto& info : engine::param_table()) accepted += (accepted.empty() ? "" : ", ") + std::string(info.name);
  read_command_limits(r, spec);
  for (const auto& [k, v] : t) {
    const std::string name(k.str());
    if (name == "command_limits") continue;  // read above
    bool known = false;
    for (const auto& info : engine::param_table()) known = known || info.name == name;
    if (!known) r.fail(&v, name, "unknown walk parameter (accepted: " + accepted + "; or the command_limits table)");
    const toml::array& a = r.array(name, "[default, lower, upper]");
    if (a.size() != 3) r.fail(&v, name, "expected [default, lower, upper], got " + std::to_string(a.size()) + " values");
    const double inf = std::numeric_limits<double>::max();
    ParamOverride o;
    o.name = name;
    o.default_value = r.number_of(&a[0], name + " default", -inf, inf, "");
    o.lower = r.number_of(&a[1], name + " lower", -inf, inf, "");
    o.upper = r.number_of(&a[2], name + " upper", -inf, inf, "");
    if (!(o.lower < o.upper)) r.fail(&a[1], name, "lower " + fmt(o.lower) + " must be below upper " + fmt(o.upper));
    if (o.default_value < o.lower || o.default_value > o.upper) {
      r.fail(&a[0], name, "default " + fmt(o.default_value) + " must be in [" + fmt(o.lower) + ", " + fmt(o.upper) + "]");
    }
    spec.params.push_back(o);
  }
  // The engine's shared table leaves these to the robot: a robot without one cannot walk.
  for (std::size_t i = 0; i < engine::kParamCount; ++i) {
    const std::string name(engine::param_table()[i].name);
    if (!engine::robot_sets(static_cast<engine::Param>(i)) || t.contains(name)) continue;
    r.fail(&t, name, "missing (the walk engine's table leaves its [default, lower, upper] to the robot)");
  }
  r.finish();
}

}  // namespace

std::string RobotSpec::resolved_urdf_path() const {
  if (!urdf_package.name.empty()) {
    try {
      return find_package_urdf(urdf_package, urdf_model, default_package_prefixes());
    } catch (const std::runtime_error& e) {
      throw RobotFileError(source + ": [urdf]: robot '" + name + "': " + e.what());
    }
  }
  if (directory.empty() || (!urdf_path.empty() && urdf_path.front() == '/')) return urdf_path;
  return directory + "/" + urdf_path;
}

int RobotSpec::joint_index(const std::string& joint) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint) return static_cast<int>(i);
  }
  return -1;
}

int RobotSpec::joint_with_role(int role) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].role == role) return static_cast<int>(i);
  }
  return -1;
}

RobotSpec parse_robot_file(std::string_view text, const std::string& source, const std::string& directory) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw RobotFileError(source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                         ": not valid TOML: " + std::string(e.description()));
  }
  RobotSpec spec;
  spec.source = source;
  spec.directory = directory;
  Reader top(source, doc, "");
  spec.name = top.string("name", "the robot's name, as in --robot");
  spec.gym_name = top.string("gym_name", "the robot's part of the Gymnasium ids");
  spec.model.source = source;
  read_urdf_source(top, spec);
  read_base(top, spec);
  read_frames(top, spec);
  {
    Reader s(source, top.table("servo"), "[servo]");
    spec.default_kp_nm_per_rad = s.number("kp", 0.0, 1e5, "N m/rad", true);
    spec.default_kd_nms_per_rad = s.number("kd", 0.0, 1e4, "N m s/rad");
    s.finish();
  }
  read_joints(top, spec);
  read_lock(top, spec);
  read_collision(top, spec);
  read_legs(top, spec);
  read_standing(top, spec);
  read_engine(top, spec);
  top.finish();
  return spec;
}

RobotSpec load_robot_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RobotFileError(path + ": cannot read the robot file");
  std::ostringstream text;
  text << in.rdbuf();
  const auto slash = path.find_last_of('/');
  return parse_robot_file(text.str(), path, slash == std::string::npos ? "." : path.substr(0, slash));
}

}  // namespace cpgwalk::sim
