/**
 * @file actuator_node.h
 * @brief actuator_node: the buffer of future control actions (§3.2, §3.3) ticking at t_k + θT.
 *
 * Subscribes `control` (ControlPacket, from the controller or the delay proxy) and `measurement`
 * (the local plant's samples, which give the sampling grid, the plant session and, for the
 * local_feedback fallback, x(k)); publishes `applied` (AppliedControl, one per instant),
 * `command` (Float64MultiArray, with output_type float64_multi_array), `~counters` and
 * `~receipts` (PacketReceipt, one per control packet received, with the buffer's verdict). A
 * local measurement that is malformed or has an implausible stamp or index (stamp_check.h) is
 * refused and counted: it can neither anchor the grid nor start a plant session. The decisions
 * are the core's (ActuatorBuffer, ActuatorOutput, CommandSubscriberWatch); this class times them
 * and publishes them. Parameters: config/actuator.yaml.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <condition_variable>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/loop/actuator_output.h"
#include "ncs_compensation/loop/command_watch.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/transport/loop_channel.h"

namespace ncs {

/// Private parameters of the actuator (config/actuator.yaml).
struct ActuatorNodeOptions {
  ActuatorMode mode = ActuatorMode::kCompensated;
  double plant_silence_periods = 5;  ///< stop ticking when the plant has been silent this long
  bool command_output = false;       ///< output_type float64_multi_array: publish `command`
  bool apply_on_arrival = false;  ///< apply U(s|s) when the packet arrives (delay-free reference)
  ActuatorOutputOptions output;   ///< limits, hold timeout, safe command, fallback
  double command_subscriber_timeout_s = 1.0;  ///< `command` without subscriber this long: ERROR
  bool command_on_shutdown = true;            ///< command_on_shutdown safe_command (false: none)
};
/// @param inputs q; @param actuator_phase θ; a real plant (output_type float64_multi_array) needs
/// θ = 0 unless @p model_has_input_delay (the augmented model of a continuous plant contains θT);
/// safe_command defaults to @p u_op (the scenario's operating input; empty: zeros)
ActuatorNodeOptions parseActuatorOptions(const class YamlReader& r, int inputs = 1,
                                         double actuator_phase = 0.0,
                                         bool model_has_input_delay = false,
                                         const Eigen::VectorXd& u_op = Eigen::VectorXd());

/// The actuator's own diagnostic thresholds (`diagnostics` block of config/actuator.yaml).
struct ActuatorDiagnostics {
  double hold_error_s = 0.2;  ///< ERROR while held (no packet of age <= H applied) longer, s (> 0)
  double hold_warn_fraction = 0.2;  ///< WARN when more of the window's instants were held, [0, 1]
};
ActuatorDiagnostics parseActuatorDiagnostics(const class YamlReader& r);

class ActuatorNode : public LoopNodeBase {
 public:
  ActuatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~ActuatorNode() override;

  /// An instant to tick: k and its ROS time t_k + θT.
  struct Instant {
    int64_t k = 0;
    ros::Time at;
  };
  /**
   * @brief The next instant to tick, or none while there is no plant (none yet, or its samples
   *        stopped for plant_silence_periods: then the safe command is output once).
   */
  std::optional<Instant> nextInstant();
  /**
   * @brief local_feedback: when the tick of @p k will be the fallback's, waits (up to a quarter of
   *        (1 − θ)T of ROS time, not in a callback) for the plant's measurement of k.
   */
  void awaitState(int64_t k);
  /**
   * @brief The actuator's work for instant @p k at ROS time @p now: the late tick, the watch of
   *        apply_on_arrival, or the buffer's U(k|s) (or the fallback's value). Never waits; an
   *        instant other than the next one (the grid was re-anchored) is ignored. The node's tick
   *        thread calls nextInstant(), sleeps to its time, awaitState() and tick(); a timer of
   *        several loops on one grid may do the same.
   */
  void tick(int64_t k, const ros::Time& now);

 private:
  /// The current plant session's sampling grid, from its measurements.
  struct PlantGrid {
    bool anchored = false;
    ros::Time t0;           ///< t_0 of the session's grid
    uint64_t session = 0;   ///< plant session
    uint64_t sessions = 0;  ///< plant sessions seen
    int64_t next_k = 0;     ///< the next instant to tick
    int64_t newest_k = 0;   ///< newest k of the session's measurements
    ros::Time last_receipt;
    int64_t state_k = std::numeric_limits<int64_t>::min();  ///< k of `state`
    Eigen::VectorXd state;                                  ///< x of the newest measurement
  };
  /// apply_on_arrival: the packets output when they arrive.
  struct Arrivals {
    ros::Time last;          ///< last packet output on arrival
    double delay_sum_s = 0;  ///< Σ (t_received − t_s)
    double delay_max_s = 0;
    uint64_t applied = 0;
  };
  /// What the node counts besides the buffer and the output stage.
  struct NodeCounters {
    uint64_t ticks_late = 0;
    uint64_t plant_silent_commands = 0;  ///< safe commands output when the plant went silent
    bool silence_command_sent = false;   ///< for the current silence
    std::map<std::string, uint64_t> measurement_rejected;  // by reason
  };
  /// The `command` topic: its watch, and the stop after the shutdown command.
  struct CommandState {
    explicit CommandState(double timeout_s) : watch(timeout_s) {}
    CommandSubscriberWatch watch;
    bool shut_down = false;  ///< stop() published the last command: nothing may follow it
  };
  /// The hold stretch and the statistics of the current diagnostics window.
  struct HoldStretch {
    int64_t since_k = -1;  ///< first instant of the current stretch; -1 when applying
    int64_t for_k = 0;     ///< instants held in it
    bool error = false;    ///< it has crossed hold_error_s (reported at once)
  };
  struct Window {
    uint64_t instants = 0, held = 0, ages = 0;
    int64_t age_min = 0, age_max = 0, age_sum = 0;  ///< of the unheld instants
  };

  void onControl(const ncs_compensation::ControlPacket::ConstPtr& msg);
  void onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg);
  /// A new plant session: anchor the grid on its stamps, forget the previous run (lock held).
  void anchorGrid(const ncs_compensation::Measurement& msg, const ros::Time& now);
  void tickLoop();
  void startThreads() override;
  void wakeThreads() override;
  void publishFinal() override;
  CounterSnapshot snapshot() override;
  void assess(diagnostic_updater::DiagnosticStatusWrapper& status) override;

  // The paths of an instant (lock held).
  void onPlantSilent();  // the samples stopped: the safe command once
  void tickLate(int64_t k, const ros::Time& now);
  void tickOnArrivalWatch(int64_t k, const ros::Time& now);
  void tickBuffer(int64_t k, const ros::Time& now);
  /// The model state X(k) for local_feedback into @p X, or nullptr when x(k) is not here.
  const Eigen::VectorXd* fallbackState(int64_t k, Eigen::VectorXd* X) const;
  /// Clips or replaces the buffer's decision (ActuatorOutput), publishes `command` and `applied`.
  void output(AppliedControl applied, const ros::Time& now);
  void publishCommand(const Eigen::VectorXd& u);
  void watchCommandTopic();  // the command's subscribers, every kCommandWatchPeriodS
  void noteApplied(const AppliedControl& a);  // hold and age statistics
  bool plantAlive(const ros::Time& now) const;

  Scenario scenario_;
  ActuatorNodeOptions options_;
  double period_s_;
  double state_wait_s_;  // local_feedback: how long a tick waits for x(k), s of ROS time

  std::mutex mutex_;  // guards everything below
  std::condition_variable state_arrived_;
  ActuatorBuffer buffer_;
  ActuatorOutput output_;
  PlantGrid grid_;
  Arrivals arrivals_;
  NodeCounters counters_;
  CommandState command_;
  uint64_t controller_session_ = 0;  // of the last accepted packet
  ActuatorDiagnostics diagnostics_;
  HoldStretch hold_;
  Window window_;

  ros::Subscriber measurement_sub_;  // local (plant host): always TCPROS
  ros::Publisher applied_pub_, receipts_pub_, command_pub_;
  ros::WallTimer command_watch_timer_;
  // Last, so destroyed first: the DDS reader thread is joined before what its callback uses goes.
  std::unique_ptr<ChannelReceiver<ncs_compensation::ControlPacket>> control_in_;  // TCPROS or DDS
};

}  // namespace ncs
