/**
 * @file run_recorder.h
 * @brief RunRecorder: the one place where the loop's ROS messages become the results contract.
 *
 * Used by run_logger_node (live topics, or `rosbag play`) and by the bag_to_results tool (rosbag
 * API), so a run and its bag give the same files. Per variant it keeps the measurements and
 * applied controls by k (first plant session seen; messages of other sessions are counted in
 * counters.csv as run_logger/other_session_messages, not mixed in), the latest Counters per node
 * and every ProxyEvent (proxy_events.csv lists them stream by stream, each stream in its
 * publication order, so a live run and its bag give the same file), and every PacketReceipt of
 * the receivers (receipts.csv, likewise). writeResults() writes summary.csv, summary.md and
 * `<variant>/{trajectory,steps,ages,counters,proxy_events,receipts}.csv` (results_writer.h).
 * Not thread-safe: the node serializes calls with its own mutex.
 */
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/Counters.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/PacketReceipt.h"
#include "ncs_compensation/ProxyEvent.h"
#include "ncs_compensation/SetpointChange.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {

/// Nodes whose `<node>/counters` a variant namespace has.
const std::vector<std::string>& counterNodes();
/// Proxies whose `<proxy>/events` a variant namespace has.
const std::vector<std::string>& proxyNodes();
/// Receivers whose `<node>/receipts` (PacketReceipt) a variant namespace has.
const std::vector<std::string>& receiptNodes();

class RunRecorder {
 public:
  RunRecorder(Scenario scenario, std::vector<Variant> variants);

  void addMeasurement(Variant v, const ncs_compensation::Measurement& msg);
  void addApplied(Variant v, const ncs_compensation::AppliedControl& msg);
  /// Keeps the latest counters of @p node (a name of counterNodes()).
  void addCounters(Variant v, const std::string& node, const ncs_compensation::Counters& msg);
  void addEvent(Variant v, const ncs_compensation::ProxyEvent& msg);
  void addReceipt(Variant v, const ncs_compensation::PacketReceipt& msg);
  /// A set-point the controller took from its topic (`controller/setpoint_used`): the h column
  /// of trajectory.csv (and IAE/ISE) use it from msg.from_k on (docs/lab_model.md).
  void addSetpointChange(Variant v, const ncs_compensation::SetpointChange& msg);

  /// True once every instant k = −W..N has a measurement and k = −W..N−1 an applied control.
  bool complete() const;
  /**
   * @brief Writes the contract into @p dir (created); @p source goes into summary.md.
   * @return the number of logged instants k = 0..N−1 left out for a missing message.
   */
  size_t writeResults(const std::string& dir, const std::string& source) const;

  const Scenario& scenario() const { return scenario_; }

 private:
  struct VariantLog {
    uint64_t plant_session = 0;  // the first session seen; later ones are counted, not mixed in
    std::map<int64_t, ncs_compensation::Measurement> measurements;
    std::map<int64_t, ncs_compensation::AppliedControl> applied;
    std::map<std::string, ncs_compensation::Counters> counters;  // latest per node
    std::vector<ncs_compensation::ProxyEvent> events;
    std::vector<ncs_compensation::PacketReceipt> receipts;
    std::map<int64_t, std::vector<double>> setpoint_changes;  // from_k -> value
    uint64_t other_session_messages = 0;
  };
  /// False (and counted) for a message of another plant session than the first one seen.
  static bool sameSession(VariantLog* log, uint64_t session);

  Scenario scenario_;
  std::map<Variant, VariantLog> logs_;
};

}  // namespace ncs
