#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/evaluation/metrics.h"

namespace ncs {
namespace {

/// A result whose output follows @p y with set-point 1 on [0, 10) and 0 on [10, 20).
LoopResult synthetic(const std::vector<double>& y) {
  LoopResult r;
  for (size_t k = 0; k < y.size(); ++k) {
    StepRecord row;
    row.k = static_cast<int64_t>(k);
    row.setpoint = Eigen::VectorXd::Constant(1, k < 10 ? 1.0 : 0.0);
    row.y = Eigen::VectorXd::Constant(1, y[k]);
    row.age = static_cast<int64_t>(k % 4);
    row.held = k == 3;
    r.rows.push_back(row);
  }
  return r;
}

TEST(Metrics, StepFiguresOnAKnownResponse) {
  //                       0    1    2    3    4     5     6    7    8    9
  std::vector<double> y = {0.0, 0.5, 1.3, 0.9, 1.05, 1.01, 1.0, 1.0, 1.0, 1.0,
                           // 10   11    12    13   14   15   16   17   18   19
                           1.0, 0.2, -0.1, 0.03, 0.0, 0.0, 0.0, 0.0, 0.0, 0.01};
  const RunMetrics m = computeMetrics(synthetic(y));
  ASSERT_EQ(m.steps.size(), 2u);
  const StepMetrics& up = m.steps[0];
  EXPECT_EQ(up.start_k, 0);
  EXPECT_EQ(up.end_k, 10);
  EXPECT_DOUBLE_EQ(up.change, 1.0);
  EXPECT_NEAR(up.overshoot_pct, 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(up.settling_steps, 5.0);  // |e| <= 0.02 from k = 5 on
  EXPECT_NEAR(up.iae, 1.0 + 0.5 + 0.3 + 0.1 + 0.05 + 0.01, 1e-12);
  EXPECT_NEAR(up.steady_state_error, 0.0, 1e-12);
  const StepMetrics& down = m.steps[1];
  EXPECT_NEAR(down.overshoot_pct, 10.0, 1e-12);        // undershoot below 0 on the way down
  EXPECT_DOUBLE_EQ(down.settling_steps, 4.0);          // from k = 14 (0.03 at k = 13 is outside)
  EXPECT_NEAR(down.steady_state_error, -0.01, 1e-12);  // last sample (10 % of 10)
  EXPECT_NEAR(m.overshoot_pct, 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.settling_steps, 5.0);
  EXPECT_NEAR(m.iae, up.iae + down.iae, 1e-12);
  EXPECT_EQ(m.max_age, 3);
  EXPECT_EQ(m.held_steps, 1);
}

TEST(Metrics, NeverSettlingIsNaNNotAFakeNumber) {
  std::vector<double> y(20, 0.5);
  const RunMetrics m = computeMetrics(synthetic(y));
  EXPECT_TRUE(std::isnan(m.steps[0].settling_steps));
  EXPECT_TRUE(std::isnan(m.settling_steps));
  EXPECT_DOUBLE_EQ(m.steps[0].overshoot_pct, 0.0);
}

}  // namespace
}  // namespace ncs
