#include <gtest/gtest.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/actuator_output.h"

namespace ncs {
namespace {

ActuatorOutputOptions options(const std::string& text, int q = 1) {
  return parseActuatorOutputOptions(YamlReader::fromString(text, "actuator"), q);
}

AppliedControl applied(double u, int64_t age, bool held = false) {
  AppliedControl a;
  a.u = Eigen::VectorXd::Constant(1, u);
  a.age = age;
  a.held = held;
  return a;
}

TEST(ActuatorOutput, DefaultsClipNothingAndHoldWithoutLimit) {
  ActuatorOutput out(options("{}"));
  EXPECT_EQ(out.decide(applied(1e9, 1), 0.0).u(0), 1e9);
  const OutputDecision d = out.decide(applied(5.0, 9, true), 1e6);
  EXPECT_FALSE(d.safe_state);
  EXPECT_EQ(d.u(0), 5.0);
}

TEST(ActuatorOutput, ClipsToTheLimitsAndCounts) {
  ActuatorOutput out(options("u_min: [-2]\nu_max: [3]"));
  OutputDecision d = out.decide(applied(7.0, 1), 0.0);
  EXPECT_EQ(d.u(0), 3.0);
  EXPECT_TRUE(d.clipped);
  d = out.decide(applied(-7.0, 1), 0.1);
  EXPECT_EQ(d.u(0), -2.0);
  d = out.decide(applied(1.0, 1), 0.2);
  EXPECT_FALSE(d.clipped);
  EXPECT_EQ(out.clipped(), 2u);
}

TEST(ActuatorOutput, SafeCommandAfterTheHoldTimeoutUntilTheNextFreshPacket) {
  ActuatorOutput out(options("hold_timeout_s: 0.5\nsafe_command: [0.25]"));
  EXPECT_FALSE(out.decide(applied(1.0, 1), 10.0).safe_state);
  EXPECT_FALSE(out.decide(applied(1.0, 5, true), 10.4).safe_state);  // held, within the timeout
  OutputDecision d = out.decide(applied(1.0, 6, true), 10.5);
  EXPECT_TRUE(d.safe_state);
  EXPECT_TRUE(d.entered_safe_state);
  EXPECT_EQ(d.u(0), 0.25);
  d = out.decide(applied(1.0, 7, true), 10.6);
  EXPECT_TRUE(d.safe_state);
  EXPECT_FALSE(d.entered_safe_state);
  d = out.decide(applied(2.0, 1), 10.7);  // fresh packet: leave the safe state
  EXPECT_FALSE(d.safe_state);
  EXPECT_EQ(d.u(0), 2.0);
  EXPECT_EQ(out.safeStateEntries(), 1u);
  EXPECT_EQ(out.safeStateInstants(), 2u);
}

TEST(ActuatorOutput, NoPacketAtAllReachesTheSafeStateToo) {
  ActuatorOutput out(options("hold_timeout_s: 0.2"));
  out.reset(0.0);
  EXPECT_FALSE(out.decide(applied(0.0, -1, true), 0.1).safe_state);
  EXPECT_TRUE(out.decide(applied(0.0, -1, true), 0.2).safe_state);
}

TEST(ActuatorOutput, RefusesBadLimits) {
  EXPECT_THROW(options("u_min: [1]\nu_max: [1]"), ConfigError);
  EXPECT_THROW(options("u_min: [0, 1]"), ConfigError);
  EXPECT_THROW(options("hold_timeout_s: -1"), ConfigError);
  EXPECT_THROW(options("u_max: [1]\nsafe_command: [2]"), ConfigError);
}

}  // namespace
}  // namespace ncs
