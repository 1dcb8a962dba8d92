// Machine baseline for the loop benchmark (prints figures, asserts nothing; docs/benchmarks.md):
// how late does a bare thread wake up from an absolute sleep on this machine, with no ROS, no
// network and no work? It runs at the loop threads' real-time priority (NCS_REALTIME_PRIORITY,
// default 50) so only the kernel, higher-priority threads or the hypervisor can delay it. The
// vCPU steal time (/proc/stat) over the same interval says how much CPU the hypervisor took.
//
//   bench_timer_probe LABEL RATE_HZ DURATION_S [THRESHOLD_S]
// prints "ROW timer LABEL n=… p50=… p99=… max=… over1ms=… over5ms=… steal_ms=… rt=0|1"; with
// THRESHOLD_S (e.g. θT, the loop's actuation phase) also "over_thr=…": wake-ups later than it.
#include <pthread.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_stats.h"

namespace {

double seconds(const timespec& t) {
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Sum of the steal column of every "cpuN" line, in milliseconds (USER_HZ ticks).
double stealMs() {
  std::ifstream stat("/proc/stat");
  std::string line;
  double ticks = 0.0;
  while (std::getline(stat, line)) {
    if (line.compare(0, 3, "cpu") != 0 || line.size() < 4 || line[3] == ' ') continue;
    std::istringstream fields(line.substr(line.find(' ')));
    double value = 0.0;
    for (int i = 0; i < 8 && fields >> value; ++i) {
      if (i == 7) ticks += value;  // user nice system idle iowait irq softirq steal
    }
  }
  return 1e3 * ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

bool promote() {
  const char* env = std::getenv("NCS_REALTIME_PRIORITY");
  const int priority = env != nullptr ? std::atoi(env) : 50;
  if (priority <= 0) return false;
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: bench_timer_probe LABEL RATE_HZ DURATION_S [THRESHOLD_S]\n");
    return 2;
  }
  const std::string label = argv[1];
  const double rate_hz = std::atof(argv[2]);
  const double duration_s = std::atof(argv[3]);
  const double threshold_s = argc == 5 ? std::atof(argv[4]) : -1.0;
  if (argc == 5 && !(threshold_s > 0.0 && threshold_s <= 10.0)) {
    std::fprintf(stderr, "bench_timer_probe: THRESHOLD_S must be in (0, 10], got %s\n", argv[4]);
    return 2;
  }
  if (!(rate_hz > 0.0 && rate_hz <= 1e5) || !(duration_s > 0.0 && duration_s <= 3600.0)) {
    std::fprintf(
        stderr,
        "bench_timer_probe: RATE_HZ must be in (0, 1e5] and DURATION_S in (0, 3600], got %s %s\n",
        argv[2], argv[3]);
    return 2;
  }
  const bool realtime = promote();
  const long period_ns = static_cast<long>(1e9 / rate_hz);
  const size_t count = static_cast<size_t>(duration_s * rate_hz);
  std::vector<double> late_s;
  late_s.reserve(count);
  const double steal_start = stealMs();
  timespec target{};
  clock_gettime(CLOCK_MONOTONIC, &target);
  size_t over_1ms = 0, over_5ms = 0, over_thr = 0;
  for (size_t i = 0; i < count; ++i) {
    target.tv_nsec += period_ns;
    while (target.tv_nsec >= 1000000000L) {
      target.tv_nsec -= 1000000000L;
      ++target.tv_sec;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &target, nullptr) != 0) {
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double late = seconds(now) - seconds(target);
    late_s.push_back(late);
    over_1ms += late > 1e-3;
    over_5ms += late > 5e-3;
    over_thr += threshold_s > 0.0 && late > threshold_s;
  }
  std::printf("ROW timer %s %s over1ms=%zu over5ms=%zu steal_ms=%.0f rt=%d", label.c_str(),
              ncs_bench::summaryMs(late_s).c_str(), over_1ms, over_5ms, stealMs() - steal_start,
              realtime ? 1 : 0);
  if (threshold_s > 0.0) std::printf(" over_thr=%zu", over_thr);
  std::printf("\n");
  return 0;
}
