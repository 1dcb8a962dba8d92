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
