/**
 * @file loop_channel.h
 * @brief The loop's channel endpoints (Measurement, ControlPacket) behind one small interface, over
 *        TCPROS (tcpNoDelay, one machine) or Cyclone DDS (best-effort UDP, between hosts);
 *        docs/multihost_dds.md.
 *
 * A sender always publishes its ROS topic locally (so `rosbag record` on each host captures the
 * run) and, with `transport: dds`, also writes the sample to the DDS topic named after the
 * resolved ROS topic (`ncs` + name, e.g. `ncs/compensated/plant/measurement`): the remaps of
 * loop.launch wire both transports alike. A receiver takes its messages from one transport only
 * and hands them to the same callback: from its own callback queue (TCPROS) or from the DDS reader
 * thread (DDS). Parameters (private, documented in each node's config yaml): `transport` (ros |
 * dds, default ros), `dds/domain_id` (0..230, default 0), `dds/history_depth` (1..1000 samples,
 * default 16), `dds/delivery` (waitset | listener, default waitset: DdsDelivery).
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/transport/dds_channel.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

namespace ncs {

enum class Transport { kRos, kDds };

struct ChannelOptions {
  Transport transport = Transport::kRos;
  DdsOptions dds;
};

/// The private parameter keys read by parseChannelOptions (for the nodes' rejectUnknownKeys).
std::vector<std::string> withChannelKeys(std::vector<std::string> keys);
/**
 * @brief Reads `transport` and `dds` {domain_id, history_depth, delivery} from a node's private
 *        parameters.
 * @throws ConfigError naming the parameter, the value and the rule
 */
ChannelOptions parseChannelOptions(const YamlReader& params);
/// @p params without the channel keys, for option parsers that reject unknown keys.
YamlReader withoutChannelKeys(const YamlReader& params);
const char* toString(Transport transport);

/// The DDS topic of a resolved ROS topic name ("/a/b" -> "ncs/a/b").
std::string ddsTopicName(const std::string& resolved_ros_topic);

/// One sending endpoint of a channel: ROS always, plus DDS when configured.
template <class Msg>
class ChannelSender {
 public:
  ChannelSender(ros::NodeHandle& nh, const std::string& topic, const ChannelOptions& options) {
    pub_ = nh.advertise<Msg>(topic, 100);
    if (options.transport == Transport::kDds) {
      dds_ = std::make_unique<DdsWriter<Msg>>(ddsTopicName(pub_.getTopic()), options.dds);
    }
  }
  /// Publishes on ROS and, with DDS, writes the sample (best effort: a failed write is counted).
  void send(const Msg& msg) {
    pub_.publish(msg);
    if (dds_) dds_->write(msg);
  }
  /// The same by pointer: a subscriber in the same process (nodelets in one manager) gets this
  /// very message, not a copy; @p msg must not change afterwards.
  void send(const boost::shared_ptr<const Msg>& msg) {
    pub_.publish(msg);
    if (dds_) dds_->write(*msg);
  }
  /// ROS subscribers plus matched DDS readers.
  uint32_t subscribers() const {
    return pub_.getNumSubscribers() + (dds_ ? dds_->matchedReaders() : 0u);
  }
  /// Failed DDS writes (0 over TCPROS).
  uint64_t writeFailures() const { return dds_ ? dds_->writeFailures() : 0u; }
  std::string describe() const {
    return pub_.getTopic() + (dds_ ? " (+DDS " + dds_->topic() + ")" : "");
  }

 private:
  ros::Publisher pub_;
  std::unique_ptr<DdsWriter<Msg>> dds_;
};

/// One receiving endpoint of a channel: TCPROS (tcpNoDelay, @p queue) or a DDS reader thread.
template <class Msg>
class ChannelReceiver {
 public:
  using Callback = std::function<void(const boost::shared_ptr<const Msg>&)>;

  ChannelReceiver(ros::NodeHandle& nh, const std::string& topic, ros::CallbackQueue* queue,
                  Callback callback, const ChannelOptions& options) {
    if (options.transport == Transport::kDds) {
      ros_topic_ = nh.resolveName(topic);
      dds_ = std::make_unique<DdsReader<Msg>>(ddsTopicName(ros_topic_), options.dds,
                                              std::move(callback));
    } else {
      sub_ = subscribeLoop<Msg>(nh, topic, queue, std::move(callback));
      ros_topic_ = sub_.getTopic();
    }
  }
  /// ROS publishers or matched DDS writers.
  uint32_t publishers() const { return dds_ ? dds_->matchedWriters() : sub_.getNumPublishers(); }
  /// Samples the DDS reader reports lost (Cyclone's SAMPLE_LOST status; 0 over TCPROS).
  uint64_t samplesLost() const { return dds_ ? dds_->samplesLost() : 0u; }
  std::string describe() const { return dds_ ? "DDS " + dds_->topic() : ros_topic_; }

 private:
  std::string ros_topic_;
  ros::Subscriber sub_;
  std::unique_ptr<DdsReader<Msg>> dds_;
};

}  // namespace ncs
