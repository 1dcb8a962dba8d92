// The delay monitor node on a live loop whose network switches age chain (issue 16): it detects
// the switch, and its estimate on a window equals the offline fit (fit_delay_chain) on that window.
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <yaml-cpp/yaml.h>
#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/DelayChainEstimate.h"

namespace {

using ncs_compensation::AppliedControl;
using ncs_compensation::DelayChainEstimate;

TEST(DelayMonitorNode, DetectsTheSwitchAndMatchesTheFitOnItsWindow) {
  ros::NodeHandle nh, pnh("~");
  std::string work_dir;
  int switch_at_k = 0;
  ASSERT_TRUE(pnh.getParam("work_dir", work_dir));
  ASSERT_TRUE(pnh.getParam("switch_at_k", switch_at_k));
  std::mutex mutex;
  std::map<int64_t, int64_t> ages;  // k -> applied age, as the monitor received them
  std::vector<DelayChainEstimate> estimates;
  ros::Subscriber applied = nh.subscribe<AppliedControl>("/compensated/actuator/applied", 10000,
                                                         [&](const AppliedControl::ConstPtr& m) {
                                                           std::lock_guard<std::mutex> lock(mutex);
                                                           ages[m->k] = m->age;
                                                         });
  ros::Subscriber estimate = nh.subscribe<DelayChainEstimate>(
      "/compensated/delay_monitor/estimate", 100, [&](const DelayChainEstimate::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        estimates.push_back(*m);
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // Until the first alarm after the switch and one more window, or the end of the run.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(120.0);
  int64_t first_alarm_k = -1, alarms_before = 0;
  while (ros::ok() && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    if (estimates.empty()) continue;
    const DelayChainEstimate& last = estimates.back();
    if (last.alarm && last.k_last < switch_at_k) ++alarms_before;
    if (last.alarm && last.k_last >= switch_at_k && first_alarm_k < 0) first_alarm_k = last.k_last;
    if (first_alarm_k >= 0 && last.k_last > first_alarm_k + 600) break;
    if (last.k_last >= 2999) break;
  }
  spinner.stop();
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_FALSE(estimates.empty()) << "no estimate on /compensated/delay_monitor/estimate";
  EXPECT_GE(first_alarm_k, switch_at_k)
      << "the switch at k = " << switch_at_k << " was not detected";
  std::printf(
      "delay monitor: first alarm at k = %lld (switch at %d, %lld samples later); %lld alarming "
      "estimates before the switch\n",
      static_cast<long long>(first_alarm_k), switch_at_k,
      static_cast<long long>(first_alarm_k - switch_at_k), static_cast<long long>(alarms_before));

  // The newest estimate whose window the fit can read as the monitor did: a late actuator tick
  // (a deadline miss, reported with age -1: no packet applied) breaks the monitor's pairs, while
  // the fit would score the pair around it over a gap with P^2. Such ticks are rare but happen.
  auto clean = [&ages](const DelayChainEstimate& c) {
    for (int64_t k = c.k_first; k <= c.k_last; ++k) {
      if (!ages.count(k) || ages[k] < 0) return false;
    }
    return true;
  };
  auto chosen = std::find_if(estimates.rbegin(), estimates.rend(), clean);
  ASSERT_TRUE(chosen != estimates.rend()) << "every estimate's window has a no-packet sample";
  // fitted offline by the tool from the ages this test saw.
  const DelayChainEstimate e = *chosen;
  ASSERT_EQ(e.gaps, 0) << "the monitor saw gaps: the fit would score them with P^g";
  const std::string csv = work_dir + "/monitor_window.csv",
                    fit = work_dir + "/monitor_window_fit.yaml";
  // The run logger makes output_dir only when it writes the results, which may come after this
  // point: the test makes it itself (a fresh machine has no directory from an earlier run).
  std::filesystem::create_directories(work_dir);
  {
    std::ofstream out(csv);
    ASSERT_TRUE(out.good()) << csv << " cannot be opened for writing";
    out << "k,age\n";
    for (int64_t k = e.k_first; k <= e.k_last; ++k) {
      ASSERT_TRUE(ages.count(k)) << "the test missed k = " << k;
      out << k << "," << ages[k] << "\n";
    }
  }
  const std::string command = std::string(NCS_BIN_DIR) + "/fit_delay_chain --input " + csv +
                              " --states 1-3 --structure age --output " + fit + " > " + work_dir +
                              "/monitor_window_fit.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const YAML::Node root = YAML::LoadFile(fit);
  const YAML::Node P = root["transition_matrix"];
  ASSERT_EQ(P.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    for (size_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(P[i][j].as<double>(), e.transition_matrix[i * 3 + j], 1e-9) << i << "," << j;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_delay_monitor_node");
  return RUN_ALL_TESTS();
}
