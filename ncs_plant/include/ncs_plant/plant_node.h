/**
 * @file plant_node.h
 * @brief plant_node: the simulated plant with its sensor, stepping on the sampling grid.
 *
 * At t_k = t_0 + kT it steps with the actuator's value for k−1 (a missing one is a deadline miss:
 * held, counted, logged) and publishes `measurement` (X(k), k, t_k, session, sequence). Subscribes
 * `applied` (AppliedControl). Runs k = −W .. N (W warm-up samples at rest, h = 0), then idles.
 * Parameters: the scenario under `scenario`; private ones in config/plant.yaml.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "ncs_compensation/ros/transport/loop_subscribe.h"

#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/transport/loop_channel.h"
#include "ncs_plant/plant_simulator.h"

namespace ncs {

class YamlReader;

/// Private parameters of the plant node (config/plant.yaml).
struct PlantNodeOptions {
  double start_delay_s = 1.0;          ///< wait after the local connections are up, s (>= 0)
  double connection_timeout_s = 30.0;  ///< give up waiting for subscribers after this long, s (> 0)
  int expected_subscribers = 2;        ///< subscribers of `measurement` to wait for (>= 0)
};
PlantNodeOptions parsePlantOptions(const YamlReader& r);

class PlantNode : public LoopNodeBase {
 public:
  PlantNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~PlantNode() override;

 private:
  void onApplied(const ncs_compensation::AppliedControl::ConstPtr& msg);
  void run();
  bool waitForConnections();
  void startThreads() override;
  CounterSnapshot snapshot() override;

  Scenario scenario_;
  PlantNodeOptions options_;
  uint64_t session_;

  std::mutex mutex_;                            // guards the applied values and the counters
  std::map<int64_t, Eigen::VectorXd> applied_;  // the actuator's value per instant
  uint64_t samples_published_ = 0;
  uint64_t applied_received_ = 0;
  uint64_t applied_stale_ = 0;  // other plant session or an instant already stepped
  uint64_t applied_duplicate_ = 0;
  uint64_t applied_malformed_ = 0;  // u not q finite values: refused, so it cannot take the slot
  uint64_t applied_future_ =
      0;  // an instant more than a period ahead of the grid: not the actuator's
  std::unique_ptr<PlantSimulator> sim_;
  int64_t last_stepped_k_;
  ros::Time t0_;  // t_0 of the grid, zero until the run starts

  ros::Subscriber applied_sub_;
  std::unique_ptr<ChannelSender<ncs_compensation::Measurement>>
      measurement_out_;  // ROS, + DDS if set
};

}  // namespace ncs
