#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "ncs_compensation/loop/actuator_buffer.h"

namespace ncs {
namespace {

ControlPacket packet(int64_t s, int H, double base) {
  ControlPacket p;
  p.source_k = s;
  p.u.resize(1, H + 1);
  for (int j = 0; j <= H; ++j) p.u(0, j) = base + j;  // U(s+j|s) = base + j
  return p;
}

size_t idx(DropReason r) {
  return static_cast<size_t>(r);
}

TEST(ActuatorBuffer, AppliesTheEntryForTheCurrentInstant) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kCompensated);
  ASSERT_TRUE(buffer.accept(packet(10, 3, 100.0), 11).accepted);
  for (int64_t k = 11; k <= 13; ++k) {
    const AppliedControl a = buffer.apply(k);
    EXPECT_EQ(a.age, k - 10);
    EXPECT_EQ(a.source_k, 10);
    EXPECT_DOUBLE_EQ(a.u(0), 100.0 + (k - 10));
    EXPECT_FALSE(a.held);
  }
}

TEST(ActuatorBuffer, NewestSourceIndexWinsAndRefusalsAreCountedByReason) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kCompensated);
  EXPECT_TRUE(buffer.accept(packet(5, 3, 0.0), 6).accepted);
  EXPECT_TRUE(buffer.accept(packet(6, 3, 10.0), 6).accepted);
  AcceptResult r = buffer.accept(packet(4, 3, 20.0), 6);  // reordered, older
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, DropReason::kOlder);
  r = buffer.accept(packet(6, 3, 30.0), 6);  // duplicate
  EXPECT_EQ(r.reason, DropReason::kDuplicate);
  ControlPacket bad = packet(7, 3, 0.0);
  bad.u(0, 2) = std::nan("");
  EXPECT_EQ(buffer.accept(bad, 8).reason, DropReason::kMalformed);
  EXPECT_EQ(buffer.accept(packet(7, 2, 0.0), 8).reason, DropReason::kMalformed);  // H+1 = 3 columns
  EXPECT_EQ(buffer.accept(packet(9, 3, 0.0), 8).reason, DropReason::kFuture);
  buffer.setPlantSession(77);
  ControlPacket other = packet(8, 3, 0.0);
  other.plant_session = 76;
  EXPECT_EQ(buffer.accept(other, 8).reason, DropReason::kStaleSession);

  const ActuatorCounters& c = buffer.counters();
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.dropped[idx(DropReason::kOlder)], 1u);
  EXPECT_EQ(c.dropped[idx(DropReason::kDuplicate)], 1u);
  EXPECT_EQ(c.dropped[idx(DropReason::kMalformed)], 2u);
  EXPECT_EQ(c.dropped[idx(DropReason::kFuture)], 1u);
  EXPECT_EQ(c.dropped[idx(DropReason::kStaleSession)], 1u);
  EXPECT_EQ(c.droppedTotal(), 6u);
  EXPECT_DOUBLE_EQ(buffer.apply(6).u(0), 10.0);  // the packet from s = 6 is the one kept
}

TEST(ActuatorBuffer, HoldsTheLastValueWhenTheNetworkCollapses) {
  ActuatorBuffer buffer(1, 2, ActuatorMode::kCompensated);
  buffer.accept(packet(0, 2, 1.0), 0);
  EXPECT_DOUBLE_EQ(buffer.apply(0).u(0), 1.0);
  EXPECT_DOUBLE_EQ(buffer.apply(1).u(0), 2.0);
  EXPECT_DOUBLE_EQ(buffer.apply(2).u(0), 3.0);  // U(s+H|s), the last in the buffer
  for (int64_t k = 3; k < 6; ++k) {
    const AppliedControl a = buffer.apply(k);
    EXPECT_TRUE(a.held);
    EXPECT_EQ(a.age, k);
    EXPECT_DOUBLE_EQ(a.u(0), 3.0);  // §3.3: keep using the latest available action
  }
  EXPECT_EQ(buffer.counters().held, 3u);
  buffer.accept(packet(5, 2, 50.0), 6);  // recovery with a fresh packet
  const AppliedControl a = buffer.apply(6);
  EXPECT_FALSE(a.held);
  EXPECT_DOUBLE_EQ(a.u(0), 51.0);
}

TEST(ActuatorBuffer, UncompensatedAppliesTheFirstEntryWhateverTheAge) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kUncompensated);
  buffer.accept(packet(4, 3, 7.0), 6);
  for (int64_t k = 6; k < 12; ++k) {
    const AppliedControl a = buffer.apply(k);
    EXPECT_DOUBLE_EQ(a.u(0), 7.0);
    EXPECT_FALSE(a.held);
    EXPECT_EQ(a.age, k - 4);
  }
}

TEST(ActuatorBuffer, WithoutAnyPacketItHoldsZeroAndFlagsIt) {
  ActuatorBuffer buffer(2, 3, ActuatorMode::kCompensated);
  const AppliedControl a = buffer.apply(0);
  EXPECT_TRUE(a.held);
  EXPECT_EQ(a.age, -1);
  EXPECT_EQ(a.u, Eigen::VectorXd::Zero(2));
}

}  // namespace
}  // namespace ncs

namespace ncs {
namespace {

TEST(ActuatorBuffer, APlantRestartForgetsThePacketButKeepsCounting) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kCompensated);
  buffer.setPlantSession(1);
  ControlPacket p = packet(10, 3, 5.0);
  p.plant_session = 1;
  buffer.accept(p, 10);
  EXPECT_DOUBLE_EQ(buffer.apply(10).u(0), 5.0);
  buffer.resetForPlantSession(2);
  EXPECT_FALSE(buffer.hasPacket());
  const AppliedControl a = buffer.apply(-4);
  EXPECT_TRUE(a.held);
  EXPECT_DOUBLE_EQ(a.u(0), 0.0);  // the new run starts at rest, not with the old value
  EXPECT_EQ(buffer.accept(p, 11).reason, DropReason::kStaleSession);
  EXPECT_EQ(buffer.counters().accepted, 1u);
  EXPECT_EQ(buffer.counters().applied, 2u);
}

TEST(ActuatorBuffer, BumplessStartOutputsTheRestValueUntilTheFirstPacket) {
  ActuatorBuffer b(1, 3, ActuatorMode::kCompensated);
  b.setRestValue(Eigen::VectorXd::Constant(1, 2.5));  // the scenario's u_op
  EXPECT_EQ(b.lastApplied()(0), 2.5);
  AppliedControl a = b.apply(0);
  EXPECT_TRUE(a.held);
  EXPECT_EQ(a.u(0), 2.5);
  ASSERT_TRUE(b.accept(packet(0, 3, 7.0), 1).accepted);
  EXPECT_EQ(b.apply(1).u(0), 8.0);
  // A restarted plant starts at rest again: u_op until its first packet.
  b.resetForPlantSession(2);
  EXPECT_EQ(b.apply(2).u(0), 2.5);
  EXPECT_THROW(b.setRestValue(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(b.setRestValue(Eigen::VectorXd::Constant(1, NAN)), std::invalid_argument);
}

TEST(ActuatorBuffer, ImplausibleStampsAreRefusedByReasonWhateverElseThePacketIs) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kCompensated);
  ASSERT_TRUE(buffer.accept(packet(5, 3, 0.0), 6).accepted);
  const StampVerdict bad[] = {StampVerdict::kZero, StampVerdict::kFuture, StampVerdict::kPast};
  for (StampVerdict s : bad) {
    ControlPacket p = packet(6, 3, 1.0);  // newer, well formed: only its stamp is wrong
    p.stamp = s;
    EXPECT_FALSE(buffer.accept(p, 6).accepted) << toString(s);
  }
  ControlPacket nan_and_zero = packet(6, 3, 1.0);
  nan_and_zero.u(0, 0) = std::nan("");
  nan_and_zero.stamp = StampVerdict::kZero;
  EXPECT_EQ(buffer.accept(nan_and_zero, 6).reason, DropReason::kMalformed);  // malformed first
  const ActuatorCounters& c = buffer.counters();
  EXPECT_EQ(c.dropped[idx(DropReason::kZeroStamp)], 1u);
  EXPECT_EQ(c.dropped[idx(DropReason::kFutureStamp)], 1u);
  EXPECT_EQ(c.dropped[idx(DropReason::kPastStamp)], 1u);
  EXPECT_EQ(buffer.packet().source_k, 5);  // the loop state is untouched
  EXPECT_TRUE(buffer.accept(packet(6, 3, 1.0), 6).accepted);
  EXPECT_STREQ(toString(DropReason::kPastStamp), "past_stamp");
}
TEST(ActuatorBuffer, AnAgeBeyondInt64IsHeldNotOverflowed) {
  ActuatorBuffer buffer(1, 3, ActuatorMode::kCompensated);
  ASSERT_TRUE(buffer.accept(packet(std::numeric_limits<int64_t>::min(), 3, 0.0), 5).accepted);
  const AppliedControl a = buffer.apply(5);
  EXPECT_TRUE(a.held);
  EXPECT_EQ(a.age, std::numeric_limits<int64_t>::max());
  EXPECT_DOUBLE_EQ(a.u(0), 0.0);
}

}  // namespace
}  // namespace ncs
