// Benchmark probe (prints, asserts nothing): listens to one running loop (loop.launch in namespace
// ~variant) and reports, for the samples k = 0..steps:
//   latency  receipt of the control packet on actuator/control − its sample_stamp (t_s): the
//            sensor → proxy → controller → proxy → actuator path (4 TCPROS hops);
//   jitter   AppliedControl.header.stamp − (t_k + θT): actual vs ideal actuation instant;
//   misses   AppliedControl.deadline_miss and the plant's count (Measurement.deadline_misses, the
//            loop's deadline misses: per 10^4 steps);
//   proxy    |t_out − (t_in + intended_delay_s)| of every released packet (ProxyEvent);
//   cpu      utime+stime (/proc/<pid>/stat) of each child of ~launch_pid over the window, in %.
// Subscribes like the loop (tcpNoDelay unless ~tcp_nodelay is false), so its receipt
// is what the actuator sees. Prints one "ROW" line per figure and exits after the last sample.
#include <ncs_compensation/AppliedControl.h>
#include <ncs_compensation/ControlPacket.h>
#include <ncs_compensation/Measurement.h>
#include <ncs_compensation/ProxyEvent.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench_proc.h"
#include "bench_stats.h"

namespace {

struct ProcTimes {
  std::map<std::string, double> cpu_s;  // node name → utime+stime in seconds
};

// Direct children of the roslaunch process are the nodes; their name is the __name:= argument.
ProcTimes readChildren(int launch_pid) {
  ProcTimes t;
  for (const auto& p : ncs_bench::readChildren(launch_pid)) {
    if (!p.second.name.empty()) t.cpu_s[p.second.name] = p.second.cpu_s;
  }
  return t;
}

class Probe {
 public:
  Probe(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param<std::string>("label", label_, "loop");
    pnh.param("launch_pid", launch_pid_, 0);
    std::string variant;
    pnh.param<std::string>("variant", variant, "bench");
    // From the caller, not from /scenario: the launch may not have loaded this run's values yet.
    pnh.param("sampling_period_s", period_s_, period_s_);
    pnh.param("actuator_phase", phase_, phase_);
    pnh.param("steps", steps_, steps_);
    bool no_delay = true;
    pnh.param("tcp_nodelay", no_delay, no_delay);
    const auto hints = ros::TransportHints().tcpNoDelay(no_delay);
    const std::string ns = "/" + variant + "/";
    subs_.push_back(
        nh.subscribe(ns + "plant/measurement", 1000, &Probe::onMeasurement, this, hints));
    subs_.push_back(nh.subscribe(ns + "actuator/control", 1000, &Probe::onControl, this, hints));
    subs_.push_back(nh.subscribe(ns + "actuator/applied", 1000, &Probe::onApplied, this, hints));
    subs_.push_back(nh.subscribe(ns + "proxy_control/events", 1000, &Probe::onEvent, this, hints));
    subs_.push_back(
        nh.subscribe(ns + "proxy_measurement/events", 1000, &Probe::onEvent, this, hints));
  }

  bool done() const { return done_; }
  bool started() const { return started_; }

  void report() {
    const double window = (end_wall_ - start_wall_).toSec();
    std::printf("ROW latency %s %s\n", label_.c_str(), ncs_bench::summaryMs(latency_s_).c_str());
    std::printf("ROW jitter %s %s\n", label_.c_str(), ncs_bench::summaryMs(jitter_s_).c_str());
    std::printf("ROW proxy %s %s\n", label_.c_str(), ncs_bench::summaryMs(proxy_err_s_).c_str());
    const double steps = static_cast<double>(applied_count_);
    std::printf(
        "ROW misses %s actuator=%ld plant=%lu steps=%.0f per1e4=%.2f\n", label_.c_str(),
        actuator_misses_, static_cast<unsigned long>(plant_misses_ - plant_misses_start_), steps,
        steps > 0 ? 1e4 * static_cast<double>(plant_misses_ - plant_misses_start_) / steps : 0.0);
    std::string cpu;
    for (const auto& kv : cpu_end_.cpu_s) {
      const auto it = cpu_start_.cpu_s.find(kv.first);
      if (it == cpu_start_.cpu_s.end() || window <= 0) continue;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s%s=%.1f%%", cpu.empty() ? "" : " ", kv.first.c_str(),
                    100.0 * (kv.second - it->second) / window);
      cpu += buf;
    }
    std::printf("ROW cpu %s %s\n", label_.c_str(), cpu.empty() ? "n/a" : cpu.c_str());
    std::fflush(stdout);
  }

 private:
  void onMeasurement(const ncs_compensation::Measurement::ConstPtr& m) {
    if (m->k < 0) {
      plant_misses_start_ = m->deadline_misses;
      return;
    }
    if (!started_) {
      started_ = true;
      start_wall_ = ros::WallTime::now();
      cpu_start_ = readChildren(launch_pid_);
    }
    sample_stamp_[m->k] = m->sample_stamp;
    plant_misses_ = m->deadline_misses;
    if (m->k >= steps_ && !done_) {
      end_wall_ = ros::WallTime::now();
      cpu_end_ = readChildren(launch_pid_);
      done_ = true;
    }
  }
  void onControl(const ncs_compensation::ControlPacket::ConstPtr& p) {
    if (p->source_k < 0) return;
    latency_s_.push_back((ros::Time::now() - p->sample_stamp).toSec());
  }
  void onApplied(const ncs_compensation::AppliedControl::ConstPtr& a) {
    if (a->k < 0) return;
    const auto it = sample_stamp_.find(a->k);
    if (it != sample_stamp_.end()) {
      jitter_s_.push_back((a->header.stamp - it->second).toSec() - phase_ * period_s_);
    }
    ++applied_count_;
    if (a->deadline_miss) ++actuator_misses_;
  }
  void onEvent(const ncs_compensation::ProxyEvent::ConstPtr& e) {
    if (e->source_k < 0 || e->t_out.isZero() || !std::isfinite(e->intended_delay_s)) return;
    proxy_err_s_.push_back(std::fabs((e->t_out - e->t_in).toSec() - e->intended_delay_s));
  }

  std::string label_;
  int launch_pid_ = 0;
  double period_s_ = 0.02, phase_ = 0.5;
  int steps_ = 0;
  std::vector<ros::Subscriber> subs_;
  std::map<int64_t, ros::Time> sample_stamp_;
  std::vector<double> latency_s_, jitter_s_, proxy_err_s_;
  long applied_count_ = 0, actuator_misses_ = 0;
  uint64_t plant_misses_ = 0, plant_misses_start_ = 0;
  bool started_ = false, done_ = false;
  ros::WallTime start_wall_, end_wall_;
  ProcTimes cpu_start_, cpu_end_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "loop_probe");
  std::printf("loop_probe: ready\n");
  std::fflush(stdout);
  ros::NodeHandle nh, pnh("~");
  double timeout_s = 120.0;
  pnh.param("timeout_s", timeout_s, timeout_s);
  Probe probe(nh, pnh);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && !probe.done() && ros::WallTime::now() < deadline)
    ros::WallDuration(0.01).sleep();
  // Let the last packets of the window arrive (the actuator ticks after the last sample).
  ros::WallDuration(0.3).sleep();
  spinner.stop();
  if (!probe.done())
    std::printf("loop_probe: timed out after %.0f s (started: %d)\n", timeout_s, probe.started());
  probe.report();
  return probe.done() ? 0 : 1;
}
