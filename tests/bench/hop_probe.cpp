// Benchmark (prints figures, asserts nothing; tests/bench/bench_scale.sh, docs/benchmarks.md §6):
// what roscpp's intra-process messaging costs by itself on this machine, the floor under a
// composed loop's CPU per sample. One process, no loop code: a thread named "plant step" at the
// loop threads' real-time priority wakes at absolute instants at RATE_HZ and publishes a
// Measurement by pointer on hop_probe/t0; HOPS − 1 relays, each a subscription made as the loop
// makes them (subscribeLoop, on a queue of one LoopQueueGroup: the composed loop's "loop queue"
// thread) republish the same pointer on the next topic; the last subscription counts it.
//
//   bench_hop_probe LABEL RATE_HZ DURATION_S HOPS
// prints "ROW hop LABEL hops=… samples=… delivered=… cpu_us_per_sample=… rt=0|1": the process's
// CPU (utime + stime, every thread) over the window / samples published. Two runs with different
// HOPS give the cost of one hop (the difference over the hops) and of the rest (two thread
// wake-ups: the timer's and the queue thread's). A composed loop has 6 such deliveries a sample
// (measurement to the proxy and to the actuator, proxy to controller, control to its proxy, proxy
// to actuator, applied to the plant) and four wake-ups (plant step, actuator tick, and the queue
// thread after each).
#include <ncs_compensation/Measurement.h>
#include <ros/ros.h>
#include <sys/resource.h>
#include <time.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ncs_compensation/ros/runtime/node_runner.h"
#include "ncs_compensation/ros/transport/loop_queue_group.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

namespace {

using ncs_compensation::Measurement;

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

bool parse(const char* text, double low, double high, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return *text != '\0' && *end == '\0' && *out >= low && *out <= high;
}

}  // namespace

int main(int argc, char** argv) {
  double rate_hz = 0, duration_s = 0, hops_d = 0;
  if (argc != 5 || !parse(argv[2], 1, 10000, &rate_hz) || !parse(argv[3], 0.01, 600, &duration_s) ||
      !parse(argv[4], 1, 50, &hops_d)) {
    std::fprintf(stderr,
                 "usage: bench_hop_probe LABEL RATE_HZ DURATION_S HOPS (RATE_HZ in [1, 10000], "
                 "DURATION_S in [0.01, 600], HOPS an integer in 1..50)\n");
    return 2;
  }
  const int hops = static_cast<int>(hops_d);
  if (hops != hops_d) {
    std::fprintf(stderr, "bench_hop_probe: HOPS must be an integer in 1..50, got %s\n", argv[4]);
    return 2;
  }
  std::printf("hop_probe: ready\n");
  std::fflush(stdout);
  ros::init(argc, argv, "hop_probe", ros::init_options::AnonymousName);
  ros::NodeHandle nh("hop_probe");
  auto group = std::make_shared<ncs::LoopQueueGroup>("hop_probe");
  auto queue = group->makeQueue();
  std::vector<ros::Publisher> pubs;
  for (int i = 0; i < hops; ++i)
    pubs.push_back(nh.advertise<Measurement>("t" + std::to_string(i), 100));
  std::atomic<uint64_t> delivered{0};
  std::vector<ros::Subscriber> subs;
  for (int i = 0; i < hops; ++i) {
    subs.push_back(
        ncs::subscribeLoop<Measurement>(nh, "t" + std::to_string(i), queue.get(),
                                        [&, i](const boost::shared_ptr<const Measurement>& m) {
                                          if (i + 1 < hops) {
                                            pubs[static_cast<size_t>(i + 1)].publish(m);
                                          } else {
                                            ++delivered;
                                          }
                                        }));
  }
  group->serve(queue);
  ros::AsyncSpinner spinner(1);  // the global queue (master connection), as a manager has
  spinner.start();
  // Intra-process links are made when the master tells the subscriptions of the publishers.
  for (int i = 0; i < 500 && pubs.back().getNumSubscribers() == 0; ++i)
    ros::WallDuration(0.01).sleep();
  for (const ros::Publisher& p : pubs) {
    if (p.getNumSubscribers() == 0) {
      std::fprintf(stderr, "bench_hop_probe: %s has no subscriber after 5 s\n",
                   p.getTopic().c_str());
      return 1;
    }
  }
  bool rt = false;
  uint64_t samples = 0;
  double cpu = 0;
  std::thread timer([&] {
    rt = ncs::promoteToRealtime("plant step");
    const long period_ns = static_cast<long>(1e9 / rate_hz);
    const uint64_t n = static_cast<uint64_t>(duration_s * rate_hz);
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    auto m = boost::make_shared<Measurement>();
    m->x = {0.1, 0.2};
    const double cpu_start = cpuSeconds();
    for (uint64_t k = 0; k < n; ++k) {
      t.tv_nsec += period_ns;
      while (t.tv_nsec >= 1000000000L) {
        t.tv_nsec -= 1000000000L;
        ++t.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr);
      auto next = boost::make_shared<Measurement>(*m);  // a fresh message a sample, as the plant
      next->k = static_cast<int64_t>(k);
      pubs[0].publish(boost::shared_ptr<const Measurement>(next));
      ++samples;
    }
    ros::WallDuration(0.05).sleep();  // the last sample's hops
    cpu = cpuSeconds() - cpu_start;
  });
  timer.join();
  group->leave(queue.get());
  std::printf("ROW hop %s hops=%d samples=%lu delivered=%lu cpu_us_per_sample=%.1f rt=%d\n",
              argv[1], hops, static_cast<unsigned long>(samples),
              static_cast<unsigned long>(delivered.load()),
              samples ? 1e6 * cpu / static_cast<double>(samples) : 0.0, rt ? 1 : 0);
  return 0;
}
