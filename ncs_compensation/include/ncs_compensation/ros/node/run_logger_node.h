/**
 * @file run_logger_node.h
 * @brief run_logger_node: turns what the loop's nodes publish into the results contract.
 *
 * For each loop namespace (`~loops`, resolved in the logger's namespace; default the paper's
 * `/delay_free`, `/uncompensated`, `/compensated`) it subscribes `plant/measurement`,
 * `actuator/applied`, the nodes' `counters` and the proxies' `events`, and writes, once every
 * instant k = −W..N has been seen (or at shutdown / timeout, with the gaps counted and reported):
 * summary.csv, summary.md, loops.csv, `<loop>/{trajectory,steps,ages,counters,proxy_events}.csv`
 * where `<loop>` is the namespace, e.g. `compensated` or `lab/robot1`.
 * The files are written by RunRecorder (run_recorder.h), which bag_to_results shares.
 * Fed by `rosbag play` of a recorded run, it reproduces the same files. Parameters:
 * config/run_logger.yaml.
 */
#pragma once

#include <ros/ros.h>

#include <mutex>
#include <string>
#include <vector>

#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/ros/bag/run_recorder.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"

namespace ncs {

class YamlReader;

struct RunLoggerOptions {
  std::vector<LoopSpec> loops = defaultLoops();  ///< loops to log, by namespace and role
  std::string output_dir;                        ///< required
  double timeout_s = 0.0;      ///< write whatever arrived after this long (0 = wait for completion)
  bool exit_when_done = true;  ///< shut down after writing (ends a launch where it is required)
};
RunLoggerOptions parseRunLoggerOptions(const YamlReader& r);

class RunLoggerNode : public LoopNodeBase {
 public:
  RunLoggerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~RunLoggerNode() override;

 private:
  void startThreads() override;
  void assess(diagnostic_updater::DiagnosticStatusWrapper& status) override;
  void waitAndWrite();
  bool complete();
  /// Writes the contract; returns the number of instants missing from the logs.
  size_t write();

  RunLoggerOptions options_;
  std::mutex mutex_;  // the subscriber callbacks run on two spinner threads
  RunRecorder recorder_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher done_pub_;
  std::atomic<bool> written_{false};
  std::atomic<size_t> missing_{0};
};

}  // namespace ncs
