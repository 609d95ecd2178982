// The five-state machine: every transition, its timers, early touchdown, back to Idle.
#include <gtest/gtest.h>

#include "cpgwalk/engine/walk_state_machine.h"

namespace cpgwalk::engine {
namespace {

constexpr double kDt = 0.001, kStep = 0.4;  // shares 0.05/0.85/0.05/0.05 -> 20/340/20/20 ms

int ticks_in_state(WalkStateMachine& m, bool requested) {
  const WalkState s = m.state();
  int n = 0;
  while (m.state() == s && n < 100000) {
    m.update(kDt, requested, kStep);
    ++n;
  }
  return n;
}

TEST(WalkStateMachine, StaysIdleUntilAStepIsRequested) {
  WalkStateMachine m;
  EXPECT_FALSE(m.update(kDt, false, kStep));
  EXPECT_EQ(m.state(), WalkState::kIdle);
  EXPECT_EQ(m.step_phase(), 0.0);
  EXPECT_TRUE(m.update(kDt, true, kStep));
  EXPECT_EQ(m.state(), WalkState::kInitSingleSupport);
  EXPECT_EQ(m.support_foot(), Foot::kRight);
  EXPECT_EQ(m.steps_started(), 1);
}

TEST(WalkStateMachine, VisitsEveryStateForItsTimerAndAlternatesFeet) {
  WalkStateMachine m;
  m.update(kDt, true, kStep);
  EXPECT_NEAR(ticks_in_state(m, true), 19, 1);  // the first tick was spent entering
  EXPECT_EQ(m.state(), WalkState::kSingleSupport);
  EXPECT_NEAR(m.state_duration_s(), 0.85 * kStep, 1e-12);
  EXPECT_NEAR(ticks_in_state(m, true), 340, 1);
  EXPECT_EQ(m.state(), WalkState::kInitDoubleSupport);
  EXPECT_NEAR(ticks_in_state(m, true), 20, 1);
  EXPECT_EQ(m.state(), WalkState::kDoubleSupport);
  EXPECT_NEAR(ticks_in_state(m, true), 20, 1);
  EXPECT_EQ(m.state(), WalkState::kInitSingleSupport);
  EXPECT_EQ(m.support_foot(), Foot::kLeft);
  EXPECT_EQ(m.steps_started(), 2);
}

TEST(WalkStateMachine, ReturnsToIdleWhenNoFurtherStepIsRequested) {
  WalkStateMachine m;
  m.update(kDt, true, kStep);
  for (int i = 0; i < 1000 && m.state() != WalkState::kIdle; ++i) m.update(kDt, false, kStep);
  EXPECT_EQ(m.state(), WalkState::kIdle);
  EXPECT_EQ(m.steps_started(), 1);  // the step in progress was finished, not cut short
}

TEST(WalkStateMachine, TouchdownEndsSingleSupportEarly) {
  WalkStateMachine m;
  m.update(kDt, true, kStep);
  ticks_in_state(m, true);
  ASSERT_EQ(m.state(), WalkState::kSingleSupport);
  for (int i = 0; i < 100; ++i) m.update(kDt, true, kStep);
  m.touchdown();
  EXPECT_EQ(m.state(), WalkState::kInitDoubleSupport);
  EXPECT_EQ(m.time_in_state_s(), 0.0);
  m.touchdown();  // ignored outside single support
  EXPECT_EQ(m.state(), WalkState::kInitDoubleSupport);
}

TEST(WalkStateMachine, StepPhaseRunsFromZeroToOne) {
  WalkStateMachine m;
  m.update(kDt, true, kStep);
  double last = m.step_phase();
  for (int i = 0; i < 390; ++i) {
    m.update(kDt, true, kStep);
    EXPECT_GE(m.step_phase(), last);
    last = m.step_phase();
  }
  EXPECT_NEAR(last, 391 * kDt / kStep, 1e-9);
}

TEST(WalkStateMachine, RejectsBadInput) {
  EXPECT_THROW(WalkStateMachine(PhaseShares{0.5, 0.3, 0.3}), std::invalid_argument);
  WalkStateMachine m;
  EXPECT_THROW(m.update(0.0, true, kStep), std::invalid_argument);
  EXPECT_THROW(m.update(kDt, true, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace cpgwalk::engine
