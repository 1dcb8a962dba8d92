#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/model/predictor.h"

namespace ncs {
namespace {

PredictorOptions paperOptions(int horizon) {
  PredictorOptions o;
  o.A.resize(2, 2);
  o.A << 1.0013, 0.05, 0.05, 1.0013;
  o.B.resize(2, 1);
  o.B << 0.0013, 0.05;
  o.K.resize(1, 2);
  o.K << 10.3, 3.38;
  o.N = Eigen::MatrixXd::Ones(1, 1);
  o.horizon = horizon;
  return o;
}

Eigen::MatrixXd power(const Eigen::MatrixXd& m, int e) {
  Eigen::MatrixXd r = Eigen::MatrixXd::Identity(m.rows(), m.cols());
  for (int i = 0; i < e; ++i) r = r * m;
  return r;
}

// Eq. (8): from X(k-j), X̂(k+i|k-j) = (A-BK)^(i+j) X(k-j) and U = -K X̂ when h = 0.
TEST(Predictor, MatchesClosedFormOfEquationEightWithZeroSetpoint) {
  const int H = 6;
  Predictor predictor(paperOptions(H), "test");
  const auto& o = predictor.options();
  const Eigen::MatrixXd Acl = o.A - o.B * o.K;
  const SetpointSchedule zero;
  Eigen::VectorXd x(2);
  x << 0.7, -1.2;
  const int64_t s = 40;
  const Prediction p = predictor.predict(s, x, zero);
  ASSERT_EQ(p.u.cols(), H + 1);
  for (int j = 0; j <= 3; ++j) {        // measurement age j
    for (int i = 0; i + j <= H; ++i) {  // predicted instant k + i with k = s + j
      const Eigen::VectorXd closed = power(Acl, i + j) * x;
      EXPECT_LT((p.x.col(i + j) - closed).norm(), 1e-12 * (1 + closed.norm()));
      EXPECT_LT((p.u.col(i + j) + o.K * closed).norm(), 1e-11 * (1 + closed.norm()));
    }
  }
}

TEST(Predictor, UsesTheSetpointScheduleAtThePredictedInstant) {
  Predictor predictor(paperOptions(3), "test");
  const SetpointSchedule h({{10, Eigen::VectorXd::Constant(1, 2.0)}}, 1, "h");
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  const Prediction p = predictor.predict(8, x, h);  // t = 8, 9 before the step; 10, 11 after
  EXPECT_DOUBLE_EQ(p.u(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(p.u(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(p.u(0, 2), 2.0);  // N h - K * 0
  const auto& o = predictor.options();
  EXPECT_NEAR(p.u(0, 3), 2.0 - (o.K * (o.B * 2.0)).value(), 1e-14);
}

TEST(Predictor, AutoFeedforwardGivesUnitDcGain) {
  const PredictorOptions o = paperOptions(3);
  Eigen::MatrixXd C(1, 2);
  C << 0.5, 0.2;
  const Eigen::MatrixXd N = computeFeedforward(o.A, o.B, C, o.K, "ff");
  const Eigen::MatrixXd closed = Eigen::MatrixXd::Identity(2, 2) - o.A + o.B * o.K;
  const double dc_plain = (C * closed.inverse() * o.B).value();
  // The paper's plain h(k) (N = 1) settles y at about 0.054 for h = 1 (docs/design.md §1).
  EXPECT_NEAR(dc_plain, 0.054, 0.0005);
  EXPECT_NEAR((C * closed.inverse() * o.B * N).value(), 1.0, 1e-12);
}

TEST(Predictor, AutoFeedforwardRejectsAPoleAtOne) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(1, 1), B = Eigen::MatrixXd::Ones(1, 1),
                  C = Eigen::MatrixXd::Ones(1, 1), K = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_THROW(computeFeedforward(A, B, C, K, "controller.feedforward"), ConfigError);
}

TEST(Predictor, RejectsInconsistentDimensions) {
  PredictorOptions o = paperOptions(3);
  o.K = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_THROW(Predictor(o, "c"), ConfigError);
  o = paperOptions(-1);
  EXPECT_THROW(Predictor(o, "c"), ConfigError);
}

TEST(Predictor, HoldsATopicSetpointForEveryLaterInstant) {
  // The scenario steps to 2 at k = 10 and back to 0 at k = 20; a run-time value 0.5 held from
  // k = 12 replaces both the step in force and the later one (docs/lab_model.md).
  SetpointSchedule h({{10, Eigen::VectorXd::Constant(1, 2.0)}, {20, Eigen::VectorXd::Zero(1)}}, 1,
                     "h");
  h.holdFrom(12, Eigen::VectorXd::Constant(1, 0.5), "setpoint");
  EXPECT_EQ(h.at(11)(0), 2.0);
  for (int64_t k : {12, 19, 20, 1000}) EXPECT_EQ(h.at(k)(0), 0.5) << k;
  Predictor predictor(paperOptions(3), "test");
  const Prediction p = predictor.predict(11, Eigen::VectorXd::Zero(2), h);
  EXPECT_EQ(p.u(0, 0), 2.0);  // t = 11: the schedule
  const Prediction q = predictor.predict(18, Eigen::VectorXd::Zero(2), h);
  EXPECT_EQ(q.u(0, 0), 0.5);  // t = 18..21 all at the held value, across the schedule's step at 20
  const SetpointSchedule constant({{0, Eigen::VectorXd::Constant(1, 0.5)}}, 1, "c");
  EXPECT_EQ(q.u, predictor.predict(18, Eigen::VectorXd::Zero(2), constant).u);
  // A later value replaces it from its own index; with keep_earlier = false older holds go.
  h.holdFrom(15, Eigen::VectorXd::Constant(1, -1.0), "setpoint");
  EXPECT_EQ(h.at(14)(0), 0.5);
  EXPECT_EQ(h.at(15)(0), -1.0);
  h.holdFrom(16, Eigen::VectorXd::Constant(1, 3.0), "setpoint", false);
  EXPECT_EQ(h.at(14)(0), 2.0);  // the hold from 12 is forgotten: the schedule again
  EXPECT_EQ(h.at(16)(0), 3.0);
}

TEST(Predictor, RunTimeSetpointsAreCheckedByReason) {
  SetpointSchedule h({{0, Eigen::VectorXd::Constant(2, 1.0)}}, 2, "h");
  EXPECT_EQ(h.check(Eigen::VectorXd::Zero(2)), SetpointSchedule::ValueCheck::kOk);
  EXPECT_EQ(h.check(Eigen::VectorXd::Zero(1)), SetpointSchedule::ValueCheck::kWrongLength);
  EXPECT_EQ(h.check(Eigen::VectorXd()), SetpointSchedule::ValueCheck::kWrongLength);
  EXPECT_EQ(h.check(Eigen::Vector2d(1.0, std::nan(""))), SetpointSchedule::ValueCheck::kNonFinite);
  EXPECT_THROW(h.holdFrom(3, Eigen::VectorXd::Zero(3), "setpoint"), ConfigError);
  EXPECT_THROW(h.holdFrom(3, Eigen::Vector2d(1.0, INFINITY), "setpoint"), ConfigError);
  EXPECT_EQ(h.at(5), Eigen::VectorXd::Constant(2, 1.0));  // a refused value changes nothing
}

}  // namespace
}  // namespace ncs
