/**
 * @file sensor_node.h
 * @brief sensor_node: the paper's sensor timestamping (§3.1) for a plant that is not ours.
 *
 * Subscribes `state` (sensor_msgs/JointState or std_msgs/Float64MultiArray, `~input_type`) and
 * `applied` (AppliedControl of the local actuator). On its own real-time thread, at
 * t_k = t_0 + kT (ROS time; sim time works) for k = −W .. N, it takes the newest input, refuses
 * it when older than `~max_input_age_s` (no measurement for k, counted as stale_input, warned once
 * per episode) and publishes `measurement` (X(k) in the model's order, k, t_k, session, sequence,
 * u_prev = the actuator's value for k − 1) to the controller channel and the local actuator.
 * With the scenario's `estimator:` block (issue 26) the input holds the p measured entries and
 * each sample runs the steady-state Kalman filter (estimation/sample_estimator.h): a prediction
 * with u_prev, an update with y(k); X(k) is x̂(k|k), `~innovation` carries the p innovations and
 * the NIS, and the status WARNs when the NIS mean over `~nis_window` leaves its 99 % band.
 * Publishes `~counters` and its status on `/diagnostics` (loop_node_base.h). Parameters:
 * config/sensor.yaml; the scenario under `scenario`.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>

#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/estimation/sample_estimator.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/loop/sensor_sampler.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/transport/loop_channel.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

namespace ncs {

class SensorNode : public LoopNodeBase {
 public:
  SensorNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~SensorNode() override;

 private:
  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onArray(const std_msgs::Float64MultiArray::ConstPtr& msg);
  void onApplied(const ncs_compensation::AppliedControl::ConstPtr& msg);
  /// Refuses (ConfigError) a `state` topic advertised with another type than ~input_type's.
  void checkStateTopicType() const;
  bool waitForConnections();
  void run();
  void startThreads() override;
  CounterSnapshot snapshot() override;
  void assess(diagnostic_updater::DiagnosticStatusWrapper& status) override;

  Scenario scenario_;
  uint64_t session_;

  std::mutex mutex_;  // guards the sampler and the counters
  SensorSampler sampler_;
  int64_t current_k_;
  uint64_t sequence_ = 0;
  uint64_t applied_other_session_ = 0;
  std::optional<SampleEstimator> estimator_;  // with the scenario's estimator block
  ros::Publisher innovation_pub_;             // ~innovation: p innovations, then the NIS

  ros::Subscriber state_sub_, applied_sub_;
  std::unique_ptr<ChannelSender<ncs_compensation::Measurement>> measurement_out_;
};

}  // namespace ncs
