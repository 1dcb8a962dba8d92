/**
 * @file command_watch.h
 * @brief Watches the subscribers of the actuator's `command` topic: a plant driver (an effort
 *        controller) that goes away must not go unnoticed while the actuator keeps publishing.
 *
 * The topic is *lost* when it has had no subscriber for `timeout_s` after it had one (before the
 * first subscriber the plant is still starting: nothing is lost); it is back at the next
 * subscriber. Each loss is counted. Parameter: `command_subscriber_timeout_s` of
 * config/actuator.yaml.
 */
#pragma once

#include <cstdint>

namespace ncs {

class CommandSubscriberWatch {
 public:
  /// @param timeout_s s > 0
  explicit CommandSubscriberWatch(double timeout_s) : timeout_s_(timeout_s) {}
  /**
   * @brief The topic's subscriber count at @p now_s (s, any steady clock).
   * @return true when lost() changed (report it at once)
   */
  bool update(uint32_t subscribers, double now_s);
  /// No subscriber for timeout_s after there was one.
  bool lost() const { return lost_; }
  /// Seconds without a subscriber at the last update (0 while there is one).
  double silentForS() const { return silent_for_s_; }
  uint64_t losses() const { return losses_; }
  double timeoutS() const { return timeout_s_; }

 private:
  double timeout_s_;
  bool had_subscriber_ = false;
  bool none_ = false;  // no subscriber since none_since_s_
  double none_since_s_ = 0;
  double silent_for_s_ = 0;
  bool lost_ = false;
  uint64_t losses_ = 0;
};

}  // namespace ncs
