#include "ncs_compensation/ros/transport/loop_queue_group.h"

#include <chrono>
#include <map>

#include "ncs_compensation/ros/runtime/node_runner.h"

namespace ncs {

void GroupedCallbackQueue::addCallback(const ros::CallbackInterfacePtr& callback,
                                       uint64_t owner_id) {
  ros::CallbackQueue::addCallback(callback, owner_id);
  group_->notify();
}

std::shared_ptr<LoopQueueGroup> LoopQueueGroup::of(const std::string& key) {
  // Weak: a group ends with its last node (a nodelet unloaded, its loop's thread gone with it).
  static std::mutex registry_mutex;
  static std::map<std::string, std::weak_ptr<LoopQueueGroup>> registry;
  std::lock_guard<std::mutex> lock(registry_mutex);
  std::shared_ptr<LoopQueueGroup> group = registry[key].lock();
  if (!group) {
    group = std::make_shared<LoopQueueGroup>(key);
    registry[key] = group;
  }
  return group;
}

LoopQueueGroup::LoopQueueGroup(std::string name)
    : name_(std::move(name)), thread_([this] { run(); }) {}

LoopQueueGroup::~LoopQueueGroup() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<GroupedCallbackQueue> LoopQueueGroup::makeQueue() {
  return std::make_shared<GroupedCallbackQueue>(this);
}

void LoopQueueGroup::serve(const std::shared_ptr<GroupedCallbackQueue>& queue) {
  auto member = std::make_shared<Member>();
  member->queue = queue;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& m : members_)
      if (m->queue == queue) return;
    members_.push_back(member);
  }
  notify();  // what waited in it
}

void LoopQueueGroup::leave(ros::CallbackQueue* queue) {
  std::shared_ptr<Member> member;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = members_.begin(); it != members_.end(); ++it) {
      if ((*it)->queue.get() == queue) {
        member = *it;
        members_.erase(it);
        break;
      }
    }
  }
  if (!member) return;
  // The thread may hold a copy of the member list that still has it: under busy, "left" is what
  // it sees, and taking busy waits out a pass over this queue that is running now.
  std::lock_guard<std::mutex> busy(member->busy);
  member->left = true;
  member->queue->disable();
}

namespace {
// The group whose InlineScope the calling thread is in (null: none).
thread_local LoopQueueGroup* t_inline_group = nullptr;
}  // namespace

LoopQueueGroup::InlineScope::InlineScope(LoopQueueGroup* group) {
  if (!group || t_inline_group) return;
  group_ = group;
  t_inline_group = group;
}

LoopQueueGroup::InlineScope::~InlineScope() {
  if (!group_) return;
  // Still inside the scope while draining: what the callbacks publish to the loop is run by this
  // loop as well, without a wake-up.
  group_->drain();
  t_inline_group = nullptr;
}

void LoopQueueGroup::notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) return;  // the thread (or a scope) will look again before it sleeps (or ends)
    pending_ = true;
  }
  if (t_inline_group == this) return;  // the scope's thread runs it when the scope ends
  wake_.notify_one();
}

void LoopQueueGroup::drain() {
  std::vector<std::shared_ptr<Member>> members;
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!pending_) return;
      // Cleared before the pass: a callback added during it sets it again, and the next pass
      // runs it.
      pending_ = false;
      members = members_;
    }
    for (const auto& m : members) {
      std::lock_guard<std::mutex> busy(m->busy);
      if (!m->left) m->queue->callAvailable(ros::WallDuration(0));
    }
  }
}

size_t LoopQueueGroup::members() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return members_.size();
}

void LoopQueueGroup::run() {
  promoteToRealtime("loop queue");
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::duration<double>(kIdleWaitS),
                   [this] { return pending_ || stop_; });
    if (stop_) break;
    lock.unlock();
    drain();
    lock.lock();
  }
}

}  // namespace ncs
