/**
 * @file actuator_buffer.h
 * @brief The actuator node's buffer of future control actions (paper §3.2, §3.3, eq. (9)).
 *
 * Only the newest packet by source index s is kept ("only the packet with the latest time stamp
 * will be saved"); at sample k the actuator applies U(k|s) with age r_k = k − s. When r_k > H the
 * network has collapsed: the last applied value is held and the step is flagged (§3.3). In the
 * uncompensated variant (eq. 5) the actuator applies U(s|s) whatever the age. The consistent
 * mode (beyond the paper, input_consistent.h) corrects U(k|s) for the inputs really applied since
 * s.
 */
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <string>

#include "ncs_compensation/common/stamp_check.h"
#include "ncs_compensation/loop/input_consistent.h"

namespace ncs {

/// One control packet as the actuator receives it: U(s..s+H|s) plus identification.
struct ControlPacket {
  int64_t source_k = 0;             ///< s: sample index of the measurement it was computed from
  uint64_t plant_session = 0;       ///< session of the plant run that produced measurement s
  uint64_t controller_session = 0;  ///< session of the controller process that sent it
  uint64_t sequence = 0;            ///< sender's own sequence number (roscpp overwrites header.seq)
  Eigen::MatrixXd u;                ///< q×(H+1); column j is U(s+j|s)
  StampVerdict stamp = StampVerdict::kPlausible;  ///< the receiver's check of t_s (stamp_check.h)
};

/// What the actuator does with the packets.
enum class ActuatorMode {
  kCompensated,    ///< apply U(k|s), hold-last when r_k > H (eq. 9, §3.3)
  kUncompensated,  ///< apply U(s|s) whatever the age (eq. 5)
  kConsistent  ///< U(k|s) − K (X̃(k|s) − X̂(k|s)), input_consistent.h; hold-last when r_k > H
};
/// "compensated", "uncompensated", "consistent".
const char* toString(ActuatorMode mode);

/// Why a packet was refused. Every refusal is counted by reason.
enum class DropReason {
  kOlder = 0,     ///< s older than the buffered packet's
  kDuplicate,     ///< same s as the buffered packet
  kMalformed,     ///< wrong size or non-finite values
  kFuture,        ///< s newer than the current sample index: impossible for a real measurement
  kStaleSession,  ///< from another plant session (e.g. measured before a plant restart)
  kZeroStamp,     ///< sample stamp t_s zero (stamp_check.h)
  kFutureStamp,   ///< t_s too far ahead of the receiver's clock
  kPastStamp,     ///< t_s too far behind the receiver's clock
  kCount
};
const char* toString(DropReason reason);

/// Outcome of ActuatorBuffer::accept().
struct AcceptResult {
  bool accepted = false;
  DropReason reason = DropReason::kOlder;  ///< meaningful when !accepted
};

/// What was applied at one sample instant (published by the actuator node).
struct AppliedControl {
  int64_t k = 0;         ///< sample index
  Eigen::VectorXd u;     ///< value applied during [t_k, t_{k+1})
  int64_t age = -1;      ///< r_k = k − s of the buffered packet; −1 when none yet
  int64_t source_k = 0;  ///< s of the buffered packet (meaningless when age = −1)
  bool held = false;     ///< the last applied value was held (r_k > H or no packet)
};

/// Counters of everything the buffer saw.
struct ActuatorCounters {
  uint64_t accepted = 0;
  std::array<uint64_t, static_cast<size_t>(DropReason::kCount)> dropped{};
  uint64_t applied = 0;
  uint64_t held = 0;
  /// Consistent mode: instants s..k−1 whose applied input was not in the history (the packet's
  /// U(t|s) was used instead), e.g. the first packets after a start or a plant restart.
  uint64_t unknown_inputs = 0;
  uint64_t droppedTotal() const;
};

class ActuatorBuffer {
 public:
  /**
   * @param inputs  q, the number of control inputs
   * @param horizon H: packets must hold H+1 columns
   */
  ActuatorBuffer(int inputs, int horizon, ActuatorMode mode);
  /**
   * @brief Any mode; kConsistent needs @p model (A, B, K of the controller's nominal model).
   * @throws std::invalid_argument when the model does not fit q and H (kConsistent only).
   */
  ActuatorBuffer(int inputs, int horizon, ActuatorMode mode, ConsistentModel model);

  /// Only packets from this plant session are accepted from now on (0 accepts any session).
  void setPlantSession(uint64_t session) { plant_session_ = session; }
  /**
   * @brief The plant restarted: forget the buffered packet, the held value and the applied inputs
   *        (the new run starts at rest), accept only @p session from now on; the counters keep
   *        counting.
   */
  void resetForPlantSession(uint64_t session);
  /**
   * @brief The value output before the first packet and after resetForPlantSession() (bumpless
   *        start): the scenario's u_op, zeros by default. Also the current value while no packet
   *        has arrived yet.
   * @throws std::invalid_argument when @p u has not q finite entries
   */
  void setRestValue(const Eigen::VectorXd& u);

  /**
   * @brief Offers a packet received while the current sample index is @p current_k.
   * Rejects (and counts) malformed packets, implausible stamps (ControlPacket::stamp), stale
   * sessions, future, older and duplicate packets, checked in this order.
   */
  AcceptResult accept(const ControlPacket& packet, int64_t current_k);

  /// The control value for sample @p k (call once per sample, in increasing k).
  AppliedControl apply(int64_t k);

  /**
   * @brief The plant really received @p u at instant @p k, not apply()'s value: clipped to the
   *        actuator's limits, the safe command, or (a late tick) the value it held. The consistent
   *        correction integrates what the plant got; the other modes ignore it.
   */
  void recordOutput(int64_t k, const Eigen::VectorXd& u);

  bool hasPacket() const { return has_packet_; }
  /// The value applied last (the rest value, zero by default, before the first apply()).
  const Eigen::VectorXd& lastApplied() const { return last_applied_; }
  const ControlPacket& packet() const { return packet_; }
  const ActuatorCounters& counters() const { return counters_; }
  int horizon() const { return horizon_; }
  ActuatorMode mode() const { return mode_; }

 private:
  /// The value for instant @p k by the mode; apply() records it.
  AppliedControl select(int64_t k);

  int inputs_;
  int horizon_;
  ActuatorMode mode_;
  uint64_t plant_session_ = 0;
  bool has_packet_ = false;
  ControlPacket packet_;
  Eigen::VectorXd last_applied_;
  Eigen::VectorXd rest_;  // output before the first packet (setRestValue), zeros by default
  ActuatorCounters counters_;
  InputConsistentCorrection correction_;  ///< used in kConsistent only
};

}  // namespace ncs
