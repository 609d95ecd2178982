#include "cpgwalk/engine/velocity_command.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cpgwalk::engine {
namespace {

void require_duration(double duration_s) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    std::ostringstream msg;
    msg << "step duration must be positive and finite, got " << duration_s << " s";
    throw std::invalid_argument(msg.str());
  }
}

// w_y and w_theta are applied on every second step only (footstep_planner.h).
constexpr double kStepsPerLateralMove = 2.0;

/// Inclusive bound check with a tolerance relative to the bound, so that the edge of a
/// velocity range converted back to a command (vx T with vx = upper / T) still passes.
bool within(double v, double lo, double hi) {
  const double tol = 1e-12 * std::fmax(1.0, std::fmax(std::fabs(lo), std::fabs(hi)));
  return v >= lo - tol && v <= hi + tol;
}

}  // namespace

WalkCommand command_from_velocity(double vx_mps, double vy_mps, double vtheta_rad_s,
                                  double duration_s, double step_height_m) {
  require_duration(duration_s);
  if (!std::isfinite(vx_mps) || !std::isfinite(vy_mps) || !std::isfinite(vtheta_rad_s) ||
      !std::isfinite(step_height_m)) {
    throw std::invalid_argument("command_from_velocity: non-finite velocity or step height");
  }
  WalkCommand c;
  c.step_length_m = vx_mps * duration_s;
  c.step_width_m = vy_mps * kStepsPerLateralMove * duration_s;
  c.rotation_rad = vtheta_rad_s * kStepsPerLateralMove * duration_s;
  c.step_height_m = step_height_m;
  c.duration_s = duration_s;
  return c;
}

BodyVelocity velocity_of_command(const WalkCommand& c) {
  require_duration(c.duration_s);
  return {c.step_length_m / c.duration_s, c.step_width_m / (kStepsPerLateralMove * c.duration_s),
          c.rotation_rad / (kStepsPerLateralMove * c.duration_s)};
}

VelocityLimits velocity_limits(const CommandLimits& l, double duration_s) {
  require_duration(duration_s);
  const double t2 = kStepsPerLateralMove * duration_s;
  return {{l.lower.step_length_m / duration_s, l.upper.step_length_m / duration_s},
          {l.lower.step_width_m / t2, l.upper.step_width_m / t2},
          {l.lower.rotation_rad / t2, l.upper.rotation_rad / t2}};
}

std::string command_limit_violation(const WalkCommand& c, const CommandLimits& l) {
  struct Field {
    const char* name;
    double value, lower, upper;
  };
  const Field fields[] = {
      {"step_length_m", c.step_length_m, l.lower.step_length_m, l.upper.step_length_m},
      {"step_width_m", c.step_width_m, l.lower.step_width_m, l.upper.step_width_m},
      {"step_height_m", c.step_height_m, l.lower.step_height_m, l.upper.step_height_m},
      {"rotation_rad", c.rotation_rad, l.lower.rotation_rad, l.upper.rotation_rad},
      {"duration_s", c.duration_s, l.lower.duration_s, l.upper.duration_s},
  };
  for (const Field& f : fields) {
    if (!std::isfinite(f.value) || !within(f.value, f.lower, f.upper)) {
      std::ostringstream msg;
      msg << f.name << " = " << f.value << " is outside [" << f.lower << ", " << f.upper << "]";
      return msg.str();
    }
  }
  return {};
}

}  // namespace cpgwalk::engine
