/**
 * @file loop_clock.h
 * @brief Waiting for instants of the sampling grid t_k = t_0 + kT on ROS time.
 *
 * Targets are ROS times (wall clock, or /clock under use_sim_time) so that every node of one host
 * agrees on t_k; the wait itself re-reads the clock in short slices, so it neither drifts nor
 * oversleeps a stop request.
 */
#pragma once

#include <ros/time.h>

namespace ncs {

/**
 * @brief Sleeps until ROS time @p target or until @p stop returns true.
 * @return false when interrupted by @p stop
 */
template <typename StopFn>
bool sleepUntil(const ros::Time& target, StopFn stop) {
  while (!stop()) {
    const ros::Duration left = target - ros::Time::now();
    if (left <= ros::Duration(0)) return true;
    // Sleep in slices of at most 20 ms: a stop request or a clock jump is seen promptly.
    const double slice = std::min(left.toSec(), 0.02);
    ros::WallDuration(slice).sleep();
  }
  return false;
}

/// t_k for the grid anchored at @p t0 with period @p period_s.
inline ros::Time gridInstant(const ros::Time& t0, double period_s, int64_t k, double phase = 0.0) {
  return t0 + ros::Duration((static_cast<double>(k) + phase) * period_s);
}

}  // namespace ncs
