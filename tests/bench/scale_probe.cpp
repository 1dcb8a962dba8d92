// Benchmark probe of many loops at once (prints, asserts nothing; tests/bench/bench_scale.sh):
// listens to loop.launch's loops /<prefix>0 .. /<prefix>{N-1} and, over a window of ~duration_s
// that starts when every loop has sent a sample k >= 0, reports one "ROW scale" line:
//   started     loops that sent a sample k >= 0 (the window opens when all have, within
//               ~start_timeout_s and with no ~stall_s without a new one; else no window: the
//               other figures are then not measured)
//   loops_ran   loops with at least one sample and one applied value in the window
//   samples     plant/measurement messages of all loops in the window (the loop samples)
//   plant_misses  growth of Measurement.deadline_misses (the plant's own count: no valid value
//               for an instant) over the window, summed over the loops
//   late_ticks  AppliedControl.deadline_miss (the actuator's ticks_late: it woke after t_{k+1})
//   per1e4      (plant_misses + late_ticks) per 10^4 samples
//   lat_p50/p99 sample to applied: AppliedControl.header.stamp − t_{source_k} (ms; θT + r_k·T
//               + the actuation jitter), over the applied values that were not late ticks
//   rcv_p50/p99 with ~receipts: sample to receipt of its control packet by the actuator
//               (PacketReceipt.t_received − t_s, ms: the four channel hops whatever the transport)
//   cpu_us_per_sample  utime+stime of every child of ~launch_pid over the window / samples
//   rss_mb      VmRSS summed over those children at the end of the window; procs: their number
//   thr{...}    cpu_us_per_sample by thread name (name=µs;...), largest first: the loop's named
//               threads (loop queue, plant step, actuator tick, proxy release) and roscpp's,
//               which carry their process's name; threads that started or ended in the window
//               are not in it
// Its own subscriptions (measurement and applied of every loop, ~receipts) are what a rosbag
// recording those topics would cost the loops: in one nodelet manager they make the publishers
// serialize for this process.
#include <ncs_compensation/AppliedControl.h>
#include <ncs_compensation/Measurement.h>
#include <ncs_compensation/PacketReceipt.h>
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "bench_proc.h"
#include "bench_stats.h"

namespace {

struct LoopState {
  std::map<int64_t, ros::Time> sample_stamp;  // k → t_k, pruned
  bool started = false;                       // a sample k >= 0 arrived
  uint64_t misses_now = 0, misses_at_start = 0;
  uint64_t samples = 0, applied = 0, late_ticks = 0;
};

class ScaleProbe {
 public:
  ScaleProbe(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param<std::string>("label", label_, "scale");
    pnh.param("launch_pid", launch_pid_, 0);
    pnh.param("loops", loops_, 1);
    std::string prefix;
    pnh.param<std::string>("prefix", prefix, "loop_");
    bool receipts = false;
    pnh.param("receipts", receipts, receipts);
    if (loops_ < 1 || loops_ > 1000) {
      std::fprintf(stderr, "scale_probe: ~loops must be in 1..1000, got %d\n", loops_);
      loops_ = 0;
      return;
    }
    state_.resize(static_cast<size_t>(loops_));
    const auto hints = ros::TransportHints().tcpNoDelay(true);
    for (int i = 0; i < loops_; ++i) {
      const std::string ns = "/" + prefix + std::to_string(i) + "/";
      subs_.push_back(nh.subscribe<ncs_compensation::Measurement>(
          ns + "plant/measurement", 1000,
          [this, i](const ncs_compensation::Measurement::ConstPtr& m) { onMeasurement(i, m); },
          ros::VoidPtr(), hints));
      subs_.push_back(nh.subscribe<ncs_compensation::AppliedControl>(
          ns + "actuator/applied", 1000,
          [this, i](const ncs_compensation::AppliedControl::ConstPtr& a) { onApplied(i, a); },
          ros::VoidPtr(), hints));
      if (receipts) {
        subs_.push_back(nh.subscribe<ncs_compensation::PacketReceipt>(
            ns + "actuator/receipts", 1000,
            [this, i](const ncs_compensation::PacketReceipt::ConstPtr& r) { onReceipt(i, r); },
            ros::VoidPtr(), hints));
      }
    }
  }

  bool valid() const { return loops_ > 0; }

  /// Opens the window once every loop has started; true once it is open.
  bool tryOpen() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (open_) return true;
    for (const LoopState& s : state_) {
      if (!s.started) return false;
    }
    for (LoopState& s : state_) s.misses_at_start = s.misses_now;
    cpu_start_ = ncs_bench::readChildren(launch_pid_);
    start_ = ros::WallTime::now();
    open_ = true;
    std::printf("scale_probe: window open\n");
    std::fflush(stdout);
    return true;
  }

  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    end_ = ros::WallTime::now();
    cpu_end_ = ncs_bench::readChildren(launch_pid_);
    closed_ = true;
  }

  int startedLoops() {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const LoopState& s : state_) n += s.started;
    return n;
  }

  void report() {
    std::lock_guard<std::mutex> lock(mutex_);
    uint64_t samples = 0, misses = 0, late = 0;
    int ran = 0, started = 0;
    for (const LoopState& s : state_) {
      started += s.started;
      samples += s.samples;
      misses += s.misses_now - s.misses_at_start;
      late += s.late_ticks;
      ran += s.samples > 0 && s.applied > 0;
    }
    double cpu_s = 0.0, rss_kb = 0.0;
    std::map<std::string, double> by_thread;
    for (const auto& p : cpu_end_) {
      rss_kb += p.second.rss_kb;
      const auto it = cpu_start_.find(p.first);
      if (it == cpu_start_.end()) continue;
      cpu_s += p.second.cpu_s - it->second.cpu_s;
      for (const auto& t : p.second.threads) {
        const auto was = it->second.threads.find(t.first);
        if (was != it->second.threads.end())
          by_thread[t.second.first] += t.second.second - was->second.second;
      }
    }
    const double n = static_cast<double>(samples);
    std::vector<std::pair<double, std::string>> ranked;
    for (const auto& t : by_thread) ranked.emplace_back(t.second, t.first);
    std::sort(ranked.rbegin(), ranked.rend());
    std::string thr;
    for (const auto& t : ranked) {
      char item[96];
      std::snprintf(item, sizeof item, "%s%s=%.1f", thr.empty() ? "" : ";", t.second.c_str(),
                    n > 0 ? 1e6 * t.first / n : 0.0);
      thr += item;
    }
    const std::string lat = ncs_bench::summaryMs(latency_s_);
    const std::string rcv = ncs_bench::summaryMs(receipt_s_);
    std::printf(
        "ROW scale %s loops=%d started=%d loops_ran=%d window_s=%.2f samples=%lu plant_misses=%lu "
        "late_ticks=%lu per1e4=%.2f cpu_us_per_sample=%.1f rss_mb=%.0f procs=%zu lat{%s} "
        "rcv{%s} thr{%s}\n",
        label_.c_str(), loops_, started, ran, open_ ? (end_ - start_).toSec() : 0.0,
        static_cast<unsigned long>(samples), static_cast<unsigned long>(misses),
        static_cast<unsigned long>(late), n > 0 ? 1e4 * static_cast<double>(misses + late) / n : 0,
        n > 0 ? 1e6 * cpu_s / n : 0.0, rss_kb / 1024.0, cpu_end_.size(), lat.c_str(), rcv.c_str(),
        thr.c_str());
    std::fflush(stdout);
  }

 private:
  bool counting() const { return open_ && !closed_; }

  void onMeasurement(int i, const ncs_compensation::Measurement::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    LoopState& s = state_[static_cast<size_t>(i)];
    s.sample_stamp[m->k] = m->sample_stamp;
    // The actuator applies within a few samples of t_k; older stamps are not needed.
    while (s.sample_stamp.size() > 256) s.sample_stamp.erase(s.sample_stamp.begin());
    s.misses_now = m->deadline_misses;
    if (m->k >= 0) s.started = true;
    if (counting()) ++s.samples;
  }
  void onApplied(int i, const ncs_compensation::AppliedControl::ConstPtr& a) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!counting()) return;
    LoopState& s = state_[static_cast<size_t>(i)];
    ++s.applied;
    if (a->deadline_miss) {
      ++s.late_ticks;
      return;
    }
    const auto it = s.sample_stamp.find(a->source_k);
    if (a->age >= 0 && it != s.sample_stamp.end())
      latency_s_.push_back((a->header.stamp - it->second).toSec());
  }
  void onReceipt(int i, const ncs_compensation::PacketReceipt::ConstPtr& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!counting() || r->stream != "control") return;
    const LoopState& s = state_[static_cast<size_t>(i)];
    const auto it = s.sample_stamp.find(r->source_k);
    if (it != s.sample_stamp.end()) receipt_s_.push_back((r->t_received - it->second).toSec());
  }

  std::string label_;
  int launch_pid_ = 0, loops_ = 0;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::vector<LoopState> state_;
  std::vector<double> latency_s_, receipt_s_;
  bool open_ = false, closed_ = false;
  ros::WallTime start_, end_;
  std::map<int, ncs_bench::ProcInfo> cpu_start_, cpu_end_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "scale_probe", ros::init_options::AnonymousName);
  std::printf("scale_probe: ready\n");
  std::fflush(stdout);
  ros::NodeHandle nh, pnh("~");
  double duration_s = 5.0, start_timeout_s = 60.0;
  pnh.param("duration_s", duration_s, duration_s);
  pnh.param("start_timeout_s", start_timeout_s, start_timeout_s);
  ScaleProbe probe(nh, pnh);
  if (!probe.valid()) return 2;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  double stall_s = 20.0;
  pnh.param("stall_s", stall_s, stall_s);
  // Beyond the machine's capacity the loops that run (SCHED_FIFO) starve roslaunch, which then
  // starts no further loop: give up when none started for ~stall_s, not only at the timeout.
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(start_timeout_s);
  int started = 0;
  ros::WallTime progress = ros::WallTime::now();
  while (ros::ok() && !probe.tryOpen() && ros::WallTime::now() < give_up &&
         (started == 0 || ros::WallTime::now() - progress < ros::WallDuration(stall_s))) {
    const int now_started = probe.startedLoops();
    if (now_started != started) {
      started = now_started;
      progress = ros::WallTime::now();
    }
    ros::WallDuration(0.01).sleep();
  }
  int rc = 0;
  if (probe.tryOpen()) {
    ros::WallDuration(duration_s).sleep();
    probe.close();
  } else {
    std::printf("scale_probe: only %d loops started (timeout %.0f s, or none more for %.0f s)\n",
                probe.startedLoops(), start_timeout_s, stall_s);
    probe.close();
    rc = 1;
  }
  spinner.stop();
  probe.report();
  return rc;
}
