/**
 * @file chi_square.h
 * @brief Pearson chi-square tests, the chi-square distribution's tail, and the two-sided normal
 *        quantile of the fit's intervals.
 *
 * Used by the delay monitor's change test (docs/monitor.md), by the unit tests of the delay proxy
 * (realized Markov transitions against the configured matrix, i.i.d. table frequencies) and by the
 * ROS-level tests on logged ground truth. The p-value comes from the regularized incomplete gamma
 * function: Pr{χ²_ν ≥ x} = Q(ν/2, x/2).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace ncs {

/// Regularized lower incomplete gamma P(a, x) = γ(a, x)/Γ(a), a > 0, x ≥ 0 (relative error ~1e-14).
double regularizedGammaP(double a, double x);
/// Regularized upper incomplete gamma Q(a, x) = 1 − P(a, x), computed without cancellation.
double regularizedGammaQ(double a, double x);
/// Survival function of the chi-square distribution: Pr{χ²_dof ≥ statistic}, dof > 0.
double chiSquareSurvival(double statistic, double dof);
/// x with Pr{χ²_dof ≤ x} = @p probability (0 < probability < 1, dof > 0), by bisection on
/// chiSquareSurvival() to 1e-12 relative.
/// @throws std::invalid_argument outside that range (a caller's bug, not a user's input)
double chiSquareQuantile(double probability, double dof);

/// Outcome of a Pearson test.
struct ChiSquareResult {
  double statistic = 0.0;  ///< Σ (O − E)² / E over the cells with positive probability
  int dof = 0;             ///< degrees of freedom (positive cells − 1, summed over rows)
  double p_value = 1.0;    ///< Pr{χ²_dof ≥ statistic}; 0 when an impossible cell was observed
  double min_expected =
      0.0;  ///< smallest expected count E of a tested cell (approximation needs ≳ 5)
  uint64_t impossible = 0;  ///< observations in cells of probability 0 (structural zeros)
};

/**
 * @brief Goodness of fit of category counts to a distribution.
 * @param observed    counts per category (≥ 0)
 * @param probabilities the hypothesized distribution, same size
 * @throws std::invalid_argument on size mismatch or negative counts
 */
ChiSquareResult chiSquareGoodnessOfFit(const Eigen::VectorXd& observed,
                                       const Eigen::VectorXd& probabilities);

/**
 * @brief Test of realized transition counts against a transition matrix (eq. (6) for the age
 * chain): one goodness-of-fit per visited row, statistics and degrees of freedom added.
 * @param counts counts(i, j) = number of observed transitions i → j
 * @param P      hypothesized row-stochastic matrix, same shape
 * @throws std::invalid_argument on shape mismatch or negative counts
 */
ChiSquareResult chiSquareTransitions(const Eigen::MatrixXd& counts, const Eigen::MatrixXd& P);

/// counts(i, j) of consecutive pairs (path[t], path[t+1]) of state indices in 0..states−1.
/// @throws std::invalid_argument for an index outside that range
Eigen::MatrixXd transitionCounts(const std::vector<int>& path, int states);

/// Two-sided standard normal quantile z with P(|Z| <= z) = @p confidence (the fit's Wald
/// intervals, docs/fit.md).
double normalQuantileTwoSided(double confidence);

}  // namespace ncs
