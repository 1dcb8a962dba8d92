/**
 * @file wait_for_logger.h
 * @brief The whole-loop tests start after the run logger announced (on /run_logger/done) that it
 *        has written the results contract.
 */
#pragma once

#include <ros/ros.h>
#include <std_msgs/String.h>

namespace ncs_test {

/// Spins until /run_logger/done arrives; false after @p timeout_s seconds.
inline bool waitForRunLogger(double timeout_s) {
  ros::NodeHandle nh;
  bool done = false;
  ros::Subscriber sub = nh.subscribe<std_msgs::String>(
      "/run_logger/done", 1, [&done](const std_msgs::String::ConstPtr&) { done = true; });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && !done && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  return done;
}

}  // namespace ncs_test
