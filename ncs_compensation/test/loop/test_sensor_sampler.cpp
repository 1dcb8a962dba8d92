#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/sensor_sampler.h"

namespace ncs {
namespace {

SensorOptions jointOptions(const std::string& extra = "") {
  return parseSensorOptions(
      YamlReader::fromString(
          "input_type: joint_state\n"
          "state: [slider/position, hinge/position, slider/velocity, hinge/velocity]\n" +
              extra,
          "sensor"),
      4);
}

uint64_t counter(const SensorSampler& s, const std::string& name) {
  for (const auto& c : s.counters()) {
    if (c.first == name) return c.second;
  }
  ADD_FAILURE() << "no counter " << name;
  return 0;
}

TEST(SensorOptions, ParsesTheStateMapInModelOrder) {
  const SensorOptions o = jointOptions();
  ASSERT_EQ(o.state.size(), 4u);
  EXPECT_EQ(o.state[1].joint, "hinge");
  EXPECT_EQ(o.state[1].field, JointField::kPosition);
  EXPECT_EQ(o.state[2].joint, "slider");
  EXPECT_EQ(o.state[2].field, JointField::kVelocity);
}

TEST(SensorOptions, RefusesBadConfigurationsNamingParameterValueAndRule) {
  auto parse = [](const std::string& text, int n) {
    return parseSensorOptions(YamlReader::fromString(text, "sensor"), n);
  };
  try {
    parse("state: [a/position, b/speed]", 2);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.where().find("state[1]"), std::string::npos) << e.what();
    EXPECT_EQ(e.value(), "'b/speed'");
  }
  EXPECT_THROW(parse("state: [a/position]", 2), ConfigError);            // count != n
  EXPECT_THROW(parse("state: [position, b/velocity]", 2), ConfigError);  // no joint
  EXPECT_THROW(parse("input_type: twist\nstate: [a/position]", 1), ConfigError);
  EXPECT_THROW(parse("input_type: float64_multi_array\nindices: [0, -1]", 2), ConfigError);
  EXPECT_THROW(parse("input_type: float64_multi_array\nindices: [0]", 2), ConfigError);
  EXPECT_THROW(parse("input_type: float64_multi_array\nindices: [0]\nstate: [a/position]", 1),
               ConfigError);
  EXPECT_THROW(parse("state: [a/position]\nmax_input_age_s: 0", 1), ConfigError);
  EXPECT_NO_THROW(parse("input_type: float64_multi_array\nindices: [3, 0]", 2));
}

TEST(SensorSampler, MapsJointStateEntriesByNameAndField) {
  SensorSampler s(jointOptions(), 4, 1);
  const std::vector<std::string> names = {"hinge", "slider"};
  const std::vector<double> pos = {0.1, 2.0}, vel = {-0.3, 4.0}, eff;
  const auto x = s.fromJointState({&names, {&pos, &vel, &eff}});
  ASSERT_TRUE(x);
  EXPECT_EQ(*x, Eigen::Vector4d(2.0, 0.1, 4.0, -0.3));
}

TEST(SensorSampler, DropsAndCountsBadInputsByReason) {
  SensorSampler s(jointOptions(), 4, 1);
  const std::vector<std::string> names = {"hinge", "slider"}, other = {"hinge", "cart"};
  const std::vector<double> pos = {0.1, 2.0}, vel = {-0.3}, nan = {0.0, std::nan("")}, eff;
  InputDrop why;
  EXPECT_FALSE(s.fromJointState({&other, {&pos, &pos, &eff}}, &why));
  EXPECT_EQ(why, InputDrop::kUnknownJoint);
  EXPECT_FALSE(s.fromJointState({&names, {&pos, &vel, &eff}}, &why));  // velocity too short
  EXPECT_EQ(why, InputDrop::kWrongCount);
  EXPECT_FALSE(s.fromJointState({&names, {&nan, &pos, &eff}}, &why));
  EXPECT_EQ(why, InputDrop::kNonFinite);
  EXPECT_EQ(counter(s, "input_dropped_unknown_joint"), 1u);
  EXPECT_EQ(counter(s, "input_dropped_wrong_count"), 1u);
  EXPECT_EQ(counter(s, "input_dropped_non_finite"), 1u);

  SensorSampler a(
      parseSensorOptions(
          YamlReader::fromString("input_type: float64_multi_array\nindices: [2, 0]", "sensor"), 2),
      2, 1);
  EXPECT_EQ(*a.fromArray({1.0, 9.0, 3.0}), Eigen::Vector2d(3.0, 1.0));
  EXPECT_FALSE(a.fromArray({1.0, 9.0}, &why));
  EXPECT_EQ(why, InputDrop::kWrongCount);
  EXPECT_FALSE(a.fromArray({1.0, 9.0, std::numeric_limits<double>::infinity()}, &why));
  EXPECT_EQ(why, InputDrop::kNonFinite);
}

TEST(SensorSampler, RefusesAStaleInputAndWarnsOncePerEpisode) {
  SensorSampler s(jointOptions("max_input_age_s: 0.01"), 4, 1);
  SensorTake t = s.take(1.0);  // nothing yet
  EXPECT_FALSE(t.x);
  EXPECT_TRUE(t.stale_episode_started);
  s.offer(Eigen::Vector4d(1, 2, 3, 4), 1.995);
  t = s.take(2.0);
  ASSERT_TRUE(t.x);
  EXPECT_NEAR(t.input_age_s, 0.005, 1e-12);
  t = s.take(2.02);  // 25 ms old: refused, never the old state
  EXPECT_FALSE(t.x);
  EXPECT_TRUE(t.stale_episode_started);
  t = s.take(2.04);
  EXPECT_FALSE(t.x);
  EXPECT_FALSE(t.stale_episode_started);  // same episode: no second warning
  s.offer(Eigen::Vector4d(5, 6, 7, 8), 2.059);
  t = s.take(2.06);
  ASSERT_TRUE(t.x);
  EXPECT_EQ((*t.x)(0), 5.0);
  EXPECT_EQ(s.staleInputs(), 3u);
  EXPECT_EQ(counter(s, "samples"), 2u);
}

TEST(SensorSampler, ReportsTheActuatorsValueForThePreviousInstant) {
  SensorSampler s(jointOptions(), 4, 1);
  PrevInput p = s.prevInput(-3);  // nothing applied yet: zero, flagged
  EXPECT_TRUE(p.deadline_miss);
  EXPECT_EQ(p.u(0), 0.0);
  EXPECT_TRUE(s.recordApplied(-3, Eigen::VectorXd::Constant(1, 1.5), -3));
  EXPECT_FALSE(s.recordApplied(-3, Eigen::VectorXd::Constant(1, 1.5), -3));  // duplicate
  EXPECT_FALSE(s.recordApplied(5, Eigen::VectorXd::Constant(1, 1.5), -3));   // future
  EXPECT_FALSE(s.recordApplied(-2, Eigen::VectorXd::Constant(2, 1.5), -3));  // malformed
  p = s.prevInput(-2);
  EXPECT_FALSE(p.deadline_miss);
  EXPECT_EQ(p.u(0), 1.5);
  EXPECT_FALSE(s.recordApplied(-4, Eigen::VectorXd::Constant(1, 9.0), -2));  // stale
  p = s.prevInput(-1);  // missing for -2: the last value, flagged
  EXPECT_TRUE(p.deadline_miss);
  EXPECT_EQ(p.u(0), 1.5);
  EXPECT_EQ(counter(s, "applied_duplicate"), 1u);
  EXPECT_EQ(counter(s, "applied_future"), 1u);
  EXPECT_EQ(counter(s, "applied_malformed"), 1u);
  EXPECT_EQ(counter(s, "applied_stale"), 1u);
  EXPECT_EQ(counter(s, "prev_input_missing"), 2u);
}

}  // namespace
}  // namespace ncs
