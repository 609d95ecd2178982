// The robot file's TOML reader, shared by the files that read its sections
// (robot_file.cpp: the robot and its joints, legs, standing and engine;
// robot_file_model.cpp: what the robot file changes in its URDF's model). Private to the
// model wing.
#pragma once

// toml++ in its header-only form, in the model wing's sources alone: the library's shared
// object (Debian's libtomlplusplus3) is then not needed at run time by the module or the binary.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "cpgwalk/sim/model/robot_file.h"

namespace cpgwalk::sim::robot_file_detail {

inline constexpr double kPi = 3.14159265358979323846;

/// The shortest decimal that reads back as `v` (0.3, not 0.29999999999999999).
inline std::string fmt(double v) {
  for (int precision = 6; precision <= 17; ++precision) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    if (std::stod(s.str()) == v || precision == 17) return s.str();
  }
  return "";
}

/// Reads one TOML table, remembering which keys were read so that a key nobody reads (a
/// typo) is an error rather than silently ignored.
class Reader {
 public:
  Reader(const std::string& source, const toml::table& table, std::string where)
      : source_(source), table_(table), where_(std::move(where)) {}

  [[noreturn]] void fail(const toml::node* at, const std::string& key, const std::string& what) const {
    std::string pos = source_;
    const toml::node* n = at ? at : &table_;
    if (n->source().begin) pos += ":" + std::to_string(n->source().begin.line) + ":" + std::to_string(n->source().begin.column);
    throw RobotFileError(pos + ": " + field(key) + ": " + what);
  }

  std::string field(const std::string& key) const { return where_.empty() ? key : where_ + " " + key; }

  const toml::node* get(const std::string& key, const char* expected) {
    used_.insert(key);
    const toml::node* n = table_.get(key);
    if (!n) fail(nullptr, key, std::string("missing (") + expected + ")");
    return n;
  }
  bool has(const std::string& key) const { return table_.contains(key); }

  std::string string(const std::string& key, const char* expected) {
    const toml::node* n = get(key, expected);
    const auto* s = n->as_string();
    if (!s) fail(n, key, std::string("expected a string (") + expected + "), got " + type_name(*n));
    if (s->get().empty()) fail(n, key, std::string("must not be empty (") + expected + ")");
    return s->get();
  }

  /// A float (an integer is taken too: kp = 1000) in [lo, hi], or (lo, hi] with open_lo.
  double number(const std::string& key, double lo, double hi, const char* unit, bool open_lo = false) {
    const toml::node* n = get(key, "a number");
    return number_of(n, key, lo, hi, unit, open_lo);
  }

  double number_of(const toml::node* n, const std::string& key, double lo, double hi, const char* unit,
                   bool open_lo = false) const {
    double v = 0.0;
    if (const auto* f = n->as_floating_point()) v = f->get();
    else if (const auto* i = n->as_integer()) v = static_cast<double>(i->get());
    else fail(n, key, std::string("expected a number, got ") + type_name(*n));
    if (!std::isfinite(v) || (open_lo ? v <= lo : v < lo) || v > hi) {
      fail(n, key, fmt(v) + " must be in " + (open_lo ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "] " + unit);
    }
    return v;
  }

  const toml::table& table(const std::string& key) {
    const toml::node* n = get(key, "a table");
    const auto* t = n->as_table();
    if (!t) fail(n, key, std::string("expected a table, got ") + type_name(*n));
    return *t;
  }

  const toml::array& array(const std::string& key, const char* expected) {
    const toml::node* n = get(key, expected);
    const auto* a = n->as_array();
    if (!a) fail(n, key, std::string("expected an array (") + expected + "), got " + type_name(*n));
    return *a;
  }

  /// Every key of the table must have been read.
  void finish() const {
    for (const auto& [k, v] : table_) {
      const std::string key(k.str());
      if (!used_.count(key)) {
        std::string accepted;
        for (const auto& u : used_) accepted += (accepted.empty() ? "" : ", ") + u;
        fail(&v, key, "unknown field (accepted here: " + accepted + ")");
      }
    }
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      default: return "a date or time";
    }
  }

  const std::string& source() const { return source_; }

 private:
  const std::string& source_;
  const toml::table& table_;
  std::string where_;
  std::set<std::string> used_;
};

// The sections that change the URDF's model (robot_file_model.cpp), each filling its part
// of `spec`. read_lock and read_collision need spec.joints read first.
void read_urdf_source(Reader& top, RobotSpec& spec);  // [urdf]: path, or package + model
void read_base(Reader& top, RobotSpec& spec);         // [base]: link, optional rpy/xyz
void read_frames(Reader& top, RobotSpec& spec);       // [frames]: URDF frames or added ones
void read_lock(Reader& top, RobotSpec& spec);         // [lock], optional
void read_collision(Reader& top, RobotSpec& spec);    // [collision], optional

}  // namespace cpgwalk::sim::robot_file_detail
