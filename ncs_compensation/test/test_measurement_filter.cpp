#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/measurement_filter.h"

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

}  // namespace
}  // namespace ncs
