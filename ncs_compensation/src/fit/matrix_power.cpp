#include "ncs_compensation/fit/matrix_power.h"

namespace ncs {

Eigen::MatrixXd matrixPower(const Eigen::MatrixXd& P, int64_t g) {
  Eigen::MatrixXd result = Eigen::MatrixXd::Identity(P.rows(), P.cols());
  Eigen::MatrixXd base = P;
  for (; g > 0; g >>= 1) {
    if (g & 1) result = result * base;
    if (g > 1) base = base * base;
  }
  return result;
}

// The block form makes a gap of any length cost O(log g) products.
Eigen::MatrixXd powerAdjoint(const Eigen::MatrixXd& P, const Eigen::MatrixXd& W, int64_t g) {
  if (g == 1) return W;
  const Eigen::Index n = P.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = P.transpose();
  M.bottomRightCorner(n, n) = P.transpose();
  M.topRightCorner(n, n) = W;
  return matrixPower(M, g).topRightCorner(n, n);
}

}  // namespace ncs
