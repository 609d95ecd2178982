#include "cpgwalk/engine/walk_parameters.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace cpgwalk::engine {
namespace {

/// A default or bound the robot's file sets: they scale with the robot (its leg length,
/// hip spacing, sole and weight).
constexpr double kRobot = std::numeric_limits<double>::quiet_NaN();

}  // namespace

const ParamTable& param_table() {
  static const ParamTable table = {{
      {"com_height", "m", kRobot, kRobot, kRobot, "target COM height above the soles; omega0 = sqrt(g / com_height)"},
      {"foot_separation", "m", kRobot, kRobot, kRobot, "lateral distance between sole centres (hip joint spacing by default)"},
      {"zmp_inset", "m", kRobot, kRobot, kRobot, "single-support ZMP offset from the sole centre towards the body"},
      {"double_support_ratio", "1", 0.15, 0.06, 0.45, "share of a step outside single support, split equally over Init SS, Init DS and DS"},
      {"swing_landing_softening", "1", 0.2, 0.0, 0.45, "weight of the second swing-height term sin(2 pi s) that slows the foot before landing"},
      {"torso_pitch", "rad", 0.0, -0.2, 0.3, "desired torso pitch, forward lean positive"},
      {"hip_offset_x", "m", 0.0, -0.04, 0.04, "waist placed this far ahead of the COM reference"},
      {"arm_swing", "rad/m", kRobot, kRobot, kRobot, "shoulder pitch amplitude per metre of stride length"},
      {"pitch_kp", "rad/rad", 0.6, 0.0, 3.0, "stabilizer gain on torso pitch error"},
      {"pitch_kd", "rad/(rad/s)", 0.03, 0.0, 0.3, "stabilizer gain on torso pitch rate"},
      {"roll_kp", "rad/rad", 0.6, 0.0, 3.0, "stabilizer gain on torso roll error"},
      {"roll_kd", "rad/(rad/s)", 0.03, 0.0, 0.3, "stabilizer gain on torso roll rate"},
      {"ankle_share", "1", 0.5, 0.0, 1.0, "share of the stabilizer correction applied at the ankles"},
      {"hip_share", "1", 0.5, 0.0, 1.0, "share applied at the hips"},
      {"waist_share", "1", 0.0, 0.0, 1.0, "share applied at the waist joints"},
      {"arm_share", "1", 0.0, 0.0, 1.0, "share applied at the shoulders"},
      {"touchdown_force", "N", kRobot, kRobot, kRobot, "swing-foot normal force that ends single support early"},
  }};
  return table;
}

bool robot_sets(Param p) { return std::isnan(param_table()[static_cast<std::size_t>(p)].default_value); }

WalkParameters::WalkParameters(std::shared_ptr<const ParamTable> table) : table_(std::move(table)) {
  if (!table_) throw std::invalid_argument("walk parameters need a parameter table (the robot's)");
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const ParamInfo& row = (*table_)[i];
    if (!(row.lower <= row.default_value && row.default_value <= row.upper)) {
      throw std::invalid_argument("walk parameter '" + std::string(row.name) + "': default " +
                                  std::to_string(row.default_value) + " is not within [" + std::to_string(row.lower) +
                                  ", " + std::to_string(row.upper) + "] (a robot's table sets it)");
    }
    values_[i] = row.default_value;
  }
}

void WalkParameters::set(Param p, double value) {
  const ParamInfo& info = this->info(p);
  if (!std::isfinite(value) || value < info.lower || value > info.upper) {
    throw std::invalid_argument("walk parameter '" + std::string(info.name) + "' = " +
                                std::to_string(value) + " is outside [" +
                                std::to_string(info.lower) + ", " + std::to_string(info.upper) +
                                "] " + std::string(info.unit));
  }
  values_[static_cast<std::size_t>(p)] = value;
}

void WalkParameters::set_clamped(Param p, double value) {
  const ParamInfo& info = this->info(p);
  if (std::isnan(value)) {
    throw std::invalid_argument("walk parameter '" + std::string(info.name) + "' is NaN");
  }
  values_[static_cast<std::size_t>(p)] = std::fmin(std::fmax(value, info.lower), info.upper);
}

Param WalkParameters::from_name(std::string_view name) {
  for (std::size_t i = 0; i < kParamCount; ++i) {
    if (param_table()[i].name == name) return static_cast<Param>(i);
  }
  throw std::invalid_argument("unknown walk parameter '" + std::string(name) + "'");
}

}  // namespace cpgwalk::engine
