#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "ncs_compensation/common/chi_square.h"

namespace ncs {
namespace {

/// Q(n, x) for integer n in closed form: e^{-x} Σ_{j<n} x^j / j!.
double gammaQInteger(int n, double x) {
  double term = 1.0, sum = 1.0;
  for (int j = 1; j < n; ++j) {
    term *= x / j;
    sum += term;
  }
  return std::exp(-x) * sum;
}

TEST(ChiSquare, IncompleteGammaMatchesClosedForms) {
  for (double x : {0.01, 0.5, 1.0, 3.7, 10.0, 40.0}) {
    EXPECT_NEAR(regularizedGammaP(1.0, x), 1.0 - std::exp(-x), 1e-14) << x;
    EXPECT_NEAR(regularizedGammaQ(0.5, x), std::erfc(std::sqrt(x)), 1e-13) << x;
    for (int n : {2, 5, 30}) {
      const double q = gammaQInteger(n, x);
      EXPECT_NEAR(regularizedGammaQ(n, x), q, 1e-13 * std::max(1.0, q)) << n << " " << x;
      EXPECT_NEAR(regularizedGammaP(n, x) + regularizedGammaQ(n, x), 1.0, 1e-14);
    }
  }
  EXPECT_EQ(regularizedGammaP(3.0, 0.0), 0.0);
  EXPECT_EQ(regularizedGammaQ(3.0, 0.0), 1.0);
  EXPECT_THROW(regularizedGammaP(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(regularizedGammaQ(1.0, -1.0), std::invalid_argument);
}

TEST(ChiSquare, SurvivalAtTabulatedQuantiles) {
  // Quantiles of the chi-square distribution (scipy.stats.chi2.isf, 17 digits).
  EXPECT_NEAR(chiSquareSurvival(3.8414588206941285, 1), 0.05, 1e-12);
  EXPECT_NEAR(chiSquareSurvival(5.991464547107983, 2), 0.05, 1e-12);
  EXPECT_NEAR(chiSquareSurvival(7.814727903251178, 3), 0.05, 1e-12);
  EXPECT_NEAR(chiSquareSurvival(18.30703805327515, 10), 0.05, 1e-12);
  // 99.9% quantile with 4 dof, and the median of 1 dof.
  EXPECT_NEAR(chiSquareSurvival(18.466826952903173, 4), 0.001, 1e-13);
  EXPECT_NEAR(chiSquareSurvival(0.4549364231195724, 1), 0.5, 1e-12);
  EXPECT_EQ(chiSquareSurvival(0.0, 3), 1.0);
  EXPECT_THROW(chiSquareSurvival(1.0, 0), std::invalid_argument);
}

TEST(ChiSquare, GoodnessOfFitComputesPearsonStatistic) {
  // 100 throws: observed (30, 50, 20) against (0.25, 0.5, 0.25):
  // (30-25)²/25 + 0 + (20-25)²/25 = 2, dof 2, p = e^{-1}.
  Eigen::VectorXd observed(3), p(3);
  observed << 30, 50, 20;
  p << 0.25, 0.5, 0.25;
  const ChiSquareResult r = chiSquareGoodnessOfFit(observed, p);
  EXPECT_DOUBLE_EQ(r.statistic, 2.0);
  EXPECT_EQ(r.dof, 2);
  EXPECT_NEAR(r.p_value, std::exp(-1.0), 1e-14);
  EXPECT_DOUBLE_EQ(r.min_expected, 25.0);
  EXPECT_EQ(r.impossible, 0u);
}

TEST(ChiSquare, ObservedStructuralZeroRefutesTheHypothesis) {
  Eigen::VectorXd observed(3), p(3);
  observed << 10, 10, 1;
  p << 0.5, 0.5, 0.0;
  const ChiSquareResult r = chiSquareGoodnessOfFit(observed, p);
  EXPECT_EQ(r.impossible, 1u);
  EXPECT_EQ(r.p_value, 0.0);
  EXPECT_TRUE(std::isinf(r.statistic));
}

TEST(ChiSquare, TransitionTestAddsRowsAndSkipsUnvisitedOnes) {
  Eigen::MatrixXd P(3, 3), counts(3, 3);
  P << 0.4, 0.6, 0.0, 0.2, 0.3, 0.5, 0.2, 0.3, 0.5;
  // Row 0: (40, 60) exactly expected; row 1: (30, 20, 50) vs (20, 30, 50) → 5 + 10/3; row 2
  // unvisited.
  counts << 40, 60, 0, 30, 20, 50, 0, 0, 0;
  const ChiSquareResult r = chiSquareTransitions(counts, P);
  EXPECT_NEAR(r.statistic, 5.0 + 100.0 / 30.0, 1e-12);
  EXPECT_EQ(r.dof, 1 + 2);
  EXPECT_NEAR(r.p_value, chiSquareSurvival(5.0 + 100.0 / 30.0, 3), 1e-15);
  EXPECT_LT(r.p_value, 0.05);
  EXPECT_THROW(chiSquareTransitions(Eigen::MatrixXd::Zero(2, 2), P), std::invalid_argument);
}

TEST(ChiSquare, CountsTransitionsOfAPath) {
  const Eigen::MatrixXd c = transitionCounts({0, 1, 1, 2, 0, 1}, 3);
  EXPECT_EQ(c(0, 1), 2.0);
  EXPECT_EQ(c(1, 1), 1.0);
  EXPECT_EQ(c(1, 2), 1.0);
  EXPECT_EQ(c(2, 0), 1.0);
  EXPECT_EQ(c.sum(), 5.0);
  EXPECT_THROW(transitionCounts({0, 3}, 3), std::invalid_argument);
}

}  // namespace
}  // namespace ncs
