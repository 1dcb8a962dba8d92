#include <gtest/gtest.h>

#include <iostream>

#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_plant/cartpole.h"

namespace ncs {
namespace {

TEST(CartPole, Rk4ConservesEnergyWithoutForce) {
  const CartPoleParams p;
  Eigen::Vector4d x(0.0, 0.3, 0.2, -0.5);
  const double e0 = cartPoleEnergy(p, x);
  for (int i = 0; i < 5000; ++i) x = cartPoleRk4(p, x, 0.0, 1e-3);  // 5 s at 1 kHz, large swings
  EXPECT_NEAR(cartPoleEnergy(p, x), e0, 1e-7 * std::abs(e0));
}

TEST(CartPole, ForceDoesTheWorkOfTheEnergyChange) {
  const CartPoleParams p;
  Eigen::Vector4d x(0.0, 0.1, 0.0, 0.0);
  const double e0 = cartPoleEnergy(p, x), F = 2.0;
  double work = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector4d next = cartPoleRk4(p, x, F, 1e-3);
    work += F * (next(0) - x(0));
    x = next;
  }
  EXPECT_NEAR(cartPoleEnergy(p, x) - e0, work, 1e-6);
}

TEST(CartPole, LinearizationMatchesFiniteDifferences) {
  const CartPoleParams p;
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  cartPoleLinearization(p, &A, &B);
  const double h = 1e-6;
  for (int j = 0; j < 4; ++j) {
    Eigen::Vector4d dx = Eigen::Vector4d::Zero();
    dx(j) = h;
    const Eigen::Vector4d col =
        (cartPoleDerivative(p, dx, 0) - cartPoleDerivative(p, -dx, 0)) / (2 * h);
    EXPECT_LT((col - A.col(j)).norm(), 1e-7) << "column " << j;
  }
  const Eigen::Vector4d b = (cartPoleDerivative(p, Eigen::Vector4d::Zero(), h) -
                             cartPoleDerivative(p, Eigen::Vector4d::Zero(), -h)) /
                            (2 * h);
  EXPECT_LT((b - B).norm(), 1e-7);
}

TEST(CartPole, ZeroOrderHoldOfADoubleIntegrator) {
  Eigen::MatrixXd A(2, 2), B(2, 1), Ad, Bd;
  A << 0, 1, 0, 0;
  B << 0, 1;
  zeroOrderHold(A, B, 0.1, &Ad, &Bd);
  EXPECT_NEAR(Ad(0, 1), 0.1, 1e-15);
  EXPECT_NEAR(Bd(0), 0.005, 1e-15);
  EXPECT_NEAR(Bd(1), 0.1, 1e-15);
}

/// Discrete LQR gain by iterating the Riccati equation to convergence.
Eigen::MatrixXd dlqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R) {
  Eigen::MatrixXd P = Q;
  for (int i = 0; i < 100000; ++i) {
    const Eigen::MatrixXd K = (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
    const Eigen::MatrixXd next = Q + A.transpose() * P * (A - B * K);
    if ((next - P).norm() < 1e-12 * P.norm()) break;
    P = next;
  }
  return (R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
}

// The example scenario's plant and gain are this computation's (printed, rounded to 10
// significant digits in ncs_compensation/config/cartpole_scenario.yaml): ZOH of the upright
// linearization for its T, and the LQR gain for Q = diag(1, 10, 1, 1), R = 1.
TEST(CartPole, ExampleScenarioIsTheDiscretizedLinearization) {
  const Scenario s = loadScenario(NCS_CARTPOLE_SCENARIO);
  const CartPoleParams p;
  Eigen::Matrix4d A;
  Eigen::Vector4d B;
  cartPoleLinearization(p, &A, &B);
  Eigen::MatrixXd Ad, Bd;
  zeroOrderHold(A, B, s.sampling_period_s, &Ad, &Bd);
  const Eigen::Vector4d q(1.0, 10.0, 1.0, 1.0);
  const Eigen::MatrixXd K = dlqr(Ad, Bd, q.asDiagonal(), Eigen::MatrixXd::Constant(1, 1, 1.0));
  const Eigen::IOFormat row(10, 0, ", ", ", ", "[", "]", "[", "]");
  std::cout << "T = " << s.sampling_period_s << " s\nA: " << Ad.format(row)
            << "\nB: " << Bd.format(row) << "\nK: " << K.format(row) << "\n";
  EXPECT_LT((s.plant.A - Ad).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((s.plant.B - Bd).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((s.K - K).cwiseAbs().maxCoeff(), 1e-6 * K.cwiseAbs().maxCoeff());
  // The nominal closed loop without delay is stable.
  EXPECT_LT((Ad - Bd * K).eigenvalues().cwiseAbs().maxCoeff(), 1.0);
}

}  // namespace
}  // namespace ncs
