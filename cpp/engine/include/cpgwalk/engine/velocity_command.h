// Body velocities <-> the engine's per-step walking command. The one place that knows the
// footstep planner's convention (footstep_planner.h): the body advances w_x every step,
// but w_y and w_theta only on every second step (the step whose swing foot leads in that
// direction), so over two steps of duration T each the body moves (2 w_x, w_y, w_theta).
// Hence, in the robot frame:
//   vx = w_x / T,   vy = w_y / (2 T),   vtheta = w_theta / (2 T).
// Python, the gait playback tool and the tests all convert through these functions.
#pragma once

#include <string>

#include "cpgwalk/engine/walk_command.h"

namespace cpgwalk::engine {

/// Mean body velocity of a steady walk, robot frame.
struct BodyVelocity {
  double vx_mps = 0.0;        // forward (+)
  double vy_mps = 0.0;        // left (+)
  double vtheta_rad_s = 0.0;  // counter-clockwise (+)
};

/// The per-step command that walks at (vx, vy, vtheta) with steps of `duration_s`:
/// step_length = vx T, step_width = vy 2T, rotation = vtheta 2T. Not clamped: check the
/// result with `velocity_limits` / `command_within_limits`. Throws std::invalid_argument
/// for a non-finite input or a duration that is not positive.
WalkCommand command_from_velocity(double vx_mps, double vy_mps, double vtheta_rad_s,
                                  double duration_s,
                                  double step_height_m = WalkCommand{}.step_height_m);

/// The inverse: the steady body velocity a command produces. Throws std::invalid_argument
/// if its duration is not positive.
BodyVelocity velocity_of_command(const WalkCommand& command);

/// Inclusive range of one velocity component.
struct VelocityRange {
  double lower = 0.0, upper = 0.0;
  bool contains(double v) const { return v >= lower && v <= upper; }
};

/// The body velocities the command limits allow at a given step duration.
struct VelocityLimits {
  VelocityRange vx_mps, vy_mps, vtheta_rad_s;
};

/// `limits` expressed as velocities for steps of `duration_s` (> 0, else
/// std::invalid_argument). The duration itself must lie in the limits' w_t range for
/// the velocities to be reachable; `command_within_limits` checks everything.
VelocityLimits velocity_limits(const CommandLimits& limits, double duration_s);

/// Empty if every component of `command` lies within `limits` (inclusive, with a
/// relative tolerance of 1e-12 so that velocities at the edge of `velocity_limits`
/// round-trip); otherwise a message naming the first component out of range and its
/// allowed range, e.g. "step_length_m = 0.1 is outside [-0.06, 0.08]".
std::string command_limit_violation(const WalkCommand& command, const CommandLimits& limits);

}  // namespace cpgwalk::engine
