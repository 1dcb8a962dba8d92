#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/loop/measurement_filter.h"

namespace ncs {
namespace {

TEST(MeasurementFilter, OnlyNewerMeasurementsOfTheCurrentSessionPass) {
  MeasurementFilter f(2);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(f.offer(7, -4, x), MeasurementVerdict::kNewSession);
  EXPECT_EQ(f.offer(7, -3, x), MeasurementVerdict::kAccepted);
  EXPECT_EQ(f.offer(7, -3, x), MeasurementVerdict::kDuplicate);
  EXPECT_EQ(f.offer(7, -5, x), MeasurementVerdict::kOlder);
  EXPECT_EQ(f.offer(7, -1, x), MeasurementVerdict::kAccepted);  // a lost one in between is fine
  EXPECT_EQ(f.offer(7, 0, Eigen::VectorXd::Zero(3)), MeasurementVerdict::kMalformed);
  Eigen::VectorXd bad = x;
  bad(1) = std::nan("");
  EXPECT_EQ(f.offer(7, 0, bad), MeasurementVerdict::kMalformed);
  EXPECT_EQ(f.count(MeasurementVerdict::kAccepted), 2u);
  EXPECT_EQ(f.count(MeasurementVerdict::kMalformed), 2u);
}

TEST(MeasurementFilter, APlantRestartStartsOverAndRetiresTheOldSession) {
  MeasurementFilter f(1);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  f.offer(1, 50, x);
  // The restarted plant counts from its warm-up again: lower k, but a new session.
  EXPECT_EQ(f.offer(2, -4, x), MeasurementVerdict::kNewSession);
  EXPECT_EQ(f.currentSession(), 2u);
  EXPECT_EQ(f.offer(1, 51, x), MeasurementVerdict::kStaleSession);  // late pre-restart sample
  EXPECT_EQ(f.offer(2, -3, x), MeasurementVerdict::kAccepted);
}

TEST(MeasurementFilter, ImplausibleStampsAreRefusedBeforeTheSessionLogic) {
  MeasurementFilter f(1);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(f.offer(1, 0, x), MeasurementVerdict::kNewSession);
  // A foreign session with a bad stamp neither starts a session nor retires the running one.
  EXPECT_EQ(f.offer(9, 1, x, StampVerdict::kZero), MeasurementVerdict::kZeroStamp);
  EXPECT_EQ(f.offer(9, 1, x, StampVerdict::kFuture), MeasurementVerdict::kFutureStamp);
  EXPECT_EQ(f.offer(9, 1, x, StampVerdict::kPast), MeasurementVerdict::kPastStamp);
  EXPECT_EQ(f.offer(1, 1, x, StampVerdict::kPast), MeasurementVerdict::kPastStamp);
  EXPECT_EQ(f.currentSession(), 1u);
  EXPECT_EQ(f.offer(1, 1, x),
            MeasurementVerdict::kAccepted);  // k = 1 was not taken by the refused ones
  Eigen::VectorXd bad = x;
  bad(0) = INFINITY;
  EXPECT_EQ(f.offer(9, 2, bad, StampVerdict::kZero),
            MeasurementVerdict::kMalformed);  // malformed first
  EXPECT_EQ(f.count(MeasurementVerdict::kZeroStamp), 1u);
  EXPECT_EQ(f.count(MeasurementVerdict::kFutureStamp), 1u);
  EXPECT_EQ(f.count(MeasurementVerdict::kPastStamp), 2u);
  EXPECT_STREQ(toString(MeasurementVerdict::kFutureStamp), "future_stamp");
}

TEST(StampCheck, ZeroFarFutureFarPastAndNaNAreImplausible) {
  const double now = 1.7e9;
  EXPECT_EQ(checkStamp(now, now), StampVerdict::kPlausible);
  EXPECT_EQ(checkStamp(now + 0.999, now), StampVerdict::kPlausible);
  EXPECT_EQ(checkStamp(now - 59.0, now), StampVerdict::kPlausible);
  EXPECT_EQ(checkStamp(0.0, now), StampVerdict::kZero);
  EXPECT_EQ(checkStamp(now + 1.001, now), StampVerdict::kFuture);
  EXPECT_EQ(checkStamp(now - 60.001, now), StampVerdict::kPast);
  EXPECT_NE(checkStamp(std::nan(""), now), StampVerdict::kPlausible);
  EXPECT_EQ(checkStamp(now + 5.0, now, StampLimits{10.0, 60.0}), StampVerdict::kPlausible);
  EXPECT_STREQ(toString(StampVerdict::kZero), "zero_stamp");
}
}  // namespace
}  // namespace ncs
