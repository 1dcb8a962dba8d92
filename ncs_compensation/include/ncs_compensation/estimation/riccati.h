/**
 * @file lqr.h
 * @brief Discrete LQR gain, the start of the gain design (issue 16 item 5).
 *
 * For x(k+1) = A x(k) + B u(k), u = −K x, minimizing Σ x'Qx + u'Ru: X solves the discrete
 * algebraic Riccati equation X = Q + AᵀXA − AᵀXB(R + BᵀXB)⁻¹BᵀXA and K = (R + BᵀXB)⁻¹BᵀXA.
 */
#pragma once

#include <Eigen/Dense>

namespace ncs {

struct LqrResult {
  Eigen::MatrixXd K;  ///< q×n gain, u = −K x
  Eigen::MatrixXd X;  ///< the Riccati solution, n×n
  int iterations = 0;
};

/**
 * @brief Iterates the Riccati recursion from X = Q until the relative change is ≤ 1e-13.
 * @throws ConfigError for mismatched sizes, Q not symmetric PSD or R not symmetric PD, and when
 *         the recursion does not converge in 100000 steps (e.g. (A, B) not stabilizable)
 */
LqrResult discreteLqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R);

}  // namespace ncs
