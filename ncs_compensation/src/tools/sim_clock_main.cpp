// sim_clock: publishes /clock for a run under /use_sim_time at a chosen rate
// (docs/loops_and_replay.md). Private parameters: ~rate (ROS seconds per wall second, > 0, default
// 1), ~step_s (ROS seconds between /clock messages, > 0, default 0.001), ~start_s (first ROS time
// in seconds, >= 0; default the wall clock's time now, so stamps read like a real run's).
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "ncs_compensation/ros/runtime/node_runner.h"

int main(int argc, char** argv) {
  // Not runNode(): it would wait for a /clock that only this node publishes.
  ros::init(argc, argv, "sim_clock");
  ros::NodeHandle nh, pnh("~");
  const double rate = pnh.param("rate", 1.0), step_s = pnh.param("step_s", 0.001);
  const double start_s = pnh.param("start_s", ros::WallTime::now().toSec());
  if (!(rate > 0.0) || !std::isfinite(rate) || !(step_s > 0.0) || !(start_s >= 0.0)) {
    ROS_FATAL("sim_clock: ~rate %g and ~step_s %g must be > 0 and ~start_s %g >= 0", rate, step_s,
              start_s);
    return 3;
  }
  // 100 kHz of /clock would take the CPU the loop's nodes need.
  if (step_s / rate < 1e-5) {
    ROS_FATAL("sim_clock: ~step_s / ~rate = %g wall seconds per message, must be >= 1e-5",
              step_s / rate);
    return 3;
  }
  ros::Publisher pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  // The loop's nodes run their time-critical threads at real-time priority: a clock preempted by
  // ordinary load would stall them all.
  ncs::promoteToRealtime("sim clock");
  ROS_INFO("sim_clock: /clock from %.3f s, %g s steps at %g x the wall clock", start_s, step_s,
           rate);
  // Step i + 1 is due step / rate wall seconds after step i. A late wake-up (this process
  // preempted) is not made up for: ROS time then pauses with the clock instead of leaping, which
  // would let t_k and t_k + θT pass at once and make every node late by the leap.
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(step_s / rate));
  auto due = std::chrono::steady_clock::now();
  for (int64_t i = 0; ros::ok(); ++i) {
    rosgraph_msgs::Clock msg;
    msg.clock = ros::Time(start_s + static_cast<double>(i) * step_s);
    pub.publish(msg);
    due += period;
    const auto now = std::chrono::steady_clock::now();
    if (now > due) due = now;
    std::this_thread::sleep_until(due);
  }
  return 0;
}
