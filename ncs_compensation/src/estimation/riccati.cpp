#include "ncs_compensation/estimation/riccati.h"

#include <cmath>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

RiccatiSolution solveDiscreteRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                     const RiccatiNames& names) {
  const Eigen::Index n = A.rows(), q = B.cols();
  if (A.cols() != n || B.rows() != n) {
    throw ConfigError(names.problem + " plant", shapeString(A) + " and " + shapeString(B),
                      "need A n x n and B n x q");
  }
  if (Q.rows() != n)
    throw ConfigError(names.Q, shapeString(Q), "must be n x n with n = " + std::to_string(n));
  if (R.rows() != q)
    throw ConfigError(names.R, shapeString(R), "must be q x q with q = " + std::to_string(q));
  requireSymmetricSemidefinite(Q, names.Q, false);
  requireSymmetricSemidefinite(R, names.R, true);
  RiccatiSolution out;
  Eigen::MatrixXd X = Q;
  for (out.iterations = 1; out.iterations <= 100000; ++out.iterations) {
    const Eigen::MatrixXd K = (R + B.transpose() * X * B).ldlt().solve(B.transpose() * X * A);
    Eigen::MatrixXd next = Q + A.transpose() * X * (A - B * K);
    next = 0.5 * (next + next.transpose());
    const double change = (next - X).norm();
    X = next;
    const double size = X.norm();
    // An unstabilizable mode grows X geometrically: stop before norms overflow to inf.
    if (!std::isfinite(change) || !std::isfinite(size) || size > 1e150) break;
    if (change <= 1e-13 * std::max(1.0, size)) {
      out.X = X;
      return out;
    }
  }
  throw ConfigError(names.problem, "A = " + matrixString(A) + ", B = " + matrixString(B),
                    "the Riccati recursion did not converge in 100000 steps (" + names.rule + ")");
}

LqrResult discreteLqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                      const Eigen::MatrixXd& R) {
  RiccatiNames names;
  names.problem = "LQR";
  names.Q = "--Q";
  names.R = "--R";
  const RiccatiSolution s = solveDiscreteRiccati(A, B, Q, R, names);
  LqrResult out;
  out.X = s.X;
  out.iterations = s.iterations;
  out.K = (R + B.transpose() * s.X * B).ldlt().solve(B.transpose() * s.X * A);
  return out;
}

}  // namespace ncs
