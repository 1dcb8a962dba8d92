/**
 * @file actuator_node.h
 * @brief actuator_node: the buffer of future control actions (§3.2, §3.3) ticking at t_k + θT.
 *
 * Subscribes `control` (ControlPacket, from the controller or the delay proxy) and `measurement`
 * (the local plant's samples, which give the sampling grid and the plant session); publishes
 * `applied` (AppliedControl, one per instant), `~counters` and `~receipts` (PacketReceipt, one per
 * control packet received, with the buffer's verdict). A local measurement that is malformed or
 * has an implausible stamp or index (stamp_check.h) is refused and counted: it can neither
 * anchor the grid nor start a plant session. Parameters: config/actuator.yaml.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "ncs_compensation/ros/transport/loop_subscribe.h"

#include <memory>
#include <map>
#include <mutex>
#include <thread>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/loop/actuator_output.h"
#include "ncs_compensation/ros/transport/loop_channel.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {

/// Private parameters of the actuator (config/actuator.yaml).
struct ActuatorNodeOptions {
  ActuatorMode mode = ActuatorMode::kCompensated;
  double plant_silence_periods = 5;  ///< stop ticking when the plant has been silent this long
  bool command_output = false;       ///< output_type float64_multi_array: publish `command`
  bool apply_on_arrival = false;     ///< apply U(s|s) when the packet arrives (delay-free reference)
  ActuatorOutputOptions output;      ///< limits, hold timeout and safe command
};
/// @param inputs q; @param actuator_phase θ; a real plant (output_type float64_multi_array) needs
/// θ = 0 unless @p model_has_input_delay (the augmented model of a continuous plant contains θT)
ActuatorNodeOptions parseActuatorOptions(const class YamlReader& r, int inputs = 1,
                                         double actuator_phase = 0.0, bool model_has_input_delay = false);

class ActuatorNode {
 public:
  ActuatorNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~ActuatorNode();
  void spin();

 private:
  void onControl(const ncs_compensation::ControlPacket::ConstPtr& msg);
  void onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg);
  void tickLoop();
  void publishCounters();
  /// Clips or replaces the buffer's decision, publishes `command` and `applied` (lock held).
  void output(AppliedControl applied, bool deadline_miss, const ros::Time& now);

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  Scenario scenario_;
  ActuatorNodeOptions options_;
  double period_s_;

  std::mutex mutex_;  // guards everything below
  ActuatorBuffer buffer_;
  bool have_grid_ = false;
  ros::Time t0_;               // t_0 of the current plant session's grid
  uint64_t plant_session_ = 0;
  int64_t next_k_ = 0;
  int64_t newest_measurement_k_ = 0;  // newest k of the plant session's measurements
  ros::Time last_measurement_receipt_;
  uint64_t ticks_late_ = 0;
  uint64_t plant_sessions_ = 0;
  uint64_t controller_session_ = 0;
  std::map<std::string, uint64_t> measurement_rejected_;  // by reason
  ActuatorOutput output_;
  ros::Time last_arrival_;                // apply_on_arrival: last packet applied
  double arrival_delay_sum_s_ = 0;        // apply_on_arrival: t_received - t_s
  double arrival_delay_max_s_ = 0;
  uint64_t arrivals_applied_ = 0;
  bool silence_safe_sent_ = false;        // the safe command was output when the plant went silent
  uint64_t silence_safe_commands_ = 0;

  ros::CallbackQueue loop_queue_;
  std::unique_ptr<LoopQueueThread> loop_spinner_;
  ros::Subscriber measurement_sub_;  // local (plant host): always TCPROS
  ros::Publisher applied_pub_, counters_pub_, receipts_pub_, command_pub_;
  ros::WallTimer counters_timer_;
  std::thread tick_thread_;
  // Last, so destroyed first: the DDS reader thread is joined before what its callback uses goes.
  std::unique_ptr<ChannelReceiver<ncs_compensation::ControlPacket>> control_in_;  // TCPROS or DDS
};

}  // namespace ncs
