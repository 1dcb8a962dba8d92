// AppliedControl of either version in a bag (ros/bag/applied_control_bag.h): a bag recorded with
// version 1 (written here with its definition and md5) reads as version 2.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>

#include <vector>

#include "ncs_compensation/ros/bag/applied_control_bag.h"

namespace ncs {
namespace {

using ncs_compensation::AppliedControl;

AppliedControlV1 v1(int64_t k, bool safe) {
  AppliedControlV1 m;
  m.header.stamp = ros::Time(100.0 + 0.05 * static_cast<double>(k));
  m.plant_session = 7;
  m.controller_session = 9;
  m.k = k;
  m.u = {0.5 * static_cast<double>(k), -1.0};
  m.age = 2;
  m.source_k = k - 2;
  m.held = k % 2;
  m.deadline_miss = k == 3;
  m.clipped = k == 4;
  m.safe_state = safe;
  return m;
}

TEST(AppliedControlBag, VersionOneIsTheDefinitionBeforeTheFallbackField) {
  // The md5 of msg/AppliedControl.msg before `fallback` (genmsg of that file), and its text.
  EXPECT_STREQ(ros::message_traits::MD5Sum<AppliedControlV1>::value(),
               "4a33a2adec45329ad61ecf413cd8aba1");
  EXPECT_STRNE(ros::message_traits::MD5Sum<AppliedControl>::value(), kAppliedControlV1Md5);
  const std::string text = ros::message_traits::Definition<AppliedControlV1>::value();
  EXPECT_NE(text.find("bool safe_state"), std::string::npos);
  EXPECT_EQ(text.find("fallback"), std::string::npos);
  EXPECT_TRUE(readableAppliedControl(kAppliedControlV1Md5));
  EXPECT_TRUE(readableAppliedControl(ros::message_traits::MD5Sum<AppliedControl>::value()));
  EXPECT_FALSE(readableAppliedControl("0123456789abcdef0123456789abcdef"));
}

TEST(AppliedControlBag, BothVersionsReadAsTheCurrentOne) {
  const std::string path = ::testing::TempDir() + "/applied_versions.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int64_t k = 0; k < 6; ++k)
      bag.write("/old/actuator/applied", v1(k, k >= 5).header.stamp, v1(k, k >= 5));
    AppliedControl now;
    now.header.stamp = ros::Time(200.0);
    now.k = 11;
    now.u = {3.0};
    now.fallback = AppliedControl::FALLBACK_LOCAL_FEEDBACK;
    bag.write("/new/actuator/applied", now.header.stamp, now);
    std_msgs::String other;
    bag.write("/notes", ros::Time(201.0), other);
  }
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<AppliedControl> old_read, new_read;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    const auto msg = instantiateApplied(m);
    if (m.getTopic() == "/notes") {
      EXPECT_FALSE(msg) << "another type is not an AppliedControl";
      continue;
    }
    ASSERT_TRUE(msg) << m.getTopic();
    (m.getTopic() == "/old/actuator/applied" ? old_read : new_read).push_back(*msg);
  }
  ASSERT_EQ(old_read.size(), 6u);
  for (int64_t k = 0; k < 6; ++k) {
    const AppliedControlV1 w = v1(k, k >= 5);
    const AppliedControl& r = old_read[static_cast<size_t>(k)];
    EXPECT_EQ(r.header.stamp, w.header.stamp);
    EXPECT_EQ(r.plant_session, w.plant_session);
    EXPECT_EQ(r.controller_session, w.controller_session);
    EXPECT_EQ(r.k, w.k);
    EXPECT_EQ(r.u, w.u);
    EXPECT_EQ(r.age, w.age);
    EXPECT_EQ(r.source_k, w.source_k);
    EXPECT_EQ(r.held, w.held);
    EXPECT_EQ(r.deadline_miss, w.deadline_miss);
    EXPECT_EQ(r.clipped, w.clipped);
    EXPECT_EQ(r.safe_state, w.safe_state);
    // Version 1's only fallback was the safe command.
    EXPECT_EQ(r.fallback,
              k >= 5 ? AppliedControl::FALLBACK_SAFE_COMMAND : AppliedControl::FALLBACK_NONE);
  }
  ASSERT_EQ(new_read.size(), 1u);
  EXPECT_EQ(new_read[0].fallback, AppliedControl::FALLBACK_LOCAL_FEEDBACK);
  EXPECT_EQ(new_read[0].u, std::vector<double>{3.0});
}

}  // namespace
}  // namespace ncs
