/**
 * @file matrix_power.h
 * @brief Powers of a transition matrix and their adjoint: the gap likelihood of the fit, where a
 *        transition observed over g samples has probability (P^g)(i, j) (docs/fit.md "Model").
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace ncs {

/// P^g by repeated squaring (O(log g) products); g >= 0, P^0 = I.
Eigen::MatrixXd matrixPower(const Eigen::MatrixXd& P, int64_t g);

/**
 * @brief The gradient of sum_ij W_ij (P^g)_ij with respect to P: sum_{t<g} (P^t)^T W (P^{g-1-t})^T,
 *        computed as the upper-right block of [[P^T, W], [0, P^T]]^g; g >= 1.
 */
Eigen::MatrixXd powerAdjoint(const Eigen::MatrixXd& P, const Eigen::MatrixXd& W, int64_t g);

}  // namespace ncs
