#include "cpgwalk/engine/walk_state_machine.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cpgwalk::engine {

std::string_view to_string(WalkState s) {
  switch (s) {
    case WalkState::kIdle: return "Idle";
    case WalkState::kInitSingleSupport: return "InitSingleSupport";
    case WalkState::kSingleSupport: return "SingleSupport";
    case WalkState::kInitDoubleSupport: return "InitDoubleSupport";
    case WalkState::kDoubleSupport: return "DoubleSupport";
  }
  return "?";
}

WalkStateMachine::WalkStateMachine(PhaseShares shares) { set_phase_shares(shares); step_shares_ = shares_; }

void WalkStateMachine::set_phase_shares(const PhaseShares& shares) {
  const double sum = shares.init_single_support + shares.init_double_support + shares.double_support;
  if (!(shares.init_single_support >= 0) || !(shares.init_double_support >= 0) ||
      !(shares.double_support >= 0) || !(sum < 1.0)) {
    throw std::invalid_argument("phase shares must be >= 0 and leave time for single support");
  }
  shares_ = shares;
}

void WalkStateMachine::enter(WalkState s, double step_duration_s) {
  state_ = s;
  if (s == WalkState::kInitSingleSupport) {
    // A new step: latch its duration, swap the support foot (the first step stands on
    // the right foot and swings the left).
    step_duration_s_ = step_duration_s;
    step_shares_ = shares_;
    step_elapsed_s_ = 0.0;
    support_ = support_ == Foot::kLeft ? Foot::kRight : Foot::kLeft;
    ++steps_;
  }
  const double t = step_duration_s_;
  switch (s) {
    case WalkState::kIdle: duration_s_ = 0.0; step_elapsed_s_ = 0.0; break;
    case WalkState::kInitSingleSupport: duration_s_ = step_shares_.init_single_support * t; break;
    case WalkState::kSingleSupport:
      duration_s_ = (1.0 - step_shares_.init_single_support - step_shares_.init_double_support -
                     step_shares_.double_support) * t;
      break;
    case WalkState::kInitDoubleSupport: duration_s_ = step_shares_.init_double_support * t; break;
    case WalkState::kDoubleSupport: duration_s_ = step_shares_.double_support * t; break;
  }
}

bool WalkStateMachine::update(double dt_s, bool step_requested, double step_duration_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("state machine time step must be positive, got " + std::to_string(dt_s));
  }
  if (!(step_duration_s > 0.0) || !std::isfinite(step_duration_s)) {
    throw std::invalid_argument("step duration must be positive, got " + std::to_string(step_duration_s));
  }
  bool started = false;
  if (state_ == WalkState::kIdle) {
    if (!step_requested) return false;
    enter(WalkState::kInitSingleSupport, step_duration_s);
    timer_s_ = 0.0;
    started = true;
  }
  timer_s_ += dt_s;
  step_elapsed_s_ += dt_s;
  // Timer over: move on, keeping the remainder so that steps keep their length.
  while (state_ != WalkState::kIdle && timer_s_ >= duration_s_) {
    timer_s_ -= duration_s_;
    switch (state_) {
      case WalkState::kInitSingleSupport: enter(WalkState::kSingleSupport, 0); break;
      case WalkState::kSingleSupport: enter(WalkState::kInitDoubleSupport, 0); break;
      case WalkState::kInitDoubleSupport: enter(WalkState::kDoubleSupport, 0); break;
      case WalkState::kDoubleSupport:
        if (step_requested) {
          enter(WalkState::kInitSingleSupport, step_duration_s);
          started = true;
        } else {
          enter(WalkState::kIdle, 0);
          timer_s_ = 0.0;
        }
        break;
      case WalkState::kIdle: break;
    }
  }
  return started;
}

void WalkStateMachine::set_first_support(Foot f) {
  if (state_ != WalkState::kIdle) throw std::logic_error("set_first_support: only in Idle");
  support_ = f == Foot::kLeft ? Foot::kRight : Foot::kLeft;  // swapped at the step start
}

void WalkStateMachine::touchdown() {
  if (state_ != WalkState::kSingleSupport) return;
  step_elapsed_s_ += duration_s_ - timer_s_;  // the step skips the rest of its swing
  enter(WalkState::kInitDoubleSupport, 0);
  timer_s_ = 0.0;
}

double WalkStateMachine::step_phase() const {
  if (state_ == WalkState::kIdle || step_duration_s_ <= 0.0) return 0.0;
  return std::fmod(step_elapsed_s_ / step_duration_s_, 1.0);
}

}  // namespace cpgwalk::engine
