#include "cpgwalk/sim/env/push_log.h"

#include <algorithm>

namespace cpgwalk::sim {

// Pushes are logged in time order and every window is as long, so they settle in order:
// the pending pushes are always the log's tail, and each step looks at the tail only.
std::vector<PushEvent>::iterator PushLog::first_pending() {
  return std::find_if(events_.rbegin(), events_.rend(),
                      [](const PushEvent& e) { return e.outcome != PushOutcome::kPending; })
      .base();
}

void PushLog::on_step(double episode_s, bool terminated, bool truncated, FallReason fall) {
  for (auto e = first_pending(); e != events_.end(); ++e) {
    const double since = episode_s - e->episode_s;
    if (terminated && since <= window_s_ + 1e-9) {
      e->outcome = PushOutcome::kFell;
      e->fall = fall;
      e->fall_after_s = since;
    } else if (since > window_s_ + 1e-9 || terminated) {
      e->outcome = PushOutcome::kSurvived;  // a fall after the window is not this push's
    } else if (truncated) {
      e->outcome = PushOutcome::kCut;
    }
  }
}

std::vector<PushEvent> PushLog::take() {
  const auto pending = first_pending();
  std::vector<PushEvent> settled(events_.begin(), pending);
  events_.erase(events_.begin(), pending);
  return settled;
}

}  // namespace cpgwalk::sim
