// Benchmark baseline (prints, asserts nothing): a bare roscpp publisher → subscriber pair, two
// processes, the loop's ControlPacket with ~u_size values, at ~rate_hz. The publisher stamps
// header.stamp just before publish(); the subscriber reports receipt − stamp (one TCPROS hop).
//   bare_pair _mode:=pub _rate_hz:=1000 [_u_size:=4] [_tcp_nodelay:=true]
//   bare_pair _mode:=sub _count:=5000 _label:=tcpros_1kHz [_tcp_nodelay:=true]
#include <ncs_compensation/ControlPacket.h>
#include <ros/ros.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench_stats.h"

int main(int argc, char** argv) {
  // Named by pid, not AnonymousName: that suffix is the wall clock at init, and the two processes
  // of a pair, started together, were seen to get the same one (the master then shuts one down).
  ros::init(argc, argv, "bare_pair_" + std::to_string(::getpid()));
  std::printf("bare_pair: ready\n");
  std::fflush(stdout);
  ros::NodeHandle nh, pnh("~");
  std::string mode, label;
  pnh.param<std::string>("mode", mode, "sub");
  pnh.param<std::string>("label", label, "bare");
  bool no_delay = true;
  pnh.param("tcp_nodelay", no_delay, no_delay);
  if (mode == "pub") {
    double rate_hz = 1000.0;
    int u_size = 4;
    pnh.param("rate_hz", rate_hz, rate_hz);
    pnh.param("u_size", u_size, u_size);
    ros::Publisher pub = nh.advertise<ncs_compensation::ControlPacket>("bare_pair", 100);
    ncs_compensation::ControlPacket msg;
    msg.u.assign(static_cast<size_t>(u_size), 0.5);
    msg.inputs = 1;
    msg.horizon = static_cast<uint32_t>(u_size - 1);
    const ros::WallTime t0 = ros::WallTime::now();
    for (uint64_t k = 0; ros::ok(); ++k) {
      const ros::WallTime target = t0 + ros::WallDuration(static_cast<double>(k) / rate_hz);
      const ros::WallDuration wait = target - ros::WallTime::now();
      if (wait > ros::WallDuration(0)) wait.sleep();
      msg.sequence = k;
      msg.source_k = static_cast<int64_t>(k);
      msg.header.stamp = ros::Time::now();
      msg.sample_stamp = msg.header.stamp;
      pub.publish(msg);
    }
    return 0;
  }
  int count = 1000;
  double timeout_s = 60.0;
  pnh.param("count", count, count);
  pnh.param("timeout_s", timeout_s, timeout_s);
  std::vector<double> latency(static_cast<size_t>(count));
  std::atomic<int> received{0};
  ros::Subscriber sub = nh.subscribe<ncs_compensation::ControlPacket>(
      "bare_pair", 1000,
      [&](const ncs_compensation::ControlPacket::ConstPtr& m) {
        const int i = received.load();
        if (i < count) {
          latency[static_cast<size_t>(i)] = (ros::Time::now() - m->header.stamp).toSec();
          received.store(i + 1);
        }
      },
      ros::VoidPtr(), ros::TransportHints().tcpNoDelay(no_delay));
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  // A spinner thread blocks on the queue as the loop nodes' own spinners do (no polling delay).
  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok() && received.load() < count && ros::WallTime::now() < deadline)
    ros::WallDuration(0.01).sleep();
  spinner.stop();
  latency.resize(static_cast<size_t>(received.load()));
  std::printf("ROW bare %s %s\n", label.c_str(), ncs_bench::summaryMs(latency).c_str());
  return received.load() == count ? 0 : 1;
}
