#include "cpgwalk/engine/walk_command.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cpgwalk::engine {
namespace {

template <typename F>
void for_each_field(WalkCommand& a, const WalkCommand& b, const WalkCommand& c, F f) {
  f(a.step_length_m, b.step_length_m, c.step_length_m);
  f(a.step_width_m, b.step_width_m, c.step_width_m);
  f(a.step_height_m, b.step_height_m, c.step_height_m);
  f(a.rotation_rad, b.rotation_rad, c.rotation_rad);
  f(a.duration_s, b.duration_s, c.duration_s);
}

}  // namespace

WalkCommand clamp(const WalkCommand& c, const CommandLimits& limits) {
  WalkCommand out = c;
  for_each_field(out, limits.lower, limits.upper,
                 [](double& v, double lo, double hi) { v = std::clamp(v, lo, hi); });
  return out;
}

CommandFilter::CommandFilter(double gain, CommandLimits limits) : gain_(gain), limits_(limits) {
  if (!(gain > 0.0 && gain <= 1.0)) {
    throw std::invalid_argument("command filter gain must be in (0, 1], got " + std::to_string(gain));
  }
  WalkCommand check = limits_.lower;
  for_each_field(check, limits_.lower, limits_.upper, [](double&, double lo, double hi) {
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo <= hi)) {
      throw std::invalid_argument("command limits must be finite with lower <= upper, got [" + std::to_string(lo) +
                                  ", " + std::to_string(hi) + "] (the robot's command_limits, unset?)");
    }
  });
  reset(WalkCommand{0.0, 0.0, WalkCommand{}.step_height_m, 0.0, WalkCommand{}.duration_s});
}

void CommandFilter::set_target(const WalkCommand& target) {
  WalkCommand check = target;
  for_each_field(check, target, target, [](double& v, double, double) {
    if (!std::isfinite(v)) throw std::invalid_argument("walk command holds a non-finite value");
  });
  target_ = clamp(target, limits_);
}

const WalkCommand& CommandFilter::advance() {
  for_each_field(filtered_, target_, target_,
                 [this](double& f, double t, double) { f += gain_ * (t - f); });
  return filtered_;
}

WalkCommand CommandFilter::preview() const {
  WalkCommand next = filtered_;
  for_each_field(next, target_, target_, [this](double& f, double t, double) { f += gain_ * (t - f); });
  return next;
}

void CommandFilter::reset(const WalkCommand& value) {
  filtered_ = target_ = clamp(value, limits_);
}

}  // namespace cpgwalk::engine
