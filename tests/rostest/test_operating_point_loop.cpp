// A loop around a plant held away from zero (docs/lab.md "Operating point"): the pendulum of
// config/pendulum_op_scenario.yaml settles on its absolute set-point after a push, and the
// command does not step at the start (bumpless: the actuator outputs u_op until its first packet).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

std::string g_dir;
Scenario g_scenario;
std::mutex g_mutex;
std::vector<ncs_compensation::AppliedControl> g_applied;  // as the actuator published them

LoopResult trajectory() {
  return readTrajectory(g_dir + "/compensated/trajectory.csv", Variant::kCompensated,
                        g_scenario.plant.stateSize(), g_scenario.plant.outputSize(),
                        g_scenario.plant.inputSize());
}

TEST(OperatingPoint, TheScenarioHasOne) {
  ASSERT_TRUE(g_scenario.hasOperatingPoint());
  EXPECT_GT(std::abs(g_scenario.u_op(0)), 1.0);
}

TEST(OperatingPoint, SteadyStateErrorAfterThePushIsWithin1e3Rad) {
  const LoopResult r = trajectory();
  ASSERT_EQ(r.rows.size(), static_cast<size_t>(g_scenario.steps));
  double pushed = 0, error = 0;
  for (const StepRecord& row : r.rows) {
    const double e = std::abs(row.setpoint(0) - row.y(0));
    if (row.k >= 50 && row.k < 60) pushed = std::max(pushed, e);
    if (row.k >= g_scenario.steps - 30) error = std::max(error, e);
  }
  std::printf("max |h - y| after the push %.4f rad, over the last 30 samples %.3g rad\n", pushed,
              error);
  EXPECT_GT(pushed, 0.05);  // the push was there
  EXPECT_LE(error, 1e-3);
}

TEST(OperatingPoint, NoCommandStepAtTheStartAbove10PercentOfUop) {
  const double u_op = g_scenario.u_op(0), bound = 0.1 * std::abs(u_op);
  std::lock_guard<std::mutex> lock(g_mutex);
  ASSERT_FALSE(g_applied.empty());
  // Every value the actuator applied before the push, from the first one this node received
  // (the warm-up's, before any packet, when it subscribed in time) and the logged rows.
  double worst = 0;
  size_t before_push = 0, before_packet = 0;
  for (const auto& a : g_applied) {
    if (a.k >= 50 || a.u.size() != 1) continue;
    worst = std::max(worst, std::abs(a.u[0] - u_op));
    ++before_push;
    before_packet += a.held && a.age == -1 ? 1 : 0;  // no packet yet: the rest value
  }
  for (const StepRecord& row : trajectory().rows)
    if (row.k < 50) worst = std::max(worst, std::abs(row.u(0) - u_op));
  std::printf(
      "first applied k = %ld, %zu values before the push (%zu before the first packet), "
      "max |u - u_op| %.3g N m\n",
      static_cast<long>(g_applied.front().k), before_push, before_packet, worst);
  EXPECT_GT(before_push, 20u);
  EXPECT_GE(before_packet, 1u);  // the start ran on the value before any packet
  EXPECT_LE(worst, bound);
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_operating_point_loop");
  ros::NodeHandle nh, pnh("~");
  pnh.param<std::string>("results_dir", ncs::g_dir, "/tmp/ncs_rostest_operating_point");
  ncs::g_scenario = ncs::parseScenario(ncs::paramsAsYaml(nh, "scenario", true));
  ros::Subscriber sub = nh.subscribe<ncs_compensation::AppliedControl>(
      "/compensated/actuator/applied", 1000,
      [](const ncs_compensation::AppliedControl::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(ncs::g_mutex);
        ncs::g_applied.push_back(*m);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  if (!ncs_test::waitForRunLogger(90.0)) {
    ADD_FAILURE() << "the run logger did not finish";
    return 1;
  }
  return RUN_ALL_TESTS();
}
