/**
 * @file run_recorder.h
 * @brief RunRecorder: the one place where the loop's ROS messages become the results contract.
 *
 * Used by run_logger_node (live topics, or `rosbag play`) and by the bag_to_results tool (rosbag
 * API), so a run and its bag give the same files. Per variant it keeps the measurements and
 * applied controls by k (first plant session seen; messages of other sessions are counted in
 * counters.csv as run_logger/other_session_messages, not mixed in; of that session, a
 * measurement or applied value that is not n resp. q finite numbers is refused and counted as
 * run_logger/{measurement,applied}_malformed, and a second one for the same k as
 * run_logger/{measurement,applied}_duplicate: the first valid one is kept, as the plant applies
 * the first valid value per instant), the latest Counters per node
 * and every ProxyEvent (proxy_events.csv lists them stream by stream, each stream in its
 * publication order, so a live run and its bag give the same file), and every PacketReceipt of
 * the receivers (receipts.csv, likewise). writeResults() writes summary.csv, summary.md and
 * `<loop>/{trajectory,steps,ages,counters,proxy_events,receipts}.csv` (results_writer.h) and
 * loops.csv (loop,role: which variant each loop is). Loops are named by their namespace
 * (LoopSpec); the default loops are the paper's three, `/<variant>` with role <variant>, whose
 * layout is `<variant>/...`. Not thread-safe: the node serializes calls with its own mutex.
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

/// One loop to log: the namespace its nodes run in and which of the paper's loops it is.
struct LoopSpec {
  /// The loop's namespace without leading or trailing '/', e.g. "compensated" or "lab/robot1";
  /// also its results subdirectory and its name in summary.csv.
  std::string name;
  Variant role = Variant::kCompensated;  ///< the variant the loop runs (its actuator mode)
  /// The namespace as given: absolute if it starts with '/', else resolved in the subscriber's
  /// namespace (the launch files run the logger at the root, where both are the same).
  std::string ns;
};
/// The paper's three loops: /delay_free, /uncompensated, /compensated, each of its own role.
std::vector<LoopSpec> defaultLoops();
/**
 * @brief A loop from a namespace and a role name; @p ns may have leading/trailing '/' (dropped).
 * @throws ConfigError naming @p where for an empty or invalid ROS namespace or an unknown role
 */
LoopSpec makeLoopSpec(const std::string& ns, const std::string& role, const std::string& where);
/// "NS:ROLE" (bag_to_results --loop), e.g. "lab/robot1:compensated"; throws ConfigError.
LoopSpec parseLoopSpec(const std::string& text, const std::string& where);
/// Throws ConfigError naming @p where if the list is empty or two loops have the same name.
void checkLoops(const std::vector<LoopSpec>& loops, const std::string& where);

class RunRecorder {
 public:
  /// @p loops: checked with checkLoops(); messages are added by the index of a loop in it.
  RunRecorder(Scenario scenario, std::vector<LoopSpec> loops);

  void addMeasurement(size_t loop, const ncs_compensation::Measurement& msg);
  void addApplied(size_t loop, const ncs_compensation::AppliedControl& msg);
  /// Keeps the latest counters of @p node (a name of counterNodes()).
  void addCounters(size_t loop, const std::string& node, const ncs_compensation::Counters& msg);
  void addEvent(size_t loop, const ncs_compensation::ProxyEvent& msg);
  void addReceipt(size_t loop, const ncs_compensation::PacketReceipt& msg);
  /// A set-point the controller took from its topic (`controller/setpoint_used`): the h column
  /// of trajectory.csv (and IAE/ISE) use it from msg.from_k on (docs/lab_model.md).
  void addSetpointChange(size_t loop, const ncs_compensation::SetpointChange& msg);

  /// True once every instant k = −W..N has a measurement and k = −W..N−1 an applied control.
  bool complete() const;
  /**
   * @brief Writes the contract into @p dir (created); @p source goes into summary.md.
   * @return the number of logged instants k = 0..N−1 left out for a missing message.
   */
  size_t writeResults(const std::string& dir, const std::string& source) const;

  const Scenario& scenario() const { return scenario_; }
  const std::vector<LoopSpec>& loops() const { return loops_; }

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
    uint64_t measurement_malformed = 0, measurement_duplicate = 0;  // of the logged session
    uint64_t applied_malformed = 0, applied_duplicate = 0;
  };
  /// False (and counted) for a message of another plant session than the first one seen.
  static bool sameSession(VariantLog* log, uint64_t session);

  Scenario scenario_;
  std::vector<LoopSpec> loops_;
  std::vector<VariantLog> logs_;  // by loop index
};

}  // namespace ncs
