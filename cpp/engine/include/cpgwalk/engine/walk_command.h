// The walking command W = [w_x, w_y, w_z, w_theta, w_t] and its first-order lag filter.
#pragma once

#include <limits>

namespace cpgwalk::engine {

/// One stride, in the frame of the current support foot.
struct WalkCommand {
  double step_length_m = 0.0;   // w_x, forward (+) / backward (-)
  double step_width_m = 0.0;    // w_y, lateral displacement, left (+)
  double step_height_m = 0.04;  // w_z, swing-foot apex above the ground
  double rotation_rad = 0.0;    // w_theta, about the vertical axis, counter-clockwise (+)
  double duration_s = 0.3;      // w_t, one step (single plus double support)
};

/// Bounds of every command component (inclusive). They depend on the legs' size, so the
/// robot declares them (robots/<name>.toml [engine.command_limits]): NaN until set.
struct CommandLimits {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  WalkCommand lower{kUnset, kUnset, kUnset, kUnset, kUnset};
  WalkCommand upper{kUnset, kUnset, kUnset, kUnset, kUnset};
};

/// First-order lag, advanced once per step: filtered += gain * (clamp(target) - filtered).
/// The authors' public code uses gain 0.2 (new = 0.8 old + 0.2 command).
class CommandFilter {
 public:
  /// Throws std::invalid_argument for a gain outside (0, 1] or limits that are not finite
  /// with lower <= upper.
  CommandFilter(double gain, CommandLimits limits);
  /// Throws std::invalid_argument for a non-finite command.
  void set_target(const WalkCommand& target);
  /// One filter update; the engine calls it at the start of Init Single Support.
  const WalkCommand& advance();
  /// What advance() would return, without changing the filter.
  WalkCommand preview() const;
  void reset(const WalkCommand& value);
  const WalkCommand& filtered() const { return filtered_; }
  const WalkCommand& target() const { return target_; }
  const CommandLimits& limits() const { return limits_; }

 private:
  double gain_;
  CommandLimits limits_;
  WalkCommand target_, filtered_;
};

/// The command clamped component-wise to the limits.
WalkCommand clamp(const WalkCommand& c, const CommandLimits& limits);

}  // namespace cpgwalk::engine
