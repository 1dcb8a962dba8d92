/**
 * @file actuator_output.h
 * @brief What the actuator finally outputs to a plant: the buffer's value clipped to the input
 *        limits, or the safe command after the loop has been without a fresh packet too long.
 *
 * The buffer (actuator_buffer.h) holds the last value when the age exceeds H (§3.3); on a real
 * plant that hold must not last forever. When no packet with age ≤ H has been applied for
 * `hold_timeout_s`, the output is `safe_command` (flagged and counted) until the next fresh packet.
 * Parameters: config/actuator.yaml (`u_min`, `u_max`, `hold_timeout_s`, `safe_command`).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "ncs_compensation/loop/actuator_buffer.h"

namespace ncs {

class YamlReader;

struct ActuatorOutputOptions {
  Eigen::VectorXd u_min;         ///< per input, −inf when unset
  Eigen::VectorXd u_max;         ///< per input, +inf when unset
  double hold_timeout_s = 0;     ///< 0: hold without limit (the simulated plant); else > 0 s
  Eigen::VectorXd safe_command;  ///< q entries within [u_min, u_max], default zeros
};
/// Reads the keys for @p inputs = q; throws ConfigError naming key, value and rule.
ActuatorOutputOptions parseActuatorOutputOptions(const YamlReader& r, int inputs);

/// One output decision.
struct OutputDecision {
  Eigen::VectorXd u;                ///< the value to output
  bool clipped = false;             ///< some entry was clipped to [u_min, u_max]
  bool safe_state = false;          ///< the safe command is output
  bool entered_safe_state = false;  ///< first instant of a safe-state episode
};

class ActuatorOutput {
 public:
  explicit ActuatorOutput(ActuatorOutputOptions options);
  /**
   * @brief The output for the buffer's decision @p applied at time @p now_s (s, any steady clock).
   *        A fresh decision (a packet with 0 ≤ age ≤ H, not held) resets the hold timer.
   */
  OutputDecision decide(const AppliedControl& applied, double now_s);
  /// A new plant session: the hold timer starts over from @p now_s.
  void reset(double now_s);

  uint64_t clipped() const { return clipped_; }
  uint64_t safeStateInstants() const { return safe_instants_; }
  uint64_t safeStateEntries() const { return safe_entries_; }
  const ActuatorOutputOptions& options() const { return options_; }

 private:
  ActuatorOutputOptions options_;
  double last_fresh_s_ = 0;
  bool timer_started_ = false;
  bool in_safe_state_ = false;
  uint64_t clipped_ = 0, safe_instants_ = 0, safe_entries_ = 0;
};

}  // namespace ncs
