#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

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

/// Options with fallback local_feedback and K_fb = [2, 1] on a 2-state model.
ActuatorOutputOptions localFeedback(const std::string& extra = "") {
  ActuatorOutputOptions o =
      options("hold_timeout_s: 0.5\nfallback: local_feedback\nu_min: [-4]\nu_max: [4]\n" + extra);
  o.fallback_K = (Eigen::MatrixXd(1, 2) << 2.0, 1.0).finished();
  o.missing_state_limit = 2;
  return o;
}

TEST(ActuatorOutput, HoldLastKeepsTheValueOutputLastUntilTheNextFreshPacket) {
  ActuatorOutput out(options("hold_timeout_s: 0.5\nfallback: hold_last\nu_max: [3]"));
  EXPECT_EQ(out.decide(applied(7.0, 1), 10.0).u(0), 3.0);  // clipped: the plant got 3
  EXPECT_EQ(out.decide(applied(7.0, 5, true), 10.4).source, OutputSource::kBuffer);
  OutputDecision d = out.decide(applied(-9.0, 6, true), 10.5);  // the buffer's value is ignored
  EXPECT_TRUE(d.fallback);
  EXPECT_TRUE(d.entered_fallback);
  EXPECT_FALSE(d.safe_state);
  EXPECT_EQ(d.source, OutputSource::kHoldLast);
  EXPECT_EQ(d.u(0), 3.0);
  d = out.decide(applied(-9.0, 7, true), 10.6);
  EXPECT_FALSE(d.entered_fallback);
  EXPECT_EQ(d.u(0), 3.0);
  d = out.decide(applied(1.0, 1), 10.7);
  EXPECT_TRUE(d.left_fallback);
  EXPECT_EQ(d.source, OutputSource::kBuffer);
  EXPECT_EQ(d.u(0), 1.0);
  EXPECT_EQ(out.fallbackEntries(), 1u);
  EXPECT_EQ(out.fallbackInstants(), 2u);
  EXPECT_EQ(out.safeStateInstants(), 0u);
}

TEST(ActuatorOutput, HoldLastWithNothingOutputYetIsTheSafeCommand) {
  ActuatorOutput out(options("hold_timeout_s: 0.2\nfallback: hold_last\nsafe_command: [0.5]"));
  out.reset(0.0);
  const OutputDecision d = out.decide(applied(0.0, -1, true), 0.3);
  EXPECT_EQ(d.source, OutputSource::kSafeCommand);
  EXPECT_TRUE(d.safe_state);
  EXPECT_EQ(d.u(0), 0.5);
}

TEST(ActuatorOutput, LocalFeedbackIsMinusKfbTimesTheStateOfTheInstantClipped) {
  ActuatorOutput out(localFeedback());
  out.decide(applied(1.0, 1), 0.0);
  const Eigen::VectorXd x = Eigen::Vector2d(0.5, -0.25);
  // Within hold_timeout_s the buffer's (held) value, even with a state.
  EXPECT_EQ(out.decide(applied(1.0, 4, true), 0.4, &x).u(0), 1.0);
  EXPECT_FALSE(out.fallbackDue(0.4));
  EXPECT_TRUE(out.fallbackDue(0.5));
  OutputDecision d = out.decide(applied(1.0, 5, true), 0.5, &x);
  EXPECT_TRUE(d.entered_fallback);
  EXPECT_EQ(d.source, OutputSource::kLocalFeedback);
  EXPECT_DOUBLE_EQ(d.u(0), -(2.0 * 0.5 + 1.0 * -0.25));
  EXPECT_FALSE(d.clipped);
  const Eigen::VectorXd far = Eigen::Vector2d(3.0, 0.0);
  d = out.decide(applied(1.0, 6, true), 0.6, &far);
  EXPECT_EQ(d.u(0), -4.0);  // -6 clipped to u_min
  EXPECT_TRUE(d.clipped);
  EXPECT_TRUE(out.inFallback());
  EXPECT_EQ(out.clipped(), 1u);
  EXPECT_EQ(out.fallbackStatesMissing(), 0u);
  // A fresh packet ends it; the next fallback episode is counted anew.
  d = out.decide(applied(2.0, 1), 0.7, &x);
  EXPECT_TRUE(d.left_fallback);
  EXPECT_EQ(d.u(0), 2.0);
  EXPECT_EQ(out.decide(applied(2.0, 6, true), 1.2, &x).source, OutputSource::kLocalFeedback);
  EXPECT_EQ(out.fallbackEntries(), 2u);
}

TEST(ActuatorOutput, LocalFeedbackWithoutTheStateHoldsThenOutputsTheSafeCommand) {
  ActuatorOutput out(localFeedback("safe_command: [0.25]"));
  out.decide(applied(1.0, 1), 0.0);
  const Eigen::VectorXd x = Eigen::Vector2d(0.5, 0.0);
  EXPECT_DOUBLE_EQ(out.decide(applied(1.0, 9, true), 0.5, &x).u(0), -1.0);
  // Two instants (missing_state_limit) hold the last value, the third is the safe command.
  // (none at all, then one of the wrong size)
  const Eigen::VectorXd wrong_size = Eigen::Vector3d(1.0, 2.0, 3.0);
  for (const Eigen::VectorXd* state : {static_cast<const Eigen::VectorXd*>(nullptr), &wrong_size}) {
    const OutputDecision d = out.decide(applied(1.0, 9, true), state ? 0.7 : 0.6, state);
    EXPECT_TRUE(d.state_missing);
    EXPECT_EQ(d.source, OutputSource::kHoldLast);
    EXPECT_DOUBLE_EQ(d.u(0), -1.0);
  }
  OutputDecision d = out.decide(applied(1.0, 9, true), 0.8);
  EXPECT_EQ(d.source, OutputSource::kSafeCommand);
  EXPECT_TRUE(d.safe_state);
  EXPECT_TRUE(d.entered_safe_state);
  EXPECT_EQ(d.u(0), 0.25);
  const Eigen::VectorXd nan = Eigen::Vector2d(std::nan(""), 0.0);
  EXPECT_EQ(out.decide(applied(1.0, 9, true), 0.9, &nan).source, OutputSource::kSafeCommand);
  // A state of its instant again: local feedback again, the episode goes on.
  d = out.decide(applied(1.0, 9, true), 1.0, &x);
  EXPECT_EQ(d.source, OutputSource::kLocalFeedback);
  EXPECT_FALSE(d.entered_fallback);
  EXPECT_EQ(out.fallbackStatesMissing(), 4u);
  EXPECT_EQ(out.safeStateEntries(), 1u);
  EXPECT_EQ(out.safeStateInstants(), 2u);
  EXPECT_EQ(out.fallbackEntries(), 1u);
  EXPECT_EQ(out.fallbackInstants(), 6u);
}

TEST(ActuatorOutput, AnOldUncompensatedValueIsNotFresh) {
  // The uncompensated buffer applies U(s|s) at any age: beyond H it must not keep the hold timer
  // from running out (a dead controller).
  ActuatorOutputOptions o = options("hold_timeout_s: 0.5");
  o.horizon = 3;
  ActuatorOutput out(o);
  EXPECT_FALSE(out.decide(applied(1.0, 3), 0.0).safe_state);
  EXPECT_FALSE(out.decide(applied(1.0, 4), 0.4).safe_state);
  EXPECT_TRUE(out.decide(applied(1.0, 5), 0.5).safe_state);
  EXPECT_FALSE(out.decide(applied(1.0, 2), 0.6).safe_state);
}

TEST(ActuatorOutput, ANewPlantSessionForgetsTheLastOutput) {
  ActuatorOutput out(options("hold_timeout_s: 0.5\nfallback: hold_last"));
  out.decide(applied(2.0, 1), 0.0);
  EXPECT_EQ(out.lastOutput().size(), 1);
  out.reset(1.0);
  EXPECT_EQ(out.lastOutput().size(), 0);
  EXPECT_FALSE(out.fallbackDue(1.4));
  EXPECT_EQ(out.decide(applied(0.0, -1, true), 1.5).source, OutputSource::kSafeCommand);
}

TEST(ActuatorOutput, FallbackModesAndTheirRefusals) {
  EXPECT_EQ(options("{}").fallback, FallbackMode::kSafeCommand);
  EXPECT_EQ(options("hold_timeout_s: 1\nfallback: hold_last").fallback, FallbackMode::kHoldLast);
  EXPECT_EQ(options("hold_timeout_s: 1\nfallback: local_feedback").fallback,
            FallbackMode::kLocalFeedback);
  EXPECT_EQ(options("fallback: safe_command").hold_timeout_s, 0.0);  // today's default: allowed
  for (const char* mode : {"hold_last", "local_feedback"}) {
    try {
      options(std::string("fallback: ") + mode);
      ADD_FAILURE() << mode << " with hold_timeout_s 0 accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("actuator: fallback"), std::string::npos) << what;
      EXPECT_NE(what.find("hold_timeout_s 0"), std::string::npos) << what;
      EXPECT_NE(what.find("never engage"), std::string::npos) << what;
    }
  }
  try {
    options("fallback: pray");
    ADD_FAILURE() << "unknown fallback accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'pray'"), std::string::npos) << e.what();
  }
  ActuatorOutputOptions no_gain = options("hold_timeout_s: 1\nfallback: local_feedback");
  EXPECT_THROW(ActuatorOutput{no_gain}, std::invalid_argument);
}

TEST(ActuatorOutput, AnOperatingPointIsTheDefaultSafeCommandAndTheLocalFeedbacksCentre) {
  const Eigen::VectorXd u_op = Eigen::VectorXd::Constant(1, 1.5);
  const YamlReader none = YamlReader::fromString("hold_timeout_s: 0.5", "actuator");
  EXPECT_EQ(parseActuatorOutputOptions(none, 1, u_op).safe_command, u_op);
  const YamlReader given = YamlReader::fromString("safe_command: [0.25]", "actuator");
  EXPECT_EQ(parseActuatorOutputOptions(given, 1, u_op).safe_command(0), 0.25);  // as written
  try {  // u_op outside the limits cannot be the safe command
    parseActuatorOutputOptions(YamlReader::fromString("u_max: [1.0]", "actuator"), 1, u_op);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("operating_point.u"), std::string::npos) << e.what();
  }
  // local_feedback: u = u_op − K_fb (X − X_op), clipped.
  ActuatorOutputOptions o = localFeedback();
  o.state_op = Eigen::Vector2d(0.5, -1.0);
  o.u_op = u_op;
  ActuatorOutput out(o);
  out.decide(applied(1.0, 1), 0.0);
  const Eigen::VectorXd x = Eigen::Vector2d(0.75, -1.5);
  const OutputDecision d = out.decide(applied(1.0, 5, true), 0.5, &x);
  EXPECT_EQ(d.source, OutputSource::kLocalFeedback);
  EXPECT_DOUBLE_EQ(d.u(0), 1.5 - (2.0 * 0.25 + 1.0 * -0.5));
  const Eigen::VectorXd at_op = o.state_op;
  EXPECT_DOUBLE_EQ(out.decide(applied(1.0, 6, true), 0.6, &at_op).u(0), 1.5);
  o.state_op = Eigen::Vector3d(0.5, -1.0, 0.0);  // not on K_fb's state
  EXPECT_THROW(ActuatorOutput bad(o), std::invalid_argument);
}

TEST(ActuatorOutput, RefusesBadLimits) {
  EXPECT_THROW(options("u_min: [1]\nu_max: [1]"), ConfigError);
  EXPECT_THROW(options("u_min: [0, 1]"), ConfigError);
  EXPECT_THROW(options("hold_timeout_s: -1"), ConfigError);
  EXPECT_THROW(options("u_max: [1]\nsafe_command: [2]"), ConfigError);
}

}  // namespace
}  // namespace ncs
