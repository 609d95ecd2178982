#include "cpgwalk/sim/env/push_log.h"

#include <algorithm>

namespace cpgwalk::sim {

void PushLog::on_step(double episode_s, bool terminated, bool truncated, FallReason fall) {
  for (PushEvent& e : events_) {
    if (e.outcome != PushOutcome::kPending) continue;
    const double since = episode_s - e.episode_s;
    if (terminated && since <= window_s_ + 1e-9) {
      e.outcome = PushOutcome::kFell;
      e.fall = fall;
      e.fall_after_s = since;
    } else if (since > window_s_ + 1e-9 || terminated) {
      e.outcome = PushOutcome::kSurvived;  // a fall after the window is not this push's
    } else if (truncated) {
      e.outcome = PushOutcome::kCut;
    }
  }
}

std::vector<PushEvent> PushLog::take() {
  std::vector<PushEvent> settled;
  auto pending = [](const PushEvent& e) { return e.outcome == PushOutcome::kPending; };
  for (const PushEvent& e : events_) {
    if (!pending(e)) settled.push_back(e);
  }
  events_.erase(std::remove_if(events_.begin(), events_.end(), [&](const PushEvent& e) { return !pending(e); }),
                events_.end());
  return settled;
}

}  // namespace cpgwalk::sim
