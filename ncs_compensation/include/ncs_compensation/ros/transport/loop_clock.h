/**
 * @file loop_clock.h
 * @brief Waiting for instants of the sampling grid t_k = t_0 + kT on ROS time.
 *
 * Targets are ROS times (wall clock, or /clock under use_sim_time) so that every node of one host
 * agrees on t_k; the wait itself re-reads the clock in short slices, so it neither drifts nor
 * oversleeps a stop request. Under sim time the grid is on /clock too (not on a steady timer,
 * which would not follow a clock that runs faster or slower than the wall): ROS time then has
 * no known rate relative to the wall clock, so the slices are kSimTimePollS of wall time, as in
 * roscpp's own ros::Time::sleepUntil under sim time.
 */
#pragma once

#include <ros/time.h>

#include <algorithm>

namespace ncs {

/// Wall seconds between reads of /clock while waiting under sim time.
constexpr double kSimTimePollS = 0.001;

/**
 * @brief The wall-clock seconds to sleep before re-reading ROS time, waiting @p ros_left_s of ROS
 *        time: all of it up to @p cap_s on the wall clock, at most kSimTimePollS under sim time.
 */
inline double wallSlice(double ros_left_s, double cap_s) {
  const double slice = std::min(std::max(ros_left_s, 0.0), cap_s);
  return ros::Time::isSimTime() ? std::min(slice, kSimTimePollS) : slice;
}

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
    ros::WallDuration(wallSlice(left.toSec(), 0.02)).sleep();
  }
  return false;
}

/// t_k for the grid anchored at @p t0 with period @p period_s.
inline ros::Time gridInstant(const ros::Time& t0, double period_s, int64_t k, double phase = 0.0) {
  return t0 + ros::Duration((static_cast<double>(k) + phase) * period_s);
}

}  // namespace ncs
