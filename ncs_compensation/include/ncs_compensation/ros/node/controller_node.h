/**
 * @file controller_node.h
 * @brief controller_node: event-driven m-step prediction (eq. 7, 8) on each new measurement.
 *
 * Subscribes `measurement` (ncs_compensation/Measurement, tcpNoDelay or DDS: loop_channel.h),
 * publishes `control` (ncs_compensation/ControlPacket), `~counters` and `~receipts` (PacketReceipt,
 * one per measurement received, with the filter's verdict). Parameters: the scenario under
 * `scenario` (searched upwards from the node's namespace); see config/controller.yaml. Subscribes
 * `setpoint` (std_msgs/Float64MultiArray, p finite entries): held from the next measurement on
 * (SetpointSchedule::holdFrom), reported latched on `~setpoint_used` (SetpointChange);
 * docs/lab_model.md "Set-point from a topic".
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "ncs_compensation/ros/transport/loop_subscribe.h"

#include <std_msgs/Float64MultiArray.h>

#include <memory>
#include <optional>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/loop/measurement_filter.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/transport/loop_channel.h"

namespace ncs {

class ControllerNode : public LoopNodeBase {
 public:
  ControllerNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~ControllerNode() override;

 private:
  void onMeasurement(const ncs_compensation::Measurement::ConstPtr& msg);
  void onSetpoint(const std_msgs::Float64MultiArray::ConstPtr& msg);
  CounterSnapshot snapshot() override;

  Scenario scenario_;
  Predictor predictor_;
  MeasurementFilter filter_;
  uint64_t session_;
  uint64_t sequence_ = 0;
  uint64_t published_ = 0;
  SetpointSchedule setpoint_;                        // the scenario's, with the topic's latest hold
  std::optional<Eigen::VectorXd> pending_setpoint_;  // received, used from the next measurement
  uint64_t setpoint_accepted_ = 0, setpoint_wrong_length_ = 0, setpoint_non_finite_ = 0;
  ros::Subscriber setpoint_sub_;
  ros::Publisher setpoint_used_pub_;
  ros::Publisher receipts_pub_;
  std::mutex mutex_;
  // Last, so destroyed first: the DDS reader thread is joined before what its callback uses goes.
  std::unique_ptr<ChannelSender<ncs_compensation::ControlPacket>> control_out_;
  std::unique_ptr<ChannelReceiver<ncs_compensation::Measurement>> measurement_in_;  // TCPROS or DDS
};

}  // namespace ncs
