// Discrete LQR against the closed-form scalar Riccati solution and the Riccati residual.
#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/estimation/riccati.h"

namespace ncs {
namespace {

TEST(Lqr, ScalarCaseMatchesTheClosedForm) {
  // b²X² + (r − a²r − qb²)X − qr = 0, X > 0; K = abX / (r + b²X).
  for (double a : {0.5, 1.0, 1.3, -2.0}) {
    const double b = 0.7, q = 2.0, r = 0.5;
    const double c = r - a * a * r - q * b * b;
    const double X = (-c + std::sqrt(c * c + 4.0 * b * b * q * r)) / (2.0 * b * b);
    const LqrResult lqr =
        discreteLqr(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                    Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    EXPECT_NEAR(lqr.X(0, 0), X, 1e-9 * X) << "a = " << a;
    EXPECT_NEAR(lqr.K(0, 0), a * b * X / (r + b * b * X), 1e-9) << "a = " << a;
    EXPECT_LT(std::abs(a - b * lqr.K(0, 0)), 1.0);
  }
}

TEST(Lqr, PaperPlantGainSolvesTheRiccatiEquationAndStabilizes) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1.0013, 0.05, 0.05, 1.0013;
  B << 0.0013, 0.05;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Identity(1, 1);
  const LqrResult lqr = discreteLqr(A, B, Q, R);
  const Eigen::MatrixXd& X = lqr.X;
  const Eigen::MatrixXd residual =
      Q + A.transpose() * X * A -
      A.transpose() * X * B * (R + B.transpose() * X * B).inverse() * B.transpose() * X * A - X;
  EXPECT_LT(residual.norm(), 1e-9 * X.norm());
  EXPECT_LT(spectralRadius(A - B * lqr.K), 1.0);
}

TEST(Lqr, BadInputIsRefused) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THROW(discreteLqr(A, B, Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Ones(1, 1)),
               ConfigError);
  EXPECT_THROW(discreteLqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(1, 1)),
               ConfigError);
  // Not stabilizable: the second mode (eigenvalue 2) is not reached by B.
  Eigen::MatrixXd U(2, 2), b(2, 1);
  U << 2.0, 0.0, 0.0, 0.5;
  b << 0.0, 1.0;
  EXPECT_THROW(discreteLqr(U, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(1, 1)),
               ConfigError);
}

}  // namespace
}  // namespace ncs
