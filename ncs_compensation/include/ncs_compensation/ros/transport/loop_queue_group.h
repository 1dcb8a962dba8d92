/**
 * @file loop_queue_group.h
 * @brief One real-time thread serves the loop callback queues of every node of a loop in a
 *        process (docs/ros_loop.md "Nodelets").
 *
 * Each loop node keeps a callback queue of its own (loopQueue(): its subscriptions' callbacks),
 * but the nodes of one loop namespace in one process share the thread that runs them. In a node
 * process that is the node alone, as before. In a nodelet manager the loop's five nodes share one
 * thread: a measurement that the plant publishes runs the proxy's, the controller's and the
 * actuator's callbacks one after the other, on one wake-up, instead of waking a thread per node
 * and message. Context switches were most of a composed loop's CPU per sample
 * (docs/benchmarks.md §6).
 *
 * A loop's timed threads (plant step, actuator tick, proxy release) publish inside an
 * InlineScope: what they add to the group's queues is run by the publishing thread itself when
 * the scope ends, not by waking the group's thread. A composed loop then wakes two threads a
 * sample (the plant step at t_k, the actuator tick at t_k + θT) instead of four; at 100 Hz a
 * wake-up of a sleeping thread costs more CPU on this machine's vCPUs than a delivery
 * (docs/benchmarks.md §6, hop_probe).
 *
 * Order: each queue's callbacks run in the order they were added, by one thread at a time (the
 * group's or a scope's); the callbacks of different queues interleave. A callback must not block
 * for long: it holds up the other nodes of its loop.
 */
#pragma once

#include <ros/callback_queue.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ncs {

class LoopQueueGroup;

/// A node's loop callback queue: a ros::CallbackQueue that wakes its group's thread when a
/// callback is added. Made by LoopQueueGroup::makeQueue().
class GroupedCallbackQueue : public ros::CallbackQueue {
 public:
  explicit GroupedCallbackQueue(LoopQueueGroup* group) : group_(group) {}
  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t owner_id = 0) override;

 private:
  LoopQueueGroup* group_;  // outlives the queue: the node holds both, the group longer
};

class LoopQueueGroup {
 public:
  /// Wall seconds the thread sleeps without a callback before it looks at its stop flag again
  /// (the destructor wakes it at once; this only bounds a lost wake-up).
  static constexpr double kIdleWaitS = 0.5;

  /**
   * @brief The group called @p key in this process, made with its thread on first use. It lives
   *        while someone holds it; the last holder's release stops and joins its thread.
   *        LoopNodeBase uses the node's namespace: one group per loop.
   */
  static std::shared_ptr<LoopQueueGroup> of(const std::string& key);

  /// A group of its own (tests); of() is the way nodes get theirs.
  explicit LoopQueueGroup(std::string name);
  ~LoopQueueGroup();
  LoopQueueGroup(const LoopQueueGroup&) = delete;
  LoopQueueGroup& operator=(const LoopQueueGroup&) = delete;

  /**
   * @brief A new queue of this group. Its callbacks wait in it until serve(): a node subscribes
   *        in its constructor and must not get a callback before it is built and started.
   */
  std::shared_ptr<GroupedCallbackQueue> makeQueue();
  /// From now on the thread runs @p queue's callbacks (also those that waited), until leave().
  void serve(const std::shared_ptr<GroupedCallbackQueue>& queue);
  /**
   * @brief After this returns no callback of @p queue runs any more (one that is running is
   *        waited for; the queue is disabled, so what is added later is dropped). Idempotent.
   *        Not from a callback of the group.
   */
  void leave(ros::CallbackQueue* queue);
  /**
   * @brief While it lives, the callbacks that the calling thread adds to @p group's queues do
   *        not wake the group's thread; when it ends, the calling thread runs them, and what they
   *        add in turn, until none is left. Open it outside the node's lock (the callbacks take
   *        their nodes' locks) and around publishing only, never around a sleep. A scope opened
   *        inside another, or with a null group, does nothing.
   */
  class InlineScope {
   public:
    explicit InlineScope(LoopQueueGroup* group);
    ~InlineScope();
    InlineScope(const InlineScope&) = delete;
    InlineScope& operator=(const InlineScope&) = delete;

   private:
    LoopQueueGroup* group_ = nullptr;  // null: a nested or empty scope
  };

  /// Wakes the thread: a member queue has a callback. Cheap when it is awake already; inside an
  /// InlineScope of this group it only marks the callback for the scope's thread.
  void notify();
  /// Queues served and not left.
  size_t members() const;
  const std::string& name() const { return name_; }

 private:
  struct Member {
    std::shared_ptr<GroupedCallbackQueue> queue;
    std::mutex busy;    // held while the thread runs this queue's callbacks
    bool left = false;  // under busy
  };
  void run();
  /// Passes over the members' queues until one finds nothing pending: a pass whose callbacks
  /// added others (a node publishing to another node of the loop) is followed by another.
  void drain();

  std::string name_;
  mutable std::mutex mutex_;  // guards members_, pending_, stop_
  std::condition_variable wake_;
  bool pending_ = false;  // a callback was added since the thread last looked
  bool stop_ = false;
  std::vector<std::shared_ptr<Member>> members_;
  std::thread thread_;  // last: it starts in the constructor and uses the members above
};

}  // namespace ncs
