/**
 * @file loop_subscribe.h
 * @brief The one way the loop subscribes: tcpNoDelay (Nagle adds ~40 ms otherwise) and a callback
 *        queue of the caller's, served by its own spinner (DESIGN.md §4).
 *
 * Only for the benchmark (tests/bench/bench_loop.sh): a `tcp_nodelay: false` parameter found by
 * searching upwards from @p nh's namespace (loop.launch arg `tcp_nodelay`) subscribes without
 * tcpNoDelay, to measure what Nagle costs. Default and every other use: tcpNoDelay on.
 */
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <string>
#include <thread>

#include "ncs_compensation/ros/node_runner.h"

namespace ncs {

template <class Msg, class Callback>
ros::Subscriber subscribeLoop(ros::NodeHandle& nh, const std::string& topic,
                              ros::CallbackQueue* queue, Callback callback,
                              uint32_t queue_size = 100) {
  ros::SubscribeOptions o = ros::SubscribeOptions::create<Msg>(
      topic, queue_size, boost::function<void(const boost::shared_ptr<const Msg>&)>(callback),
      ros::VoidPtr(), queue);
  bool no_delay = true;
  std::string key;
  if (nh.searchParam("tcp_nodelay", key)) nh.getParam(key, no_delay);
  o.transport_hints = ros::TransportHints().tcpNoDelay(no_delay);
  return nh.subscribe(o);
}

/// Serves a loop callback queue on a thread of its own (real-time priority when permitted) until
/// the node is asked to stop.
class LoopQueueThread {
 public:
  explicit LoopQueueThread(ros::CallbackQueue* queue)
      : thread_([queue] {
          promoteToRealtime("loop queue");
          while (!stopRequested()) queue->callAvailable(ros::WallDuration(0.005));
        }) {}
  ~LoopQueueThread() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::thread thread_;
};

}  // namespace ncs
