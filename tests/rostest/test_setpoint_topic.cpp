// The controller's `setpoint` topic (docs/lab_model.md "Set-point from a topic"): bad messages are
// dropped and counted by reason; a good one is held from the next prediction on, and the run
// logger's trajectory.csv carries the set-point the controller used.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/SetpointChange.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "results_csv.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

const std::string kNs = "/compensated/";
constexpr double kValue = 0.5;

std::string g_dir;
Scenario g_scenario;
std::mutex g_mutex;
std::map<int64_t, ncs_compensation::Measurement> g_measurements;
std::map<int64_t, ncs_compensation::ControlPacket> g_packets;
std::vector<ncs_compensation::SetpointChange> g_changes;
int64_t g_sent_after_k = std::numeric_limits<int64_t>::min();
bool g_sent = false;

Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

class SetpointTopic : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(g_sent) << "the set-points were not sent";
    counters_ = ncs_test::readCounters(g_dir + "/compensated");
  }
  std::map<std::string, uint64_t> counters_;
};

TEST_F(SetpointTopic, BadSetpointsAreDroppedByReason) {
  EXPECT_EQ(counters_["controller.setpoint_wrong_length"], 2u);
  EXPECT_EQ(counters_["controller.setpoint_non_finite"], 1u);
  EXPECT_EQ(counters_["controller.setpoint_accepted"], 1u);
}

TEST_F(SetpointTopic, TheValueIsHeldFromTheReportedIndexInEveryLaterPacket) {
  ASSERT_EQ(g_changes.size(), 1u);
  const ncs_compensation::SetpointChange& change = g_changes.front();
  EXPECT_GE(change.from_k, g_sent_after_k);  // the controller may not have predicted from it yet
  ASSERT_EQ(change.value.size(), 1u);
  EXPECT_EQ(change.value[0], kValue);
  SetpointSchedule held = g_scenario.setpoint;
  held.holdFrom(change.from_k, vec(change.value), "test");
  const Predictor predictor = g_scenario.predictor();
  size_t before = 0, after = 0;
  for (const auto& [s, packet] : g_packets) {
    const auto m = g_measurements.find(s);
    ASSERT_NE(m, g_measurements.end()) << "no measurement for packet s = " << s;
    const Eigen::VectorXd x = g_scenario.modelState(vec(m->second.x), vec(m->second.u_prev));
    const SetpointSchedule& h = s >= change.from_k ? held : g_scenario.setpoint;
    const Eigen::MatrixXd u = predictor.predict(s, x, h).u;
    ASSERT_EQ(packet.u.size(), static_cast<size_t>(u.size()));
    for (Eigen::Index i = 0; i < u.size(); ++i)
      EXPECT_EQ(packet.u[static_cast<size_t>(i)], u(i)) << "s = " << s;
    ++(s >= change.from_k ? after : before);
  }
  EXPECT_GT(before, 10u);
  EXPECT_GT(after, 10u);
}

TEST_F(SetpointTopic, TrajectoryCarriesTheSetpointUsed) {
  ASSERT_EQ(g_changes.size(), 1u);
  const int64_t from = g_changes.front().from_k;
  const LoopResult r = readTrajectory(g_dir + "/compensated/trajectory.csv", Variant::kCompensated,
                                      g_scenario.plant.stateSize(), g_scenario.plant.outputSize(),
                                      g_scenario.plant.inputSize());
  ASSERT_EQ(r.rows.size(), static_cast<size_t>(g_scenario.steps));
  for (const StepRecord& row : r.rows) {
    const double expected = row.k >= from ? kValue : g_scenario.setpoint.at(row.k)(0);
    EXPECT_EQ(row.setpoint(0), expected) << "k = " << row.k;
  }
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_setpoint_topic");
  ros::NodeHandle nh, pnh("~");
  pnh.param<std::string>("results_dir", ncs::g_dir, "/tmp/ncs_rostest_setpoint_topic");
  ncs::g_scenario = ncs::parseScenario(ncs::paramsAsYaml(nh, "scenario", true));
  std::atomic<int64_t> latest{std::numeric_limits<int64_t>::min()};
  const ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
  ros::Subscriber ms = nh.subscribe<ncs_compensation::Measurement>(
      ncs::kNs + "plant/measurement", 1000,
      [&latest](const ncs_compensation::Measurement::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(ncs::g_mutex);
        ncs::g_measurements[m->k] = *m;
        latest = m->k;
      },
      ros::VoidConstPtr(), fast);
  ros::Subscriber cs = nh.subscribe<ncs_compensation::ControlPacket>(
      ncs::kNs + "controller/control", 1000,
      [](const ncs_compensation::ControlPacket::ConstPtr& p) {
        std::lock_guard<std::mutex> lock(ncs::g_mutex);
        ncs::g_packets[p->source_k] = *p;
      },
      ros::VoidConstPtr(), fast);
  ros::Subscriber us = nh.subscribe<ncs_compensation::SetpointChange>(
      ncs::kNs + "controller/setpoint_used", 10,
      [](const ncs_compensation::SetpointChange::ConstPtr& c) {
        std::lock_guard<std::mutex> lock(ncs::g_mutex);
        ncs::g_changes.push_back(*c);
      },
      ros::VoidConstPtr(), ros::TransportHints());
  ros::Publisher pub =
      nh.advertise<std_msgs::Float64MultiArray>(ncs::kNs + "controller/setpoint", 10);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(60);
  while ((pub.getNumSubscribers() == 0 || latest < 40) && ros::WallTime::now() < end)
    ros::WallDuration(0.01).sleep();
  if (latest >= 40) {
    std_msgs::Float64MultiArray bad_length, empty, nan, good;
    bad_length.data = {1.0, 2.0};
    nan.data = {std::numeric_limits<double>::quiet_NaN()};
    good.data = {ncs::kValue};
    for (const auto* m : {&bad_length, &empty, &nan}) pub.publish(*m);
    ros::WallDuration(0.2).sleep();  // the drops first: only the good value may be used
    ncs::g_sent_after_k = latest;
    pub.publish(good);
    ncs::g_sent = true;
  } else {
    ADD_FAILURE() << "the loop did not reach k = 40 within 60 s";
  }
  if (!ncs_test::waitForRunLogger(90.0))
    ADD_FAILURE() << "the run logger did not finish within 90 s";
  ros::WallDuration(0.5).sleep();
  spinner.stop();
  return RUN_ALL_TESTS();
}
