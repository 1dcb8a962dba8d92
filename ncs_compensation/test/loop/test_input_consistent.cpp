#include <gtest/gtest.h>

#include <stdexcept>

#include "ncs_compensation/loop/actuator_buffer.h"

namespace ncs {
namespace {

// Scalar plant x+ = a x + b u with gain k: the correction of one wrong input at age 1 is
// −k b (u_real − U), at age 2 it is −k a b (u_real − U).
constexpr double kA = 1.2, kB = 0.5, kK = 0.8;

ConsistentModel scalarModel() {
  ConsistentModel m;
  m.A = Eigen::MatrixXd::Constant(1, 1, kA);
  m.B = Eigen::MatrixXd::Constant(1, 1, kB);
  m.K = Eigen::MatrixXd::Constant(1, 1, kK);
  return m;
}

ControlPacket packet(int64_t s, int H, double base) {
  ControlPacket p;
  p.source_k = s;
  p.u.resize(1, H + 1);
  for (int j = 0; j <= H; ++j) p.u(0, j) = base + j;  // U(s+j|s) = base + j
  return p;
}

TEST(ConsistentActuator, AppliesThePacketBitForBitWhileTheInputsAreItsOwn) {
  ActuatorBuffer consistent(1, 3, ActuatorMode::kConsistent, scalarModel());
  ActuatorBuffer compensated(1, 3, ActuatorMode::kCompensated);
  for (auto* b : {&consistent, &compensated})
    ASSERT_TRUE(b->accept(packet(10, 3, 0.3), 10).accepted);
  for (int64_t k = 10; k <= 13; ++k) {
    const AppliedControl c = consistent.apply(k), p = compensated.apply(k);
    EXPECT_EQ(c.u(0), p.u(0)) << "k = " << k;  // exact: the difference stays 0
    EXPECT_EQ(c.age, p.age);
  }
  // Every input since s = 10 was applied by this buffer.
  EXPECT_EQ(consistent.counters().unknown_inputs, 0u);
}

TEST(ConsistentActuator, CorrectsForTheInputsReallyApplied) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kConsistent, scalarModel());
  ASSERT_TRUE(buffer.accept(packet(10, 3, 0.0), 10).accepted);
  EXPECT_EQ(buffer.apply(10).u(0), 0.0);  // U(10|10)
  EXPECT_EQ(buffer.apply(11).u(0), 1.0);  // U(11|10)
  // Packet 11 planned U(11|11) = 5, but 1.0 was applied at 11.
  ASSERT_TRUE(buffer.accept(packet(11, 3, 5.0), 12).accepted);
  const double du = 1.0 - 5.0;
  const AppliedControl a12 = buffer.apply(12);
  EXPECT_NEAR(a12.u(0), 6.0 - kK * kB * du, 1e-15);
  // At 13 the wrong input of 11 has been propagated once more, plus 12's own deviation.
  const double du12 = a12.u(0) - 6.0;
  const AppliedControl a13 = buffer.apply(13);
  EXPECT_NEAR(a13.u(0), 7.0 - kK * (kA * kB * du + kB * du12), 1e-14);
  EXPECT_EQ(a13.age, 2);
  EXPECT_FALSE(a13.held);
}

TEST(ConsistentActuator, CountsInputsItDidNotApplyAndHoldsBeyondTheHorizon) {
  ActuatorBuffer buffer(1, 2, ActuatorMode::kConsistent, scalarModel());
  ASSERT_TRUE(buffer.accept(packet(5, 2, 1.0), 7).accepted);
  // First apply at 7: inputs of 5 and 6 are unknown, the packet's own are assumed.
  EXPECT_EQ(buffer.apply(7).u(0), 3.0);
  EXPECT_EQ(buffer.counters().unknown_inputs, 2u);
  const AppliedControl held = buffer.apply(8);  // age 3 > H = 2
  EXPECT_TRUE(held.held);
  EXPECT_EQ(held.u(0), 3.0);
  // A plant restart forgets the inputs: packet 9's correction cannot use 8's.
  buffer.resetForPlantSession(7);
  ControlPacket p = packet(9, 2, 0.0);
  p.plant_session = 7;
  ASSERT_TRUE(buffer.accept(p, 10).accepted);
  EXPECT_EQ(buffer.apply(10).u(0), 1.0);
  EXPECT_EQ(buffer.counters().unknown_inputs, 3u);
}

TEST(ConsistentActuator, IntegratesWhatThePlantGotNotWhatTheBufferChose) {
  // The output stage clipped instant 10's value from 0.0 to -0.25: the correction at 11 must
  // use -0.25; the compensated mode ignores the record.
  ActuatorBuffer consistent(1, 3, ActuatorMode::kConsistent, scalarModel());
  ActuatorBuffer compensated(1, 3, ActuatorMode::kCompensated);
  for (ActuatorBuffer* b : {&consistent, &compensated}) {
    ASSERT_TRUE(b->accept(packet(10, 3, 0.0), 10).accepted);
    EXPECT_EQ(b->apply(10).u(0), 0.0);
    b->recordOutput(10, Eigen::VectorXd::Constant(1, -0.25));
  }
  EXPECT_NEAR(consistent.apply(11).u(0), 1.0 - kK * kB * (-0.25 - 0.0), 1e-15);
  EXPECT_EQ(compensated.apply(11).u(0), 1.0);
  // A value of the wrong size is not recorded (the output stage never makes one; no crash).
  consistent.recordOutput(12, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(consistent.counters().unknown_inputs, 0u);
}

TEST(ConsistentActuator, NeedsAModelThatFitsTheBuffer) {
  EXPECT_THROW(ActuatorBuffer(1, 3, ActuatorMode::kConsistent), std::invalid_argument);
  ConsistentModel two_inputs = scalarModel();
  two_inputs.B = Eigen::MatrixXd::Ones(1, 2);
  two_inputs.K = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THROW(ActuatorBuffer(1, 3, ActuatorMode::kConsistent, two_inputs), std::invalid_argument);
  ConsistentModel bad_k = scalarModel();
  bad_k.K = Eigen::MatrixXd::Ones(1, 2);
  EXPECT_THROW(InputConsistentCorrection(bad_k, 3), std::invalid_argument);
  EXPECT_STREQ(toString(ActuatorMode::kConsistent), "consistent");
}

}  // namespace
}  // namespace ncs
