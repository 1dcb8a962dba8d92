// LoopQueueGroup without a roscore: one thread runs every served queue's callbacks, each queue in
// its order, a callback that queues another node's runs without a second wake-up, nothing runs
// before serve() or after leave(), a group lives while a node holds it, what a thread adds inside
// an InlineScope runs on that thread when the scope ends, and the loop's threads carry their
// names (promoteToRealtime).
#include <gtest/gtest.h>

#include <ros/callback_queue_interface.h>

#include <boost/make_shared.hpp>

#include <pthread.h>
#include <cstdlib>
#include <string>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_queue_group.h"

namespace ncs {
namespace {

class FunctionCallback : public ros::CallbackInterface {
 public:
  explicit FunctionCallback(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

 private:
  std::function<void()> f_;
};

void add(const std::shared_ptr<GroupedCallbackQueue>& q, std::function<void()> f) {
  q->addCallback(boost::make_shared<FunctionCallback>(std::move(f)));
}

bool waitFor(const std::function<bool()>& done, double timeout_s = 5.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(LoopQueueGroup, OneThreadRunsEveryQueueInItsOrderAndChainsWithoutWaiting) {
  LoopQueueGroup group("test");
  auto a = group.makeQueue(), b = group.makeQueue();
  group.serve(a);
  group.serve(b);
  EXPECT_EQ(group.members(), 2u);
  std::mutex m;
  std::vector<int> order;
  std::vector<std::thread::id> threads;
  auto record = [&](int v) {
    std::lock_guard<std::mutex> lock(m);
    order.push_back(v);
    threads.push_back(std::this_thread::get_id());
  };
  // a's callback queues one on b, as a proxy's publish queues the controller's callback.
  std::atomic<int> done{0};
  for (int i = 0; i < 100; ++i) {
    add(a, [&, i] {
      record(i);
      add(b, [&, i] {
        record(1000 + i);
        ++done;
      });
    });
  }
  ASSERT_TRUE(waitFor([&] { return done == 100; }));
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(order.size(), 200u);
  int last_a = -1, last_b = 999;
  for (size_t i = 0; i < order.size(); ++i) {
    EXPECT_EQ(threads[i], threads[0]) << "callback " << i << " ran on another thread";
    if (order[i] < 1000) {
      EXPECT_EQ(order[i], last_a + 1) << "queue a out of order";
      last_a = order[i];
    } else {
      EXPECT_EQ(order[i], last_b + 1) << "queue b out of order";
      last_b = order[i];
    }
  }
  EXPECT_NE(threads[0], std::this_thread::get_id());
}

TEST(LoopQueueGroup, NothingRunsBeforeServeOrAfterLeave) {
  LoopQueueGroup group("test");
  auto q = group.makeQueue();
  std::atomic<int> ran{0};
  add(q, [&] { ++ran; });  // a node's subscription before it started
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(ran, 0) << "ran before serve()";
  group.serve(q);
  ASSERT_TRUE(waitFor([&] { return ran == 1; })) << "what waited in the queue did not run";
  // leave() waits for a callback that is running.
  std::atomic<bool> inside{false}, finished{false};
  add(q, [&] {
    inside = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    finished = true;
  });
  ASSERT_TRUE(waitFor([&] { return inside.load(); }));
  group.leave(q.get());
  EXPECT_TRUE(finished) << "leave() returned while the callback ran";
  EXPECT_EQ(group.members(), 0u);
  add(q, [&] { ++ran; });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(ran, 1) << "a callback ran after leave()";
  group.leave(q.get());  // idempotent
}

TEST(LoopQueueGroup, OneGroupPerKeyWhileSomeoneHoldsIt) {
  std::shared_ptr<LoopQueueGroup> a = LoopQueueGroup::of("/loop_0"),
                                  b = LoopQueueGroup::of("/loop_0"),
                                  c = LoopQueueGroup::of("/loop_1");
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  std::weak_ptr<LoopQueueGroup> weak = a;
  a.reset();
  b.reset();
  EXPECT_TRUE(weak.expired()) << "the group outlived its last holder";
  EXPECT_NE(LoopQueueGroup::of("/loop_0"), nullptr);
}

TEST(LoopQueueGroup, InlineScopeRunsWhatItsThreadAddsOnItAtItsEndChainsIncluded) {
  LoopQueueGroup group("inline"), other("other");
  auto a = group.makeQueue(), b = group.makeQueue(), c = other.makeQueue();
  group.serve(a);
  group.serve(b);
  other.serve(c);
  std::mutex m;
  std::vector<std::pair<int, std::thread::id>> ran;
  auto record = [&](int v) {
    std::lock_guard<std::mutex> lock(m);
    ran.emplace_back(v, std::this_thread::get_id());
  };
  std::atomic<bool> other_ran{false}, idle{false};
  add(a, [&] { idle = true; });  // the wake-ups of serve() are over once this has run
  ASSERT_TRUE(waitFor([&] { return idle.load(); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  {
    LoopQueueGroup::InlineScope scope(&group);
    LoopQueueGroup::InlineScope nested(&group);  // does nothing: the outer one drains
    for (int i = 0; i < 10; ++i) {
      // As the plant's sample: the proxy's callback (a) publishes to the controller (b).
      add(a, [&, i] {
        record(i);
        add(b, [&, i] { record(100 + i); });
      });
    }
    add(c, [&] { other_ran = true; });  // another loop's queue: its own thread, at once
    ASSERT_TRUE(waitFor([&] { return other_ran.load(); })) << "another group was not woken";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::lock_guard<std::mutex> lock(m);
    EXPECT_TRUE(ran.empty()) << "the group's thread ran what the scope's thread added";
  }
  std::lock_guard<std::mutex> lock(m);
  ASSERT_EQ(ran.size(), 20u) << "the scope's end did not run every callback and their chains";
  int last_a = -1, last_b = 99;
  for (const auto& r : ran) {
    EXPECT_EQ(r.second, std::this_thread::get_id()) << "callback " << r.first << " elsewhere";
    int& last = r.first < 100 ? last_a : last_b;
    EXPECT_EQ(r.first, last + 1) << "out of order";
    last = r.first;
  }
  group.leave(a.get());
  group.leave(b.get());
  other.leave(c.get());
}

TEST(LoopQueueGroup, OutsideAScopeTheGroupsThreadRunsItAgainAndANullScopeDoesNothing) {
  LoopQueueGroup group("after");
  auto q = group.makeQueue();
  group.serve(q);
  { LoopQueueGroup::InlineScope scope(&group); }  // nothing added: nothing to run
  std::atomic<bool> ran{false};
  std::thread::id where;
  {
    LoopQueueGroup::InlineScope none(nullptr);
    add(q, [&] {
      where = std::this_thread::get_id();
      ran = true;
    });
    ASSERT_TRUE(waitFor([&] { return ran.load(); })) << "a null scope held the callback back";
  }
  EXPECT_NE(where, std::this_thread::get_id());
  group.leave(q.get());
}

std::string threadName() {
  char name[16] = {};
  pthread_getname_np(pthread_self(), name, sizeof name);
  return name;
}

TEST(LoopQueueGroup, ItsThreadIsNamedLoopQueue) {
  LoopQueueGroup group("named");
  auto q = group.makeQueue();
  group.serve(q);
  std::mutex m;
  std::string seen;
  add(q, [&] {
    std::lock_guard<std::mutex> lock(m);
    seen = threadName();
  });
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(m);
    return !seen.empty();
  }));
  EXPECT_EQ(seen, "loop queue");
  group.leave(q.get());
}

TEST(PromoteToRealtime, NamesTheThreadWithTheFirstFifteenCharactersEvenWithoutPriority) {
  setenv("NCS_REALTIME_PRIORITY", "0", 1);  // no priority: the name is given all the same
  std::string name;
  bool promoted = true;
  std::thread t([&] {
    promoted = promoteToRealtime("sensor sampling of loop 7");
    name = threadName();
  });
  t.join();
  unsetenv("NCS_REALTIME_PRIORITY");
  EXPECT_FALSE(promoted);
  EXPECT_EQ(name, "sensor sampling");
}

}  // namespace
}  // namespace ncs
