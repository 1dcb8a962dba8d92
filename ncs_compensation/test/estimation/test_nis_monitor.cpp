// The NIS health test: the chi-square quantile, the 99 % band of a window's mean, a right model
// leaving it in about 1 % of the windows and noise levels half the truth leaving it always.
#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/chi_square.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/estimation/nis_monitor.h"
#include "ncs_compensation/model/process_noise.h"

namespace ncs {
namespace {

TEST(NisMonitor, ChiSquareQuantileInvertsTheSurvivalFunction) {
  // dof 2: Pr{χ² ≤ x} = 1 − exp(−x/2), x = −2 ln(1 − p).
  for (double p : {0.005, 0.5, 0.995}) {
    EXPECT_NEAR(chiSquareQuantile(p, 2.0), -2.0 * std::log(1.0 - p), 1e-9) << p;
  }
  EXPECT_NEAR(chiSquareQuantile(0.995, 1.0), 7.879438576622, 1e-8);  // tables
  for (double dof : {3.0, 300.0}) {
    const double x = chiSquareQuantile(0.005, dof);
    EXPECT_NEAR(chiSquareSurvival(x, dof), 0.995, 1e-10) << dof;
  }
  EXPECT_THROW(chiSquareQuantile(1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(chiSquareQuantile(0.5, 0.0), std::invalid_argument);
}

TEST(NisMonitor, TheBandHoldsTheMeanOfARightModelAndNotOfOneWithHalfTheNoise) {
  const int p = 3;
  const int64_t window = 100;
  NisMonitor right(p, window, "nis_window"), wrong(p, window, "nis_window");
  EXPECT_NEAR(right.lower(), chiSquareQuantile(0.005, 300.0) / 100.0, 1e-12);
  EXPECT_LT(right.lower(), 3.0);
  EXPECT_GT(right.upper(), 3.0);
  int right_out = 0, wrong_out = 0, windows = 0;
  for (int64_t k = 0; k < 400000; ++k) {
    const Eigen::VectorXd z = standardNormal(21, static_cast<uint64_t>(k), p);
    right.add(z.squaredNorm());
    // The filter assumes half the real standard deviation: NIS 4 times too large.
    wrong.add(4.0 * z.squaredNorm());
    EXPECT_TRUE(right.full() == (k + 1 >= window));
    if ((k + 1) % window == 0) {  // disjoint windows: independent trials
      ++windows;
      right_out += right.inBand() ? 0 : 1;
      wrong_out += wrong.inBand() ? 0 : 1;
    }
  }
  // Binomial(4000, 0.01): mean 40, sd 6.3.
  EXPECT_GT(right_out, 15) << windows;
  EXPECT_LT(right_out, 65) << windows;
  EXPECT_EQ(wrong_out, windows);
}

TEST(NisMonitor, TheMeanIsOverTheLastWindowAndABadWindowIsRefused) {
  NisMonitor m(1, 4, "w");
  EXPECT_TRUE(m.inBand());
  EXPECT_EQ(m.mean(), 0.0);
  for (double v : {100.0, 100.0, 1.0, 2.0, 3.0, 4.0, 5.0}) m.add(v);
  EXPECT_DOUBLE_EQ(m.mean(), 3.5);
  EXPECT_THROW(NisMonitor(1, 0, "sensor: nis_window"), ConfigError);
  EXPECT_THROW(NisMonitor(0, 10, "sensor: nis_window"), ConfigError);
}

}  // namespace
}  // namespace ncs
