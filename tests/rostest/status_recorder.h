/**
 * @file status_recorder.h
 * @brief The statuses one node publishes on /diagnostics (docs/ros_loop.md "Diagnostics"), as the
 *        fault tests receive them.
 */
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

#include <mutex>
#include <string>
#include <vector>

#include "loop_harness.h"

namespace ncs_test {

/// The statuses of one node, named as diagnostic_updater names them ("<node>: loop"), with the
/// test's receipt time.
class StatusRecorder {
 public:
  explicit StatusRecorder(std::string name) : name_(std::move(name)) {
    sub_ = ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& s : m->status)
            if (s.name == name_) statuses_.push_back({s, ros::WallTime::now()});
        });
  }
  std::vector<Received<diagnostic_msgs::DiagnosticStatus>> statuses() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return statuses_;
  }

 private:
  std::string name_;
  mutable std::mutex mutex_;
  std::vector<Received<diagnostic_msgs::DiagnosticStatus>> statuses_;
  ros::Subscriber sub_;
};

/// The value of @p key in @p s ("" when absent).
inline std::string valueOf(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.key == key) return kv.value;
  return "";
}

}  // namespace ncs_test
