/**
 * @file riccati.h
 * @brief The discrete algebraic Riccati equation, solved once for the LQR gain (issue 16 item 5)
 *        and, by duality, for the steady-state Kalman gain (issue 26).
 *
 * X = Q + AᵀXA − AᵀXB(R + BᵀXB)⁻¹BᵀXA. For x(k+1) = A x(k) + B u(k), u = −K x, minimizing
 * Σ x'Qx + u'Ru: K = (R + BᵀXB)⁻¹BᵀXA. The Kalman filter's prediction covariance P solves the
 * same equation for (Aᵀ, Cᵀ, W, V) (estimation/steady_state_kalman.h).
 */
#pragma once

#include <Eigen/Dense>
#include <string>

namespace ncs {

/// Names of the inputs in a refusal of solveDiscreteRiccati(): the caller's keys or options.
struct RiccatiNames {
  std::string problem = "Riccati";  ///< what is solved ("LQR", "Kalman filter of ...")
  std::string Q = "Q";              ///< the state weight (LQR) or process covariance (Kalman)
  std::string R = "R";              ///< the input weight (LQR) or measurement covariance (Kalman)
  std::string rule = "(A, B) must be stabilizable and (A, Q) detectable";  ///< non-convergence
};

struct RiccatiSolution {
  Eigen::MatrixXd X;  ///< the stabilizing solution, n×n, symmetric
  int iterations = 0;
};

/**
 * @brief Iterates the Riccati recursion from X = Q until the relative change is ≤ 1e-13.
 * @throws ConfigError naming @p names for mismatched sizes, Q not symmetric PSD or R not
 *         symmetric PD, and when the recursion does not converge in 100000 steps
 */
RiccatiSolution solveDiscreteRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                     const RiccatiNames& names);

struct LqrResult {
  Eigen::MatrixXd K;  ///< q×n gain, u = −K x
  Eigen::MatrixXd X;  ///< the Riccati solution, n×n
  int iterations = 0;
};

/**
 * @brief The discrete LQR gain from solveDiscreteRiccati() (refusals name --Q and --R, the
 *        design_gain options).
 * @throws ConfigError for mismatched sizes, Q not symmetric PSD or R not symmetric PD, and when
 *         the recursion does not converge in 100000 steps (e.g. (A, B) not stabilizable)
 */
LqrResult discreteLqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R);

}  // namespace ncs
