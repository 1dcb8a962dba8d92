/**
 * @file stamp_check.h
 * @brief Plausibility of a message's sample stamp t_k at its receiver (docs/testing.md
 * "Reliability").
 *
 * The stamps are carried and logged, never used to pick a control value (docs/design.md §1), but
 * the actuator anchors its sampling grid on t_k (t_0 = t_k − kT) and the age model of the delay
 * proxy releases packet s at t_s + (k_s − s)T + ...: a zero, far-past or far-future stamp would
 * move the grid or hold a packet for ever. Every receiver of Measurement and ControlPacket
 * therefore refuses (and counts by reason) a stamp that is zero, more than StampLimits::max_lead_s
 * ahead of its own clock, or more than StampLimits::max_age_s behind it.
 */
#pragma once

namespace ncs {

enum class StampVerdict {
  kPlausible = 0,
  kZero,    ///< t = 0: never set by the sender
  kFuture,  ///< more than max_lead_s ahead of the receiver's clock
  kPast,    ///< more than max_age_s behind the receiver's clock
  kCount
};
/// "plausible", "zero_stamp", "future_stamp", "past_stamp" (the counter names' suffixes).
const char* toString(StampVerdict verdict);

/// The fixed limits (seconds). They bound clock disagreement, not network delay.
struct StampLimits {
  /// The hosts' clocks must agree within this (docs/multihost_dds.md: chrony or PTP
  /// keeps them within milliseconds); a sample cannot be from the future by more.
  double max_lead_s = 1.0;
  /// A sample older than this is not from this run's loop: at the paper's T = 0.5 s it is 120
  /// periods, 40 times the largest age of the paper's chain, far beyond any emulated collapse.
  double max_age_s = 60.0;
};

/// Classifies the stamp @p stamp_s (seconds, the receiver's time base) received at @p now_s.
StampVerdict checkStamp(double stamp_s, double now_s, const StampLimits& limits = StampLimits());

}  // namespace ncs
