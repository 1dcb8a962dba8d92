/**
 * @file chain_estimate.h
 * @brief The live estimate of the age chain P^r (eq. (6)) from a window's one-step counts, and
 *        the likelihood-ratio test of the window against the configured chain.
 *
 * Estimate: on complete data (one-step pairs only, no prior) the maximum-likelihood estimate of
 * the fit (markov_fit.h, structure "age": P(i, j) = 0 for states[j] > states[i] + 1) is the
 * row-normalized count matrix, P̂(i, j) = C(i, j) / n_i, n_i = Σ_j C(i, j); this is it, in closed
 * form, so the monitor needs no solver. The intervals are the fit's: Wald P̂ ± z·SE with the
 * multinomial SE = sqrt(P̂(1 − P̂)/n_i) (what the fit's inverse observed information reduces to on
 * complete data), clipped to [0, 1]; an allowed entry never seen gets the Clopper–Pearson bound
 * [0, 1 − (a/2)^(1/n_i)]; structural zeros [0, 0]; a row never left is uniform over its allowed
 * entries with intervals [0, 1].
 *
 * Test: G = 2 Σ_ij C(i, j) log(P̂(i, j) / P0(i, j)), the log-likelihood ratio of the window's
 * MLE against the configured P0. Under P0 and for many transitions it is χ² with
 * ν = Σ_{rows with n_i > 0} (#{j : P0(i, j) > 0} − 1) degrees of freedom; a pair P0 forbids makes
 * G infinite (an "impossible" transition: certainly another chain). The monitor alarms when
 * Pr{χ²_ν ≥ G} < α, α the false-alarm probability per test.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace ncs {

struct ChainEstimate {
  std::vector<int64_t> states;
  Eigen::MatrixXd P;                   ///< rows stochastic, structural zeros exactly 0
  Eigen::MatrixXd ci_lower, ci_upper;  ///< two-sided intervals at the given confidence
  Eigen::VectorXd outgoing;            ///< n_i, transitions out of each state
  Eigen::VectorXd stationary;          ///< of P (MarkovChain::stationary)
  std::vector<int64_t> unobserved_rows;
  int64_t transitions = 0;  ///< Σ n_i
};

/**
 * @brief P̂ and its intervals from one-step counts (see the file comment).
 * @throws std::invalid_argument for shapes that differ, negative counts, or counts in structural
 * zeros
 */
ChainEstimate estimateAgeChain(const std::vector<int64_t>& states, const Eigen::MatrixXd& counts,
                               double confidence);

struct ChangeTest {
  double statistic = 0.0;  ///< G (+inf with an impossible pair)
  int dof = 0;             ///< ν
  double p_value = 1.0;    ///< Pr{χ²_ν ≥ G}; 1 when ν = 0, 0 when impossible
  int64_t impossible = 0;  ///< pairs in entries where P0 = 0
  bool alarm = false;      ///< p_value < alpha
};

/**
 * @brief The likelihood-ratio test of @p counts against @p P0 at false-alarm probability @p alpha.
 * @throws std::invalid_argument for shapes that differ or alpha outside (0, 1)
 */
ChangeTest likelihoodRatioTest(const Eigen::MatrixXd& counts, const Eigen::MatrixXd& P0,
                               double alpha);

/// The x with Pr{χ²_ν ≥ x} = @p alpha (bisection on chiSquareSurvival of common/chi_square.h),
/// alpha in (0, 1).
double chiSquareThreshold(double alpha, double dof);

}  // namespace ncs
