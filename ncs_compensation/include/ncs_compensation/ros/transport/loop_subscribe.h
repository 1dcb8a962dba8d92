/**
 * @file loop_subscribe.h
 * @brief The one way the loop subscribes: tcpNoDelay (Nagle adds ~40 ms otherwise) and a callback
 *        queue of the caller's (a node's loopQueue(), served by its loop's real-time thread,
 *        loop_queue_group.h; docs/design.md §3).
 *
 * Only for the benchmark (tests/bench/bench_loop.sh): a `tcp_nodelay: false` parameter found by
 * searching upwards from @p nh's namespace (loop.launch arg `tcp_nodelay`) subscribes without
 * tcpNoDelay, to measure what Nagle costs. Default and every other use: tcpNoDelay on.
 *
 * Every subscription made here checks the serialized bytes before roscpp deserializes them
 * (serialized_layout.h, docs/testing.md "Reliability", finding F1): a message whose length prefixes
 * do not fit in its bytes is dropped, logged (throttled) and counted in rejectedBadLayout(), which
 * every loop node publishes in `~counters` as `rejected_bad_layout`.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <string>

#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/serialized_layout.h"

namespace ncs {

/// Messages this process refused because their bytes did not have their type's layout.
inline std::atomic<uint64_t>& rejectedBadLayoutCounter() {
  static std::atomic<uint64_t> count{0};
  return count;
}
inline uint64_t rejectedBadLayout() {
  return rejectedBadLayoutCounter().load();
}

/// roscpp's callback helper, with the layout check before deserialization.
template <class Msg>
class BoundedCallbackHelper
    : public ros::SubscriptionCallbackHelperT<const boost::shared_ptr<const Msg>&> {
 public:
  using Base = ros::SubscriptionCallbackHelperT<const boost::shared_ptr<const Msg>&>;
  BoundedCallbackHelper(const typename Base::Callback& callback, std::string topic)
      : Base(callback), topic_(std::move(topic)) {}

  ros::VoidConstPtr deserialize(
      const ros::SubscriptionCallbackHelperDeserializeParams& params) override {
    if (!serializedLayoutFits<Msg>(params.buffer, params.length)) {
      ++rejectedBadLayoutCounter();
      ROS_WARN_THROTTLE(
          1.0,
          "%s: refused a %u-byte message on %s: its length prefixes do not fit its bytes "
          "(%s layout); dropped and counted (rejected_bad_layout)",
          ros::this_node::getName().c_str(), params.length, topic_.c_str(),
          ros::message_traits::DataType<Msg>::value());
      return ros::VoidConstPtr();  // roscpp skips the callback of a null message
    }
    return Base::deserialize(params);
  }

 private:
  std::string topic_;
};

/// A subscription whose bytes are checked before deserialization (every subscriber of the loop).
template <class Msg, class Callback>
ros::Subscriber subscribeBounded(ros::NodeHandle& nh, const std::string& topic, uint32_t queue_size,
                                 Callback callback, ros::CallbackQueue* queue,
                                 const ros::TransportHints& hints) {
  ros::SubscribeOptions o = ros::SubscribeOptions::create<Msg>(
      topic, queue_size, boost::function<void(const boost::shared_ptr<const Msg>&)>(callback),
      ros::VoidPtr(), queue);
  o.helper = boost::make_shared<BoundedCallbackHelper<Msg>>(
      boost::function<void(const boost::shared_ptr<const Msg>&)>(callback), nh.resolveName(topic));
  o.transport_hints = hints;
  return nh.subscribe(o);
}

template <class Msg, class Callback>
ros::Subscriber subscribeLoop(ros::NodeHandle& nh, const std::string& topic,
                              ros::CallbackQueue* queue, Callback callback,
                              uint32_t queue_size = 100) {
  bool no_delay = true;
  std::string key;
  if (nh.searchParam("tcp_nodelay", key)) nh.getParam(key, no_delay);
  return subscribeBounded<Msg>(nh, topic, queue_size, callback, queue,
                               ros::TransportHints().tcpNoDelay(no_delay));
}

}  // namespace ncs
