/**
 * @file run_logger_node.h
 * @brief run_logger_node: turns what the loop's nodes publish into the results contract.
 *
 * For each variant namespace `/<variant>` it subscribes `plant/measurement`, `actuator/applied`,
 * the nodes' `counters` and the proxies' `events`, and writes, once every instant k = −W..N has
 * been seen (or at shutdown / timeout, with the gaps counted and reported):
 * summary.csv, summary.md, `<variant>/{trajectory,steps,ages,counters,proxy_events}.csv`.
 * Fed by `rosbag play` of a recorded run, it reproduces the same files. Parameters:
 * config/run_logger.yaml.
 */
#pragma once

#include <ros/ros.h>

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/Counters.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/ProxyEvent.h"
#include "ncs_compensation/loop_simulator.h"
#include "ncs_compensation/scenario.h"

namespace ncs {

class YamlReader;

struct RunLoggerOptions {
  std::vector<Variant> variants = allVariants();  ///< namespaces /<variant> to log
  std::string output_dir;                          ///< required
  double timeout_s = 0.0;      ///< write whatever arrived after this long (0 = wait for completion)
  bool exit_when_done = true;  ///< shut down after writing (ends a launch where it is required)
};
RunLoggerOptions parseRunLoggerOptions(const YamlReader& r);

class RunLoggerNode {
 public:
  RunLoggerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  void spin();

 private:
  struct VariantLog {
    uint64_t plant_session = 0;  // the first session seen; later ones are counted, not mixed in
    std::map<int64_t, ncs_compensation::Measurement> measurements;
    std::map<int64_t, ncs_compensation::AppliedControl> applied;
    std::map<std::string, ncs_compensation::Counters> counters;  // latest per node
    std::vector<ncs_compensation::ProxyEvent> events;
    uint64_t other_session_messages = 0;
  };

  void onMeasurement(Variant v, const ncs_compensation::Measurement::ConstPtr& msg);
  void onApplied(Variant v, const ncs_compensation::AppliedControl::ConstPtr& msg);
  bool complete() const;
  /// Writes the contract; returns the number of instants missing from the logs.
  size_t write();

  Scenario scenario_;
  RunLoggerOptions options_;
  std::mutex mutex_;
  std::map<Variant, VariantLog> logs_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher done_pub_;
};

}  // namespace ncs
