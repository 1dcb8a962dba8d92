// The estimator on the sampling grid: the first sample updates from the prior at rest, a sample
// without a measurement only predicts (and gives no estimate), every other one predicts with the
// applied u(k-1) and updates; the NIS test sees the updates only.
#include <gtest/gtest.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/estimation/sample_estimator.h"

namespace ncs {
namespace {

KalmanModel model() {
  KalmanModel m;
  m.A.resize(2, 2);
  m.A << 1.0, 0.1, 0.0, 1.0;
  m.B.resize(2, 1);
  m.B << 0.005, 0.1;
  m.C = Eigen::RowVector2d(1.0, 0.0);  // position only
  m.W = Eigen::Vector2d(1e-6, 1e-4).asDiagonal();
  m.V = Eigen::MatrixXd::Constant(1, 1, 1e-4);
  return m;
}

TEST(SampleEstimator, PredictsWithTheAppliedInputAndUpdatesWhenMeasured) {
  SampleEstimator e(model(), 3, "estimator", "nis_window");
  SteadyStateKalman reference(model(), "reference");
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 0.02);
  // The first sample: no u_prev, an update from x̂ = 0.
  EstimatorSample s = e.sample(nullptr, &y0);
  const Innovation first = reference.update(y0);
  ASSERT_TRUE(s.estimate);
  EXPECT_EQ(*s.estimate, reference.estimate());
  EXPECT_EQ(s.innovation.nu, first.nu);
  // A stale input: only the prediction, no estimate for k.
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.5);
  s = e.sample(&u, nullptr);
  reference.predict(u);
  EXPECT_FALSE(s.estimate);
  EXPECT_EQ(e.filter().estimate(), reference.estimate());
  // The next measured sample: prediction, then update.
  const Eigen::VectorXd y2 = Eigen::VectorXd::Constant(1, 0.03);
  s = e.sample(&u, &y2);
  reference.predict(u);
  const Innovation second = reference.update(y2);
  ASSERT_TRUE(s.estimate);
  EXPECT_EQ(*s.estimate, reference.estimate());
  EXPECT_DOUBLE_EQ(s.innovation.nis, second.nis);
  EXPECT_EQ(e.updates(), 2);
  EXPECT_EQ(e.predictionsOnly(), 1);
  EXPECT_DOUBLE_EQ(e.nis().mean(), 0.5 * (first.nis + second.nis));
  EXPECT_FALSE(e.nis().full());
}

// With an operating point the filter runs on the deviations: a run at (x_op, u_op) is the run at
// zero shifted by x_op, its innovations and NIS the same.
TEST(SampleEstimator, AtAnOperatingPointTheRunIsTheRunAtZeroShifted) {
  SampleEstimator at_zero(model(), 3, "estimator", "nis_window");
  SampleEstimator shifted(model(), 3, "estimator", "nis_window");
  const Eigen::Vector2d x_op(0.5, 0.0);
  const Eigen::VectorXd u_op = Eigen::VectorXd::Constant(1, 2.35);
  shifted.setOperatingPoint(x_op, u_op);
  const Eigen::VectorXd y_op = model().C * x_op;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.1 * k);
    const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 0.01 * k * k);
    const Eigen::VectorXd u_phys = u + u_op, y_phys = y + y_op;
    const bool measured = k % 3 != 1;
    const EstimatorSample a = at_zero.sample(k ? &u : nullptr, measured ? &y : nullptr);
    const EstimatorSample b = shifted.sample(k ? &u_phys : nullptr, measured ? &y_phys : nullptr);
    ASSERT_EQ(a.estimate.has_value(), b.estimate.has_value()) << k;
    if (!a.estimate) continue;
    EXPECT_LT((*b.estimate - (*a.estimate + x_op)).norm(), 1e-12) << k;
    EXPECT_NEAR(a.innovation.nis, b.innovation.nis, 1e-9) << k;
  }
  EXPECT_EQ(shifted.updates(), at_zero.updates());
}

TEST(SampleEstimator, RefusalsNameTheFilterOrTheWindow) {
  KalmanModel bad = model();
  bad.C = Eigen::RowVector2d(0.0, 1.0);  // velocity only: the position is not detectable
  try {
    SampleEstimator e(bad, 100, "scenario: estimator", "~nis_window");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("scenario: estimator"), std::string::npos);
  }
  try {
    SampleEstimator e(model(), 0, "scenario: estimator", "param /sensor/nis_window");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("param /sensor/nis_window: value 0"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace ncs
