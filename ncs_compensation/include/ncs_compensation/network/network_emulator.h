/**
 * @file network_emulator.h
 * @brief The ROS-free core of the delay proxy (docs/delay_proxy.md): decides the fate of every
 * packet of one channel and releases the copies when they are due.
 *
 * Per arrival, in this order, each mechanism drawing from its own seeded stream (rngFor(seed, i)),
 * one draw set per arrival whatever the outcome, so that enabling one mechanism never changes the
 * draws of another:
 *   1. delay model: none | constant | iid | markov | age | trace (may mark the packet lost);
 *   2. loss: none | bernoulli | gilbert_elliott;
 *   3. reordering: the packet is held back by reordering.extra_delay_s;
 *   4. duplication: a second copy extra_delay_s after the (possibly held) original.
 * The emulator never touches the message: the node keeps it by handle and publishes it unchanged
 * when popDue() returns the handle. Time is passed in as a value (seconds of the node's steady
 * clock).
 *
 * Conservation at every instant: arrived + duplicated = released + lost() + inFlight().
 */
#pragma once

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/network/age_schedule.h"
#include "ncs_compensation/network/delay_trace.h"
#include "ncs_compensation/network/emulator_options.h"

namespace ncs {

/// What the node knows of one arriving message.
struct ArrivingPacket {
  uint64_t session = 0;   ///< sender's session id (plant_session or controller_session)
  uint64_t sequence = 0;  ///< sender's own sequence number
  int64_t source_k = 0;   ///< k of a measurement, s of a control packet
  double t_in_s = 0.0;    ///< arrival time at the proxy, seconds (node's steady clock)
  double sample_stamp_s =
      0.0;  ///< t_k or t_s carried in the message, same clock as t_in_s; age model only
};

/// The decisions of EmulatorEvent::decision (also the ProxyEvent message's).
namespace decision {
constexpr const char* kForward = "forward";  ///< delivered after the model's delay
constexpr const char* kReordered =
    "reordered";  ///< delivered, held back by reordering.extra_delay_s
constexpr const char* kDuplicate = "duplicate";  ///< the extra copy of a duplicated packet
constexpr const char* kSuperseded =
    "superseded";  ///< age model: released with the newer packet that replaces it
constexpr const char* kLate =
    "late";  ///< age model: arrived after its planned release, released at once
constexpr const char* kLostBernoulli = "lost_bernoulli";  ///< lost by loss.model bernoulli
constexpr const char* kLostBurst =
    "lost_burst";  ///< lost by loss.model gilbert_elliott (either state)
constexpr const char* kLostTrace = "lost_trace";            ///< the trace record says lost
constexpr const char* kTraceExhausted = "trace_exhausted";  ///< trace ran out with at_end: error
constexpr const char* kRejected = "rejected";  ///< unusable packet (non-finite time, absurd index
                                               ///< jump, age model: t_s > 1 s ahead of arrival)
}  // namespace decision

/// Ground truth of one decision; the node publishes one ncs_compensation/ProxyEvent per event.
struct EmulatorEvent {
  uint64_t handle = 0;  ///< unique per scheduled copy (from 1); 0 for a dropped packet
  Stream stream = Stream::kMeasurement;
  uint64_t session = 0;
  uint64_t sequence = 0;
  int64_t source_k = 0;
  double t_in_s = 0.0;
  /// Delay model state at arrival: markov state index, age model r_eff(target_k), iid table index,
  /// trace record index; for none/constant the Gilbert–Elliott state (0 good, 1 bad); else −1.
  int state = -1;
  int loss_state = -1;   ///< Gilbert–Elliott state at arrival (0 good, 1 bad), −1 without
  std::string decision;  ///< one of ncs::decision
  /// Delay of this copy from arrival to planned release, as drawn (model delay + reordering hold
  /// + duplication extra; age model: t_out_s − t_in_s); NaN when dropped.
  double intended_delay_s = NAN;
  double t_out_s = NAN;             ///< planned release time (NaN when dropped)
  std::optional<int64_t> target_k;  ///< age model: the actuator tick k_s the packet is meant for
};

/// Counts of everything the emulator did (reported by the node).
struct EmulatorCounters {
  uint64_t arrived = 0;     ///< packets given to onArrival()
  uint64_t forwarded = 0;   ///< arrivals scheduled for release (originals, any decision)
  uint64_t duplicated = 0;  ///< extra copies scheduled
  uint64_t reordered = 0;   ///< originals held back by reordering
  uint64_t lost_bernoulli = 0;
  uint64_t lost_burst = 0;       ///< Gilbert–Elliott losses
  uint64_t lost_trace = 0;       ///< records marked lost in the trace
  uint64_t trace_exhausted = 0;  ///< arrivals after the trace ran out (either at_end)
  uint64_t lost_trace_end = 0;   ///< of those, dropped (at_end: error)
  uint64_t trace_wraps = 0;      ///< times the trace restarted (at_end: wrap)
  uint64_t rejected = 0;         ///< unusable packets, dropped
  uint64_t superseded = 0;       ///< age model: released only to be replaced at once
  uint64_t late = 0;      ///< age model: meant to be applied, arrived after the planned release
  uint64_t released = 0;  ///< copies returned by popDue()
  /// Every dropped arrival: lost_bernoulli + lost_burst + lost_trace + lost_trace_end + rejected.
  uint64_t lost() const;
  /// Copies scheduled and not yet released: arrived + duplicated − lost() − released.
  uint64_t inFlight() const;
};

class NetworkEmulator {
 public:
  /**
   * @param options validated again here (ConfigError names "EmulatorOptions.<key>")
   * @param trace   records for delay model trace (loadDelayTraceCsv or the node's bag reader);
   *                must be non-empty for that model, ignored otherwise
   */
  explicit NetworkEmulator(EmulatorOptions options, std::vector<TraceRecord> trace = {});

  /// Decides the fate of one packet: one event per scheduled copy (original, then duplicate), or
  /// the single event of a dropped packet. Scheduled copies come back from popDue() when due.
  std::vector<EmulatorEvent> onArrival(const ArrivingPacket& packet);

  /// Copies whose release time is ≤ @p now_s, ordered by release time, ties in scheduling order.
  /// Each copy is returned exactly once.
  std::vector<EmulatorEvent> popDue(double now_s);

  /// Earliest pending release time, for the node's timer.
  std::optional<double> nextDue() const;
  /// Number of copies scheduled and not yet released.
  size_t pendingCount() const { return pending_.size(); }

  const EmulatorCounters& counters() const { return counters_; }
  const EmulatorOptions& options() const { return options_; }
  /// Age model: the ages drawn so far for k = first_k, first_k + 1, ... (empty for other models).
  std::vector<int64_t> drawnAges() const;

  /// Largest forward jump of the source index the age model accepts (it draws one age per sample).
  static constexpr int64_t kMaxSourceJump = 1000000;

 private:
  struct DelayDraw {
    int state = -1;
    double delay_s = 0.0;
    const char* drop = nullptr;  ///< decision when the delay model drops the packet
  };
  DelayDraw drawDelay();
  int stepLossState();
  const char* drawLoss(int loss_state);
  std::vector<EmulatorEvent> arriveAgeModel(const ArrivingPacket& packet, EmulatorEvent event,
                                            double u_duplicate);
  /// Schedules the original at @p t_out_s and, when drawn, its duplicate.
  std::vector<EmulatorEvent> scheduleCopies(EmulatorEvent event, double t_out_s, double delay_s,
                                            double u_duplicate);
  EmulatorEvent drop(EmulatorEvent event, const char* decision);
  void schedule(EmulatorEvent& event, double t_out_s, double delay_s);

  EmulatorOptions options_;
  std::vector<TraceRecord> trace_;
  EmulatorCounters counters_;
  Rng delay_rng_, jitter_rng_, loss_rng_, reorder_rng_, duplicate_rng_;
  Eigen::VectorXd stationary_;
  int markov_index_ = -1;
  int loss_state_ = -1;
  size_t trace_position_ = 0;
  std::unique_ptr<AgeSchedule> age_;
  std::optional<int64_t> largest_source_;
  uint64_t next_handle_ = 1;
  std::map<std::pair<double, uint64_t>, EmulatorEvent> pending_;  ///< by (t_out, handle)
};

}  // namespace ncs
