/**
 * @file loop_fixture.h
 * @brief The gtest fixture of the fault tests: one loop per case (loop_harness.h) in its own
 *        namespace, started in a chosen order, nodes killed by pid, the run finished cleanly.
 */
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

#include <memory>

#include "loop_checks.h"
#include "loop_harness.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/convert/param_yaml.h"

namespace ncs_test {

/// Where the nodes' logs go (the test's ~log_dir).
inline std::string& logDir() {
  static std::string dir = "/tmp/ncs_rostest_loop";
  return dir;
}

/// The usual start order: the plant last.
inline const std::vector<std::string>& defaultOrder() {
  static const std::vector<std::string> order = {"proxy_measurement", "proxy_control", "controller",
                                                 "actuator", "plant"};
  return order;
}

class LoopFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh;
    scenario_ = ncs::parseScenario(ncs::paramsAsYaml(nh, "scenario", true));
    horizon_ = scenario_.horizon;
    period_s_ = scenario_.sampling_period_s;
  }
  void TearDown() override {
    if (loop_) loop_->stopAll();
  }
  /// A loop in @p ns with the node parameters of /params, overlaid by those under /@p overlay.
  void makeLoop(const std::string& ns, const std::string& overlay = "params") {
    rec_ = std::make_unique<LoopRecorder>(ns);  // subscribed before any node starts: nothing missed
    loop_ = std::make_unique<LoopNodes>(ns, overlay, logDir());
  }
  /// Starts the nodes in @p order, @p gap_s apart.
  void start(const std::vector<std::string>& order, double gap_s) {
    for (size_t i = 0; i < order.size(); ++i) {
      if (i > 0 && gap_s > 0) ros::WallDuration(gap_s).sleep();
      loop_->start(order[i]);
    }
  }
  /// Every node registered with the master is the process the test started (getPid).
  bool allUp() {
    for (const auto& node : defaultOrder())
      if (!loop_->running(node) || registeredPid(loop_->name(node)) != loop_->pid(node))
        return false;
    return true;
  }
  /// SIGKILL by the pid the node itself reports over XML-RPC (the one the master knows).
  void killByPid(const std::string& node) {
    const int pid = registeredPid(loop_->name(node));
    ASSERT_EQ(pid, loop_->pid(node)) << node << " is not the process the test started";
    loop_->signal(node, SIGKILL);
    EXPECT_FALSE(loop_->running(node));
  }
  /// waitSteady() on this case's recorder: the last @p n applied samples admissible and @p also.
  bool steady(
      size_t n = 50, double timeout_s = 20.0,
      const std::function<bool(const ncs_compensation::AppliedControl&)>& also =
          [](const ncs_compensation::AppliedControl&) { return true; }) {
    return waitSteady(*rec_, n, horizon_, timeout_s, also);
  }
  /**
   * Stops the plant and returns the actuator's counters once its ticks have ended and the packets
   * still in the control proxy (up to @p drain_s more) have arrived.
   */
  std::map<std::string, uint64_t> finish(double drain_s = 0.0) {
    loop_->signal("plant", SIGINT);
    const ros::WallTime quiet =
        ros::WallTime::now() + ros::WallDuration(5 * period_s_ + 0.2 + drain_s);
    ros::WallDuration(quiet - ros::WallTime::now()).sleep();
    return rec_->countersAfter("actuator", quiet, 3.0);
  }
  /// Waits until the plant published its last sample k = N (the run is complete).
  bool waitRunComplete() {
    const double run_s = static_cast<double>(scenario_.steps + scenario_.warmup_steps) * period_s_;
    return LoopRecorder::waitFor(
        [&] {
          const auto m = rec_->measurements();
          return !m.empty() && m.back().msg.k == scenario_.steps;
        },
        run_s + 30.0);
  }
  /// Wait @p samples sampling periods.
  void waitSamples(int samples) { ros::WallDuration(samples * period_s_).sleep(); }

  int expectPlayOutThenHold(uint64_t controller_session, int64_t s_last) {
    return ncs_test::expectPlayOutThenHold(rec_->applied(), rec_->delivered(), controller_session,
                                           s_last, horizon_);
  }

  ncs::Scenario scenario_;
  int horizon_ = 3;
  double period_s_ = 0.02;
  std::unique_ptr<LoopRecorder> rec_;
  std::unique_ptr<LoopNodes> loop_;
};

/**
 * @brief ros::init, the test's ~log_dir, a spinner for the recorders, then the tests.
 */
inline int runLoopTests(int argc, char** argv, const std::string& name) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, name);
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("log_dir", logDir(), logDir());
  if (system(("mkdir -p " + logDir()).c_str()) != 0) return 1;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}

}  // namespace ncs_test
