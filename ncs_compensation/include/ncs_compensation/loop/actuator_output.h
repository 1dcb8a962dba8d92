/**
 * @file actuator_output.h
 * @brief What the actuator finally outputs to a plant: the buffer's value clipped to the input
 *        limits, or a fallback once the loop has been without a fresh packet too long.
 *
 * The buffer (actuator_buffer.h) holds the last value when the age exceeds H (§3.3); on a real
 * plant that hold must not last forever. When no packet with age ≤ H has been applied for
 * `hold_timeout_s`, the fallback (`fallback`) replaces the buffer's value until the next fresh
 * packet:
 *  - safe_command (default): the constant `safe_command`;
 *  - hold_last: the value output last (the safe command when nothing was output yet);
 *  - local_feedback: u = u_op − K_fb (X(k) − X_op) (clipped; −K_fb X(k) without an operating
 *    point), with X(k) the plant's own measurement of instant k
 *    on the plant host (no network) and K_fb the scenario's `controller.fallback_K`. An instant
 *    without X(k) holds the value output last; after `missing_state_limit` such instants in a row
 *    the safe command is output until X(k) is there again.
 * Every fallback episode and instant is counted; a decision says where its value came from
 * (OutputSource, the `fallback` field of AppliedControl). Parameters: config/actuator.yaml
 * (`u_min`, `u_max`, `hold_timeout_s`, `safe_command`, `fallback`).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <limits>
#include <string>

#include "ncs_compensation/loop/actuator_buffer.h"

namespace ncs {

class YamlReader;

/// What replaces the buffer's value after `hold_timeout_s` without a fresh packet.
enum class FallbackMode { kSafeCommand, kHoldLast, kLocalFeedback };
/// "safe_command", "hold_last", "local_feedback".
const char* toString(FallbackMode mode);

/// Where an output value came from (AppliedControl.fallback carries the number).
enum class OutputSource : uint8_t {
  kBuffer = 0,         ///< the buffer's decision, clipped (also its hold within hold_timeout_s)
  kSafeCommand = 1,    ///< safe_command (fallback safe_command, or local_feedback without X(k))
  kHoldLast = 2,       ///< the value output last (fallback hold_last, local_feedback without X(k))
  kLocalFeedback = 3,  ///< u_op − K_fb (X(k) − X_op), clipped
};
/// "buffer", "safe_command", "hold_last", "local_feedback".
const char* toString(OutputSource source);

struct ActuatorOutputOptions {
  Eigen::VectorXd u_min;         ///< per input, −inf when unset
  Eigen::VectorXd u_max;         ///< per input, +inf when unset
  double hold_timeout_s = 0;     ///< 0: hold without limit (the simulated plant); else > 0 s
  Eigen::VectorXd safe_command;  ///< q entries within [u_min, u_max], default u_op (zeros)
  FallbackMode fallback = FallbackMode::kSafeCommand;
  /// H: a decision whose age is above it is not fresh (the uncompensated buffer applies U(s|s) at
  /// any age, so a dead controller must still reach the fallback). Set by the node; no limit here.
  int64_t horizon = std::numeric_limits<int64_t>::max();
  /// local_feedback: K_fb, q × (model states); the node takes it from the scenario.
  Eigen::MatrixXd fallback_K;
  /// local_feedback: the operating point X_op on the model state and u_op (scenario
  /// `operating_point`, physical units); empty: zero.
  Eigen::VectorXd state_op = {};
  Eigen::VectorXd u_op = {};
  /// local_feedback: instants in a row without X(k) that hold the last value before the safe
  /// command (the node uses plant_silence_periods, rounded up).
  int64_t missing_state_limit = 5;
};
/**
 * @brief Reads u_min, u_max, hold_timeout_s, safe_command and fallback for @p inputs = q;
 *        safe_command defaults to @p u_op (the scenario's operating input; empty: zeros).
 * @throws ConfigError naming key, value and rule (hold_last and local_feedback need
 *         hold_timeout_s > 0: with 0 the fallback could never engage)
 */
ActuatorOutputOptions parseActuatorOutputOptions(const YamlReader& r, int inputs,
                                                 const Eigen::VectorXd& u_op = Eigen::VectorXd());

/// One output decision.
struct OutputDecision {
  Eigen::VectorXd u;  ///< the value to output
  OutputSource source = OutputSource::kBuffer;
  bool clipped = false;             ///< some entry was clipped to [u_min, u_max]
  bool safe_state = false;          ///< the safe command is output
  bool entered_safe_state = false;  ///< first instant of a run of safe commands
  bool fallback = false;            ///< the fallback is engaged (any source but kBuffer)
  bool entered_fallback = false;    ///< first instant of a fallback episode
  bool left_fallback = false;       ///< a fresh packet ended a fallback episode here
  bool state_missing = false;       ///< local_feedback without X(k) (held or safe command)
};

class ActuatorOutput {
 public:
  /// @throws std::invalid_argument when local_feedback has no K_fb with q rows
  explicit ActuatorOutput(ActuatorOutputOptions options);
  /**
   * @brief The output for the buffer's decision @p applied at time @p now_s (s, any steady clock).
   *        A fresh decision (a packet with 0 ≤ age ≤ H applied, not held) resets the hold timer
   *        and ends a fallback episode.
   * @param state X(k) of this instant for local_feedback (the model state: [x; u(k−1)] when
   *        augmented), or nullptr when it did not arrive in time
   */
  OutputDecision decide(const AppliedControl& applied, double now_s,
                        const Eigen::VectorXd* state = nullptr);
  /**
   * @brief True when a decision at @p now_s without a fresh packet would be the fallback's (it is
   *        engaged, or the hold timer has run out): local_feedback then needs X(k) for it.
   */
  bool fallbackDue(double now_s) const;
  /// The fallback is engaged (since the first instant after hold_timeout_s, until a fresh packet).
  bool inFallback() const { return in_fallback_; }
  /// A new plant session: the hold timer starts over from @p now_s, nothing was output yet.
  void reset(double now_s);

  /// The value output last (empty before the first decision of a plant session).
  const Eigen::VectorXd& lastOutput() const { return last_output_; }
  /// Where the value output last came from.
  OutputSource lastSource() const { return last_source_; }
  uint64_t clipped() const { return clipped_; }
  uint64_t safeStateInstants() const { return safe_instants_; }
  uint64_t safeStateEntries() const { return safe_entries_; }
  uint64_t fallbackEntries() const { return fallback_entries_; }
  uint64_t fallbackInstants() const { return fallback_instants_; }
  /// local_feedback instants without X(k) in time.
  uint64_t fallbackStatesMissing() const { return states_missing_; }
  const ActuatorOutputOptions& options() const { return options_; }

 private:
  /// The fallback's value for this instant (engaged).
  void fallback(const Eigen::VectorXd* state, OutputDecision* out);
  void clip(const Eigen::VectorXd& u, OutputDecision* out);
  void safe(OutputDecision* out);
  void hold(OutputDecision* out);

  ActuatorOutputOptions options_;
  double last_fresh_s_ = 0;
  bool timer_started_ = false;
  bool in_fallback_ = false;
  int64_t missing_in_row_ = 0;  // local_feedback instants without X(k) since the last one with it
  Eigen::VectorXd last_output_;
  OutputSource last_source_ = OutputSource::kBuffer;
  uint64_t clipped_ = 0, safe_instants_ = 0, safe_entries_ = 0;
  uint64_t fallback_entries_ = 0, fallback_instants_ = 0, states_missing_ = 0;
};

}  // namespace ncs
