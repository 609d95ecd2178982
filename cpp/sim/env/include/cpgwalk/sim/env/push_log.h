// What the robot was doing at each push and what came of it: the measurement behind
// "why does this cell of Table I fall short" (where in the gait, from which side, how it
// ended). Kept only when EnvConfig::record_pushes asks for it; evaluation reads it.
#pragma once

#include <vector>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/control/fall_detector.h"

namespace cpgwalk::sim {

enum class PushOutcome {
  kPending,   // the window after it is still open
  kSurvived,  // the window closed with the robot up
  kFell,      // the episode ended by a fall within the window
  kCut,       // the episode ended otherwise (time limit, reset) within the window
};

struct PushEvent {
  double episode_s = 0.0;      // when the push began
  double force_n = 0.0;
  /// The force's direction in the robot's heading frame: 0 forward, +pi/2 to its left,
  /// in [-pi, pi].
  double direction_rad = 0.0;
  engine::WalkState walk_state = engine::WalkState::kIdle;
  engine::Foot support_foot = engine::Foot::kRight;
  double phase = 0.0;          // progress through the step, [0, 1)
  double step_time_s = 0.0;    // time since the step began
  PushOutcome outcome = PushOutcome::kPending;
  FallReason fall = FallReason::kNone;
  double fall_after_s = -1.0;  // from the push to the fall; -1 unless it fell
};

class PushLog {
 public:
  explicit PushLog(double window_s) : window_s_(window_s) {}
  void on_push(const PushEvent& e) { events_.push_back(e); }
  /// After each control step: settles the pending pushes whose window closed, or that the
  /// episode's end settles (a fall within the window, or a time limit).
  void on_step(double episode_s, bool terminated, bool truncated, FallReason fall);
  /// Settled pushes in order of occurrence (pending ones stay).
  std::vector<PushEvent> take();

 private:
  std::vector<PushEvent>::iterator first_pending();

  double window_s_;
  std::vector<PushEvent> events_;
};

}  // namespace cpgwalk::sim
