// Every tunable parameter of the walk engine, declared once: name, unit, default and
// bounds. The defaults and bounds that depend on the robot's size are not here but in
// its robot file ([engine] in robots/<name>.toml); the robot's table (the shared one with
// those rows filled) is what an engine and its parameters use. The residual RL module
// sets them between control steps, relative to the defaults; Python reads the robot's
// table through the bindings.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace cpgwalk::engine {

enum class Param : int {
  kComHeight,            // m, target COM height above the soles (sets omega0)
  kFootSeparation,       // m, lateral distance between the sole centres when standing
  kZmpInset,             // m, single-support ZMP offset from the sole centre towards the body
  kDoubleSupportRatio,   // 1, share of a step not in single support (split over three states)
  kSwingLandingSoftening,// 1, second Z-oscillator term: slows the swing foot before landing
  kTorsoPitch,           // rad, desired torso pitch (forward lean +)
  kHipOffsetX,           // m, waist placed this far ahead of the COM reference
  kArmSwing,             // rad, shoulder pitch amplitude per metre of stride
  kPitchKp,              // rad/rad, stabilizer proportional gain on torso pitch
  kPitchKd,              // rad/(rad/s), stabilizer derivative gain on torso pitch rate
  kRollKp,               // rad/rad, on torso roll
  kRollKd,               // rad/(rad/s), on torso roll rate
  kAnkleShare,           // 1, share of the stabilizer correction sent to the ankles
  kHipShare,             // 1, ... to the hips
  kWaistShare,           // 1, ... to the waist joints (keeps the upper body upright)
  kArmShare,             // 1, ... to the shoulders
  kTouchdownForce,       // N, swing-foot normal force that ends single support early
  kCount
};

inline constexpr std::size_t kParamCount = static_cast<std::size_t>(Param::kCount);

struct ParamInfo {
  std::string_view name;
  std::string_view unit;
  double default_value;
  double lower;
  double upper;
  std::string_view doc;
};

/// A parameter table, in `Param` order.
using ParamTable = std::array<ParamInfo, kParamCount>;

/// The shared table. The rows a robot must set (robot_sets()) hold NaN as their default
/// and bounds: a robot's table fills them.
const ParamTable& param_table();
/// True for the parameters whose default and bounds come from the robot.
bool robot_sets(Param p);

/// A full parameter set over a robot's table. Starts at its defaults; `set` checks bounds
/// and finiteness.
class WalkParameters {
 public:
  /// Throws std::invalid_argument if `table` is null or a row's default is not finite or
  /// outside its bounds (a robot's row left unset), naming the parameter.
  explicit WalkParameters(std::shared_ptr<const ParamTable> table);
  const ParamTable& table() const { return *table_; }
  const std::shared_ptr<const ParamTable>& shared_table() const { return table_; }
  const ParamInfo& info(Param p) const { return (*table_)[static_cast<std::size_t>(p)]; }
  double operator[](Param p) const { return values_[static_cast<std::size_t>(p)]; }
  /// Throws std::invalid_argument naming the parameter if `value` is non-finite or out of bounds.
  void set(Param p, double value);
  /// Clamps into bounds instead (NaN still throws): for residual actions.
  void set_clamped(Param p, double value);
  /// Looks a parameter up by its table name; throws std::invalid_argument if unknown.
  static Param from_name(std::string_view name);
  const std::array<double, kParamCount>& values() const { return values_; }

 private:
  std::shared_ptr<const ParamTable> table_;
  std::array<double, kParamCount> values_;
};

}  // namespace cpgwalk::engine
