/**
 * @file loop_node_base.h
 * @brief The common lifecycle of the loop's nodes (controller, actuator, delay proxy, run logger,
 *        plant): threads, the 1 Hz `~counters`, diagnostics on `/diagnostics`, and shutdown.
 *
 * A node derives from LoopNodeBase and takes its NodeHandles from the caller, so that the same
 * class runs in a node process (spin(): start(), wait for SIGINT/SIGTERM, stop()) and in a
 * nodelet (start() in onInit, stop() in the destructor; the nodelet manager spins the global
 * queue). The node's time-critical callbacks go to loopQueue(), served from start() to stop() by
 * the real-time thread its loop namespace has in this process (LoopQueueGroup,
 * loop_queue_group.h: in a nodelet manager the loop's nodes share it); the node's own threads are
 * started with startThread() and must end when stopping() is true. A timed thread (plant step,
 * actuator tick, proxy release, sensor sampling) publishes inside a
 * LoopQueueGroup::InlineScope(loopGroup()): the callbacks that its message starts in this process
 * run on it, without waking the loop queue thread. A derived destructor calls stop() first, so
 * that no thread outlives what it uses.
 *
 * Diagnostics (docs/ros_loop.md): one status per node, named after the node, updated every
 * `diagnostics/period_s` and at once when a node calls requestDiagnostics() (e.g. the actuator
 * when its hold crosses the ERROR threshold). It carries every counter, its rate over the last
 * window, and a level from the window's drop and deadline-miss fractions against the thresholds
 * below, merged with the node's own assessment (assess()).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ncs_compensation/Counters.h"
#include "ncs_compensation/ros/transport/loop_queue_group.h"

namespace ncs {

class YamlReader;

/// A node's counters at one instant: its session and (name, value) pairs, in publication order.
struct CounterSnapshot {
  uint64_t session = 0;
  std::vector<std::pair<std::string, uint64_t>> values;
};

/**
 * @brief Which counters the generic diagnostics weigh. Each entry is a counter name or a prefix
 *        ending in '_' (every counter starting with it). Over a window, drop fraction =
 *        Δdrops / Δtraffic and miss fraction = Δmisses / Δinstants.
 */
struct DiagnosticSpec {
  std::vector<std::string> traffic;   ///< messages the node received
  std::vector<std::string> drops;     ///< of those, refused or lost (faults, not emulation)
  std::vector<std::string> instants;  ///< sampling instants the node served (empty: none)
  std::vector<std::string> misses;    ///< of those, deadline misses
};

/// The thresholds of the `diagnostics` block of a node's private parameters (config/*.yaml).
struct DiagnosticThresholds {
  double period_s = 1.0;             ///< update period, s, in [0.05, 60]
  double drop_warn_fraction = 0.1;   ///< WARN above this drop fraction, in [0, 1]
  double drop_error_fraction = 0.5;  ///< ERROR above this drop fraction, in [warn, 1]
  double miss_warn_fraction = 0.0;   ///< WARN above this deadline-miss fraction, in [0, 1]
  double miss_error_fraction = 0.1;  ///< ERROR above this deadline-miss fraction, in [warn, 1]
};

/// The keys of DiagnosticThresholds (a node adds its own to the block).
const std::vector<std::string>& diagnosticThresholdKeys();

/**
 * @brief Reads DiagnosticThresholds from @p params' `diagnostics` block (absent: defaults),
 *        refusing keys other than diagnosticThresholdKeys() and @p node_keys.
 * @throws ConfigError naming the parameter, value and rule
 */
DiagnosticThresholds parseDiagnosticThresholds(const YamlReader& params,
                                               const std::vector<std::string>& node_keys = {});

/// The `diagnostics` block of @p params as a reader (an empty mapping when absent).
YamlReader diagnosticsBlock(const YamlReader& params);

/// How a node uses the base.
struct LoopNodeTraits {
  int spinner_threads = 1;  ///< threads of the global-queue spinner in a node process
  bool loop_queue = true;   ///< serve loopQueue() by the loop's real-time LoopQueueGroup
  bool counters = true;     ///< publish `~counters` (latched) every second and at stop()
};

class LoopNodeBase {
 public:
  LoopNodeBase(ros::NodeHandle nh, ros::NodeHandle private_nh, const LoopNodeTraits& traits,
               const DiagnosticSpec& spec, const DiagnosticThresholds& thresholds);
  virtual ~LoopNodeBase();
  LoopNodeBase(const LoopNodeBase&) = delete;
  LoopNodeBase& operator=(const LoopNodeBase&) = delete;

  /// Node process: start(true), wait until stopRequested() or finish(), then stop(); rethrows
  /// what a node thread threw (which also ends the wait).
  void spin();
  /**
   * @brief Starts the loop queue thread, the node's threads (startThreads()), the counters timer
   *        and the diagnostics thread; with @p own_spinner also a spinner of the global queue
   *        (a nodelet's manager spins it). Returns at once.
   */
  void start(bool own_spinner);
  /// Ends and joins every thread, then publishes the node's last messages (publishFinal()) and
  /// the final counters. Idempotent.
  void stop();
  /// True once stop() was called, SIGINT/SIGTERM arrived or ROS shuts down.
  bool stopping() const;
  /// True once the node said its work is done (finish()).
  bool finished() const { return finished_; }

 protected:
  /// Starts the node's own threads (with startThread()); called by start().
  virtual void startThreads() {}
  /// Wakes the node's threads blocked on its own condition variables; called by stop().
  virtual void wakeThreads() {}
  /**
   * @brief The node's last messages (the actuator's shutdown command), once, from stop(): after
   *        its threads have ended and its loop callbacks have stopped, before the final counters.
   *        Whatever it publishes must be on the wire before it returns (roscpp drops what is
   *        still queued when the publisher goes).
   */
  virtual void publishFinal() {}
  /// The node's counters (taken under the node's lock; published outside it).
  virtual CounterSnapshot snapshot() { return {}; }
  /// The node's own assessment, merged into the status after the generic one.
  virtual void assess(diagnostic_updater::DiagnosticStatusWrapper& status) {}

  void startThread(std::function<void()> body);
  /// Publishes the counters now (also from a node's thread, e.g. the plant at the end of a run).
  void publishCounters();
  /// Asks the diagnostics thread for an update now; cheap, safe from a real-time thread.
  void requestDiagnostics();
  /// The node's work is done: spin() returns (the run logger with exit_when_done).
  void finish() { finished_ = true; }
  /// The node's loop callback queue (null without LoopNodeTraits::loop_queue).
  ros::CallbackQueue* loopQueue();
  /// The loop's queue group in this process (null without LoopNodeTraits::loop_queue): a node's
  /// timed thread publishes inside a LoopQueueGroup::InlineScope of it (loop_queue_group.h).
  LoopQueueGroup* loopGroup() { return queue_group_.get(); }
  /// The node's name (its private namespace), as in Counters.node and the diagnostic status.
  const std::string& name() const { return name_; }
  const DiagnosticThresholds& thresholds() const { return thresholds_; }

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;

 private:
  void diagnosticsLoop();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  LoopNodeTraits traits_;
  DiagnosticSpec spec_;
  DiagnosticThresholds thresholds_;
  std::string name_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::atomic<bool> started_{false};
  bool own_spinner_ = false;
  std::mutex error_mutex_;
  std::exception_ptr error_;                          // the first exception of a node thread
  std::mutex stop_mutex_;                             // serialises stop()
  std::shared_ptr<LoopQueueGroup> queue_group_;       // before the queue: it outlives it
  std::shared_ptr<GroupedCallbackQueue> loop_queue_;  // outlives the subscriptions using it
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::vector<std::thread> threads_;
  ros::Publisher counters_pub_;
  ros::WallTimer counters_timer_;

  diagnostic_updater::Updater updater_;
  std::mutex diag_mutex_;
  std::condition_variable diag_wake_;
  bool diag_requested_ = false;
  std::thread diag_thread_;
  std::map<std::string, uint64_t> last_values_;  // the previous window's counters
  ros::WallTime last_time_;
};

}  // namespace ncs
