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

#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/loop/actuator_output.h"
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
  ActuatorOutputOptions output;   ///< limits, hold timeout and safe command
};
/// @param inputs q; @param actuator_phase θ; a real plant (output_type float64_multi_array) needs
/// θ = 0 unless @p model_has_input_delay (the augmented model of a continuous plant contains θT)
ActuatorNodeOptions parseActuatorOptions(const class YamlReader& r, int inputs = 1,
                                         double actuator_phase = 0.0,
                                         bool model_has_input_delay = false);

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

 private:
  void onControl(const ncs_compensation::ControlPacket::ConstPtr& msg);
  void onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg);
  void tickLoop();
  void startThreads() override;
  CounterSnapshot snapshot() override;
  void assess(diagnostic_updater::DiagnosticStatusWrapper& status) override;
  void noteApplied(const AppliedControl& a);  // hold and age statistics, under mutex_
  /// Clips or replaces the buffer's decision, publishes `command` and `applied` (lock held).
  void output(AppliedControl applied, bool deadline_miss, const ros::Time& now);

  Scenario scenario_;
  ActuatorNodeOptions options_;
  double period_s_;

  std::mutex mutex_;  // guards everything below
  ActuatorBuffer buffer_;
  bool have_grid_ = false;
  ros::Time t0_;  // t_0 of the current plant session's grid
  uint64_t plant_session_ = 0;
  int64_t next_k_ = 0;
  int64_t newest_measurement_k_ = 0;  // newest k of the plant session's measurements
  ros::Time last_measurement_receipt_;
  uint64_t ticks_late_ = 0;
  uint64_t plant_sessions_ = 0;
  uint64_t controller_session_ = 0;
  std::map<std::string, uint64_t> measurement_rejected_;  // by reason
  ActuatorOutput output_;
  ros::Time last_arrival_;          // apply_on_arrival: last packet applied
  double arrival_delay_sum_s_ = 0;  // apply_on_arrival: t_received - t_s
  double arrival_delay_max_s_ = 0;
  uint64_t arrivals_applied_ = 0;
  bool silence_safe_sent_ = false;  // the safe command was output when the plant went silent
  uint64_t silence_safe_commands_ = 0;
  bool safe_state_ = false;      // the last output was the safe command
  Eigen::VectorXd last_output_;  // the value output last (after clipping / safe command)
  ActuatorDiagnostics diagnostics_;
  int64_t held_since_k_ = -1;  // first instant of the current hold stretch; -1 when applying
  int64_t held_for_k_ = 0;     // instants held in the current stretch
  bool hold_error_ = false;    // the stretch has crossed hold_error_s (reported at once)
  uint64_t window_instants_ = 0, window_held_ = 0, window_ages_ = 0;      // since the last status
  int64_t window_age_min_ = 0, window_age_max_ = 0, window_age_sum_ = 0;  // of unheld instants

  ros::Subscriber measurement_sub_;  // local (plant host): always TCPROS
  ros::Publisher applied_pub_, receipts_pub_, command_pub_;
  // Last, so destroyed first: the DDS reader thread is joined before what its callback uses goes.
  std::unique_ptr<ChannelReceiver<ncs_compensation::ControlPacket>> control_in_;  // TCPROS or DDS
};

}  // namespace ncs
