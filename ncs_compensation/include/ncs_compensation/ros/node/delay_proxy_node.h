/**
 * @file delay_proxy_node.h
 * @brief delay_proxy_node: the network emulator on one channel of the loop (docs/delay_proxy.md).
 *
 * Subscribes `in` and publishes `out` (Measurement for stream measurement, ControlPacket for
 * stream control) unchanged, when and as often as the NetworkEmulator decides, by its own release
 * thread; publishes one `~events` (ProxyEvent) per decision and `~counters`. Parameters: the
 * emulator options (config/delay_proxy.yaml) in the private namespace; the loop's T and θ, and
 * for `delay: {model: age}` the age chain, seed and first_k, default to the scenario's.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include "ncs_compensation/ros/transport/loop_subscribe.h"

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/network/network_emulator.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/transport/loop_channel.h"

namespace ncs {

class YamlReader;

/**
 * @brief The emulator options of a proxy: its private parameters, completed from the scenario
 *        (sampling_period_s, actuator_phase; seed and the age chain for the age model). A value
 *        given in both places must agree with the scenario's. The channel keys (`transport`,
 *        `dds`: loop_channel.h) are not the emulator's and are ignored here.
 * @throws ConfigError naming the parameter, value and rule
 */
EmulatorOptions proxyOptionsFromParams(const YamlReader& params, const Scenario& scenario);

class DelayProxyNode : public LoopNodeBase {
 public:
  DelayProxyNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~DelayProxyNode() override;

 private:
  template <class Msg>
  void onMessage(const boost::shared_ptr<const Msg>& msg);
  void releaseLoop();
  /// Publishes every packet due now, in the emulator's order; false when none was due.
  bool releaseDue();
  void publishEvent(const EmulatorEvent& event, const ros::Time& t_out);
  void startThreads() override;
  void wakeThreads() override;
  CounterSnapshot snapshot() override;

  Scenario scenario_;
  std::mutex release_mutex_;      // one releaser at a time (taken before mutex_, never after)
  std::mutex mutex_;              // guards the emulator and the stored messages
  std::condition_variable wake_;  // an arrival may have scheduled an earlier release
  std::unique_ptr<NetworkEmulator> emulator_;
  std::map<uint64_t, boost::shared_ptr<const void>> stored_;  // message per handle, as received
  std::function<void(const boost::shared_ptr<const void>&)> publish_out_;

  ros::Publisher events_pub_;
  std::string describe_;
  // The channel, TCPROS or DDS (loop_channel.h): one pair, of the stream's message type. Last, so
  // destroyed first: the DDS reader thread is joined before what its callback uses goes.
  std::unique_ptr<ChannelSender<ncs_compensation::Measurement>> out_measurement_;
  std::unique_ptr<ChannelSender<ncs_compensation::ControlPacket>> out_control_;
  std::unique_ptr<ChannelReceiver<ncs_compensation::Measurement>> in_measurement_;
  std::unique_ptr<ChannelReceiver<ncs_compensation::ControlPacket>> in_control_;
};

}  // namespace ncs
