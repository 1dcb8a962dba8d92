/**
 * @file discretization.h
 * @brief Exact discretization of a continuous plant ẋ = A x + B u for the loop's sampling grid.
 *
 * The plant is sampled at t_k = t_0 + kT and the actuator applies U(k) at t_k + θT (actuator
 * phase θ ∈ [0, 1)), holding it until the next value: u(t) = U(k−1) on [t_k, t_k + θT) and U(k) on
 * [t_k + θT, t_k+1). Integrating exactly over one period gives
 *
 *   x(k+1) = Φ x(k) + Γ0 U(k) + Γ1 U(k−1),
 *   Φ = e^{AT},  Γ0 = ∫_0^{(1−θ)T} e^{As} ds B,  Γ1 = e^{A(1−θ)T} ∫_0^{θT} e^{As} ds B,
 *
 * and on the augmented state X(k) = [x(k); U(k−1)] the discrete pair of eq. (1)
 *
 *   X(k+1) = [[Φ, Γ1], [0, 0]] X(k) + [[Γ0], [I]] U(k).
 *
 * With θ = 0 this is the zero-order hold (Γ1 = 0, Γ0 = ∫_0^T e^{As} ds B) and needs no
 * augmentation. The integrals come from one matrix exponential of the block matrix
 * [[A, B], [0, 0]] (Van Loan), so no quadrature error enters.
 */
#pragma once

#include <Eigen/Dense>
#include <string>

namespace ncs {

/// Zero-order hold over an interval τ: x(τ) = Ad x(0) + Bd u for u constant on [0, τ).
struct ZohPair {
  Eigen::MatrixXd Ad;  ///< e^{Aτ}, n×n
  Eigen::MatrixXd Bd;  ///< ∫_0^τ e^{As} ds B, n×q
};

/// One period with the input switching from U(k−1) to U(k) at θT.
struct DelayedInputDiscretization {
  Eigen::MatrixXd Phi;     ///< e^{AT}, n×n
  Eigen::MatrixXd Gamma0;  ///< weight of U(k), n×q
  Eigen::MatrixXd Gamma1;  ///< weight of U(k−1), n×q (zero for θ = 0)
};

/**
 * @brief Checks a continuous pair: A n×n non-empty, B n×q with q ≥ 1, all finite.
 * @throws ConfigError naming @p where + ".A" / ".B", the value and the rule.
 */
void validateContinuousPair(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const std::string& where);

/**
 * @brief ZOH over @p tau_s seconds (≥ 0) by the block exponential exp([[A, B], [0, 0]] τ).
 * @throws ConfigError naming @p where for τ < 0 or not finite, or non-finite results.
 */
ZohPair zeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tau_s,
                      const std::string& where);

/**
 * @brief Φ, Γ0, Γ1 for period @p period_s (T > 0) and actuator phase @p theta ∈ [0, 1).
 * @throws ConfigError naming @p where for T ≤ 0 or θ outside [0, 1).
 */
DelayedInputDiscretization discretizeDelayedInput(const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& B, double period_s,
                                                  double theta, const std::string& where);

/// The augmented pair on X = [x; U(k−1)]: A_aug = [[Φ, Γ1], [0, 0]] and B_aug = [[Γ0], [I]].
struct AugmentedPair {
  Eigen::MatrixXd A;  ///< (n+q)×(n+q)
  Eigen::MatrixXd B;  ///< (n+q)×q
};
AugmentedPair augment(const DelayedInputDiscretization& d);

}  // namespace ncs
