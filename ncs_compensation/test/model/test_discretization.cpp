#include <gtest/gtest.h>

#include <functional>
#include <iostream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/model/discretization.h"
#include "ncs_compensation/model/plant_model.h"

namespace ncs {
namespace {

Eigen::MatrixXd mat(int rows, int cols, std::initializer_list<double> v) {
  Eigen::MatrixXd m(rows, cols);
  auto it = v.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = *it++;
  return m;
}

/// Classic RK4 of ẋ = A x + B u over [0, τ] in @p steps steps, u constant.
Eigen::VectorXd rk4(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::VectorXd x,
                    const Eigen::VectorXd& u, double tau, int steps) {
  const double h = tau / steps;
  const auto f = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd { return A * z + B * u; };
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd k1 = f(x), k2 = f(x + h / 2 * k1), k3 = f(x + h / 2 * k2),
                          k4 = f(x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

// A 3-state, 2-input plant with an unstable, an oscillating and a fast mode.
const Eigen::MatrixXd kA = mat(3, 3, {0.3, 1.0, 0.0, -2.0, -0.4, 0.5, 0.1, 0.0, -3.0});
const Eigen::MatrixXd kB = mat(3, 2, {0.0, 1.0, 1.0, 0.0, 0.5, -0.7});

TEST(Discretization, DoubleIntegratorClosedForms) {
  const Eigen::MatrixXd A = mat(2, 2, {0, 1, 0, 0}), B = mat(2, 1, {0, 1});
  const double T = 0.5, theta = 0.3, late = (1 - theta) * T, early = theta * T;
  const ZohPair z = zeroOrderHold(A, B, T, "test");
  EXPECT_LE((z.Ad - mat(2, 2, {1, T, 0, 1})).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((z.Bd - mat(2, 1, {T * T / 2, T})).cwiseAbs().maxCoeff(), 1e-15);
  const DelayedInputDiscretization d = discretizeDelayedInput(A, B, T, theta, "test");
  EXPECT_LE((d.Phi - mat(2, 2, {1, T, 0, 1})).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((d.Gamma0 - mat(2, 1, {late * late / 2, late})).cwiseAbs().maxCoeff(), 1e-15);
  // U(k−1) for θT, then carried over (1−θ)T: position gains early²/2 + early·late.
  EXPECT_LE((d.Gamma1 - mat(2, 1, {early * early / 2 + early * late, early})).cwiseAbs().maxCoeff(),
            1e-15);
  // The two inputs share the period: together they are the plain ZOH.
  EXPECT_LE((d.Gamma0 + d.Gamma1 - z.Bd).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Discretization, MatchesAFineStepIntegrationWithinOneNanoUnit) {
  const Eigen::VectorXd x0 = mat(3, 1, {0.7, -1.2, 2.0}), u_prev = mat(2, 1, {1.5, -0.4}),
                        u = mat(2, 1, {-2.0, 0.8});
  for (double T : {0.02, 0.5}) {
    for (double theta : {0.0, 0.25, 0.5, 0.9}) {
      const DelayedInputDiscretization d = discretizeDelayedInput(kA, kB, T, theta, "test");
      const Eigen::VectorXd exact = d.Phi * x0 + d.Gamma0 * u + d.Gamma1 * u_prev;
      const Eigen::VectorXd mid = rk4(kA, kB, x0, u_prev, theta * T, 20000);
      const Eigen::VectorXd fine = rk4(kA, kB, mid, u, (1 - theta) * T, 20000);
      const double error = (exact - fine).cwiseAbs().maxCoeff();
      EXPECT_LE(error, 1e-9) << "T=" << T << " theta=" << theta;
      std::cout << "discretization vs RK4: T=" << T << " theta=" << theta << " max error " << error
                << "\n";
      // The augmented pair carries the same step and remembers U(k).
      const AugmentedPair a = augment(d);
      Eigen::VectorXd X(5);
      X << x0, u_prev;
      const Eigen::VectorXd next = a.A * X + a.B * u;
      EXPECT_LE((next.head(3) - fine).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_EQ(Eigen::VectorXd(next.tail(2)), u);
    }
  }
}

TEST(Discretization, PhaseZeroIsTheZeroOrderHold) {
  const DelayedInputDiscretization d = discretizeDelayedInput(kA, kB, 0.1, 0.0, "test");
  const ZohPair z = zeroOrderHold(kA, kB, 0.1, "test");
  EXPECT_EQ(d.Gamma1, Eigen::MatrixXd::Zero(3, 2));
  EXPECT_LE((d.Gamma0 - z.Bd).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((d.Phi - z.Ad).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Discretization, ContinuousPlantModelIntegratesTheDelayedInput) {
  // The simulated plant's own integration (two pieces) equals the augmented model's step.
  const double T = 0.5, theta = 0.5;
  const AugmentedPair a = augment(discretizeDelayedInput(kA, kB, T, theta, "test"));
  PlantMatrices m{a.A,
                  a.B,
                  Eigen::MatrixXd::Identity(1, 5),
                  Eigen::MatrixXd::Zero(5, 1),
                  Eigen::MatrixXd::Zero(1, 5),
                  Eigen::MatrixXd::Zero(1, 2)};
  UncertaintyOptions zero;
  zero.kind = UncertaintyKind::kZero;
  const PlantModel plant(m, Uncertainty(zero, 1, 1, "test"), ContinuousPlant{kA, kB, T, theta});
  Eigen::VectorXd X(5);
  X << 0.7, -1.2, 2.0, 1.5, -0.4;
  const Eigen::VectorXd u = mat(2, 1, {-2.0, 0.8});
  const Eigen::VectorXd next = plant.step(X, u, 0);
  EXPECT_LE((next - (a.A * X + a.B * u)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd fine =
      rk4(kA, kB, rk4(kA, kB, X.head(3), X.tail(2), theta * T, 20000), u, (1 - theta) * T, 20000);
  EXPECT_LE((next.head(3) - fine).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Discretization, RefusesBadInput) {
  EXPECT_THROW(discretizeDelayedInput(kA, kB, 0.0, 0.5, "t"), ConfigError);
  EXPECT_THROW(discretizeDelayedInput(kA, kB, 0.1, 1.0, "t"), ConfigError);
  EXPECT_THROW(discretizeDelayedInput(kA, kB, 0.1, -0.1, "t"), ConfigError);
  EXPECT_THROW(zeroOrderHold(kA, kB, -1.0, "t"), ConfigError);
  EXPECT_THROW(validateContinuousPair(mat(2, 3, {0, 0, 0, 0, 0, 0}), kB, "t"), ConfigError);
  EXPECT_THROW(validateContinuousPair(kA, mat(2, 1, {0, 1}), "t"), ConfigError);
  EXPECT_THROW(zeroOrderHold(kA * 1e300, kB, 1e10, "t"),
               ConfigError);  // inf norm, refused up front
  try {
    zeroOrderHold(Eigen::MatrixXd::Identity(3, 3) * 1e3, kB, 10.0,
                  "plant.continuous");  // e^{10000}
    ADD_FAILURE() << "overflow accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.continuous"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ncs
