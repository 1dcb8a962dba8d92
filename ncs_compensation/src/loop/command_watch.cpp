#include "ncs_compensation/loop/command_watch.h"

namespace ncs {

bool CommandSubscriberWatch::update(uint32_t subscribers, double now_s) {
  const bool was_lost = lost_;
  if (subscribers > 0) {
    had_subscriber_ = true;
    none_ = false;
    silent_for_s_ = 0;
    lost_ = false;
    return was_lost;
  }
  if (!had_subscriber_) return false;  // the plant has not subscribed yet
  if (!none_) {
    none_ = true;
    none_since_s_ = now_s;
  }
  silent_for_s_ = now_s - none_since_s_;
  if (!lost_ && silent_for_s_ >= timeout_s_) {
    lost_ = true;
    ++losses_;
  }
  return lost_ != was_lost;
}

}  // namespace ncs
