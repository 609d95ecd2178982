// The paper's five-state walking state machine: Idle, Init Single Support, Single
// Support, Init Double Support, Double Support, each with its timer. Transitions happen
// when a timer ends, or early when a controller says so (the swing foot touched down).
#pragma once

#include <string_view>

namespace cpgwalk::engine {

enum class WalkState { kIdle, kInitSingleSupport, kSingleSupport, kInitDoubleSupport, kDoubleSupport };
enum class Foot { kRight, kLeft };

std::string_view to_string(WalkState s);

/// Shares of one step's duration w_t spent in each state (the rest is single support).
struct PhaseShares {
  double init_single_support = 0.05;  // COM shifts onto the support foot
  double init_double_support = 0.05;  // both feet settle on the ground
  double double_support = 0.05;       // COM shifts towards the next support foot
};

class WalkStateMachine {
 public:
  explicit WalkStateMachine(PhaseShares shares = {});

  /// Advances the clock by dt_s (> 0). `step_requested`: another step is wanted; read
  /// in Idle and at the end of Double Support. Returns true when a new step starts (the
  /// moment a new command must be latched).
  bool update(double dt_s, bool step_requested, double step_duration_s);
  /// Shares for the steps that start from now on (the current step keeps its own).
  /// Throws std::invalid_argument like the constructor.
  void set_phase_shares(const PhaseShares& shares);
  const PhaseShares& phase_shares() const { return step_shares_; }
  /// The support foot of the next first step (default: right, swinging the left foot
  /// first). Only in Idle; the mirror image of a walk starts on the other foot.
  void set_first_support(Foot f);
  /// Early transition Single Support -> Init Double Support (swing foot touched down).
  void touchdown();

  WalkState state() const { return state_; }
  Foot support_foot() const { return support_; }
  double time_in_state_s() const { return timer_s_; }
  double state_duration_s() const { return duration_s_; }
  /// Progress through the current step in [0, 1), 0 in Idle.
  double step_phase() const;
  /// Time since the current step began (s), 0 in Idle; jumps forward on an early touchdown.
  double step_time_s() const { return state_ == WalkState::kIdle ? 0.0 : step_elapsed_s_; }
  double step_duration_s() const { return step_duration_s_; }
  long steps_started() const { return steps_; }

 private:
  void enter(WalkState s, double step_duration_s);

  PhaseShares shares_;       // requested for the next steps
  PhaseShares step_shares_;  // latched by the step in progress
  WalkState state_ = WalkState::kIdle;
  Foot support_ = Foot::kLeft;  // the first step swings the right foot... after the swap
  double timer_s_ = 0.0, duration_s_ = 0.0, step_duration_s_ = 0.0, step_elapsed_s_ = 0.0;
  long steps_ = 0;
};

}  // namespace cpgwalk::engine
