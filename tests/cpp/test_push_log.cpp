// The push log: how each push is settled (survived, fell, cut), and in the env, that
// recording changes nothing, agrees with the env's own push counts, and reads the gait.
#include <gtest/gtest.h>

#include <cmath>

#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/env/push_log.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

PushEvent push_at(double t) {
  PushEvent e;
  e.episode_s = t;
  e.force_n = 300.0;
  return e;
}

TEST(PushLog, SettlesEachPushByItsWindow) {
  PushLog log(2.0);
  log.on_push(push_at(4.0));
  log.on_step(5.0, false, false, FallReason::kNone);
  EXPECT_TRUE(log.take().empty()) << "still in its window";
  log.on_step(6.02, false, false, FallReason::kNone);
  log.on_push(push_at(8.0));
  log.on_step(9.5, true, false, FallReason::kTilted);  // fell 1.5 s after the push
  log.on_push(push_at(0.5));                            // next episode
  log.on_step(1.0, false, true, FallReason::kNone);     // its time limit
  log.on_push(push_at(4.0));
  log.on_step(7.0, true, false, FallReason::kTooLow);   // a fall after the window is not the push's
  log.on_push(push_at(8.0));                            // pending
  const std::vector<PushEvent> e = log.take();
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].outcome, PushOutcome::kSurvived);
  EXPECT_EQ(e[1].outcome, PushOutcome::kFell);
  EXPECT_EQ(e[1].fall, FallReason::kTilted);
  EXPECT_DOUBLE_EQ(e[1].fall_after_s, 1.5);
  EXPECT_EQ(e[2].outcome, PushOutcome::kCut);
  EXPECT_EQ(e[3].outcome, PushOutcome::kSurvived);
  EXPECT_EQ(e[3].fall, FallReason::kNone);
  EXPECT_TRUE(log.take().empty()) << "the pending push stays until settled";
  log.on_step(10.5, false, false, FallReason::kNone);
  EXPECT_EQ(log.take().size(), 1u);
}

EnvConfig pushed_config(bool record) {
  EnvConfig c;
  c.scenario = "a";
  c.model_path = test::coman_urdf();
  c.physics = test::test_physics();
  c.push_force_n = 350.0;  // the baseline falls from some of these, not all
  c.push_interval_jitter_s = 1.0;
  c.record_pushes = record;
  return c;
}

TEST(PushLog, RecordingChangesNothingAndAgreesWithThePushCounts) {
  LocomotionEnv plain(pushed_config(false), 5), recorded(pushed_config(true), 5);
  std::array<float, kObservationSize> o1{}, o2{};
  plain.reset(std::nullopt, o1.data());
  recorded.reset(std::nullopt, o2.data());
  const auto zero = LocomotionEnv::zero_action();
  std::vector<PushEvent> events;
  int episodes = 0;
  for (int t = 0; t < 4000; ++t) {  // 80 s
    bool te1 = false, tr1 = false, te2 = false, tr2 = false;
    StepInfo i1, i2;
    const double r1 = plain.step(zero.data(), o1.data(), te1, tr1, i1);
    const double r2 = recorded.step(zero.data(), o2.data(), te2, tr2, i2);
    ASSERT_EQ(r1, r2) << "step " << t;
    ASSERT_EQ(o1, o2) << "step " << t;
    ASSERT_EQ(te1, te2);
    if (te2) {
      ++episodes;
      plain.reset(std::nullopt, o1.data());
      recorded.reset(std::nullopt, o2.data());
    }
    for (const PushEvent& e : recorded.take_push_events()) events.push_back(e);
  }
  EXPECT_TRUE(plain.take_push_events().empty());
  ASSERT_GE(episodes, 1) << "no fall in 80 s: make the pushes harder";
  // Every push but the last (still in its window) is settled; the falls within the window
  // are the env's own count.
  ASSERT_GE(recorded.push_count() - static_cast<std::int64_t>(events.size()), 0);
  ASSERT_LE(recorded.push_count() - static_cast<std::int64_t>(events.size()), 1);
  std::int64_t fell = 0;
  for (const PushEvent& e : events) {
    EXPECT_NEAR(e.force_n, 350.0, 1e-9);
    EXPECT_LE(std::abs(e.direction_rad), M_PI + 1e-12);
    EXPECT_GE(e.phase, 0.0);
    EXPECT_LT(e.phase, 1.0);
    EXPECT_NE(e.walk_state, engine::WalkState::kIdle) << "the learning task always walks";
    EXPECT_NE(e.outcome, PushOutcome::kPending);
    if (e.outcome == PushOutcome::kFell) {
      ++fell;
      EXPECT_NE(e.fall, FallReason::kNone);
      EXPECT_GE(e.fall_after_s, 0.0);
      EXPECT_LE(e.fall_after_s, 2.0 + 1e-9);
    } else {
      EXPECT_EQ(e.fall_after_s, -1.0);
    }
  }
  EXPECT_EQ(fell, recorded.push_falls());
  EXPECT_GE(fell, 1);
}

}  // namespace
}  // namespace cpgwalk::sim
