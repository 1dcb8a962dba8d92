/**
 * @file delay_monitor_node.h
 * @brief delay_monitor_node: the live age-chain monitor (issue 16, docs/monitor.md).
 *
 * Subscribes `actuator/applied` (AppliedControl: the applied age r_k at every k) and
 * `actuator/receipts` (PacketReceipt, counted), keeps the DelayMonitor core (delay_monitor.h) on
 * a sliding window, and publishes every ~publish_period_s the estimate, the change test, the
 * horizon advice and the live stability verdict on `~estimate` (DelayChainEstimate) and in
 * /diagnostics (OK / WARN: change detected or margin under ~stability_margin_warn / ERROR: the
 * live chain is not mean-square stable for the scenario's K). The mean-square test of the
 * nominal loop (ms_stability.h) on the live chain runs on its own thread at SCHED_OTHER, nice 10,
 * every ~stability_period_s; the node runs with Priority::kNormal, so nothing of it competes with
 * the loop's real-time threads. Parameters: config/delay_monitor.yaml; the scenario from
 * /scenario. A new plant session restarts the window (counted).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/PacketReceipt.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/monitor/monitor_config.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/stability/extended_model.h"

namespace ncs {

class DelayMonitorNode : public LoopNodeBase {
 public:
  DelayMonitorNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~DelayMonitorNode() override;

 private:
  void onApplied(const ncs_compensation::AppliedControl::ConstPtr& msg);
  void onReceipt(const ncs_compensation::PacketReceipt::ConstPtr& msg);
  void publish();
  void stabilityLoop();
  void startThreads() override;
  void wakeThreads() override;
  CounterSnapshot snapshot() override;
  void assess(diagnostic_updater::DiagnosticStatusWrapper& status) override;

  Scenario scenario_;
  MonitorConfig config_;
  ExtendedModel model_;
  std::mutex
      mutex_;  // the monitor, the verdict and the counters: callbacks, timer, stability thread
  std::unique_ptr<DelayMonitor> monitor_;
  std::optional<uint64_t> plant_session_;
  int64_t sessions_ = 0, receipts_accepted_ = 0, receipts_dropped_ = 0;
  std::optional<double> ms_radius_;
  std::optional<ChangeTest> shown_test_;
  std::condition_variable wake_;
  ros::Subscriber applied_sub_, receipts_sub_;
  ros::Publisher estimate_pub_;
  ros::WallTimer publish_timer_;
};

}  // namespace ncs
