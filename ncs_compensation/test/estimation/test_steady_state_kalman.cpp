// The steady-state Kalman filter: its gain against the filter's own covariance recursion, its
// estimate error covariance on a simulated noisy plant against the Riccati solution, the known
// delayed input of an augmented model, and every refusal.
#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/estimation/riccati.h"
#include "ncs_compensation/estimation/steady_state_kalman.h"
#include "ncs_compensation/model/process_noise.h"

namespace ncs {
namespace {

// A cart with an unstable pendulum-like mode, T = 0.05: positions 0 and 1 measured (p = 2 of 3).
KalmanModel unstableModel() {
  KalmanModel m;
  m.A.resize(3, 3);
  m.A << 1.0, 0.05, 0.0, 0.0, 1.0, 0.0, 0.02, 0.0, 1.08;
  m.B.resize(3, 1);
  m.B << 0.00125, 0.05, -0.03;
  m.C.resize(2, 3);
  m.C << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0;
  m.W = Eigen::Vector3d(1e-6, 4e-4, 1e-5).asDiagonal();
  m.V = Eigen::Vector2d(4e-6, 1e-4).asDiagonal();
  m.W(0, 2) = m.W(2, 0) = 1e-6;
  return m;
}

// A stabilizing state feedback for the simulated loops (the LQR of the same Riccati solver).
Eigen::MatrixXd feedback(const KalmanModel& m) {
  return discreteLqr(m.A, m.B, Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(1, 1)).K;
}

std::string refusal(const KalmanModel& m) {
  try {
    SteadyStateKalman filter(m, "scenario.yaml: estimator");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SteadyStateKalman, GainIsTheLimitOfTheFilterCovarianceRecursion) {
  const KalmanModel m = unstableModel();
  const SteadyStateKalman filter(m, "test");
  // The time-varying filter in its update/predict form, from P = I: a different recursion from
  // the Riccati solver's (the dual LQR form), with the same fixed point.
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(3, 3), L;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::MatrixXd S = m.C * P * m.C.transpose() + m.V;
    L = P * m.C.transpose() * S.inverse();
    const Eigen::MatrixXd posterior = (Eigen::MatrixXd::Identity(3, 3) - L * m.C) * P;
    P = m.A * posterior * m.A.transpose() + m.W;
  }
  EXPECT_LT((filter.gain() - L).norm(), 1e-9 * L.norm());
  EXPECT_LT((filter.predictedCovariance() - P).norm(), 1e-9 * P.norm());
  const Eigen::MatrixXd residual =
      m.A * filter.filteredCovariance() * m.A.transpose() + m.W - filter.predictedCovariance();
  EXPECT_LT(residual.norm(), 1e-9 * P.norm());
  EXPECT_LT(filter.errorRadius(), 1.0);
  EXPECT_NEAR(filter.errorRadius(), spectralRadius(filter.errorTransition()), 1e-15);
  EXPECT_TRUE(filter.innovationCovariance().isApprox(m.C * P * m.C.transpose() + m.V, 1e-9));
}

TEST(SteadyStateKalman, ScalarGainMatchesTheClosedForm) {
  // P = a²Pr/(P + r) + w  ⇒  P² + (r − a²r − w)P − wr = 0.
  for (double a : {0.5, 1.0, 1.5}) {
    const double w = 0.3, r = 2.0;
    const double b = r - a * a * r - w;
    const double P = (-b + std::sqrt(b * b + 4.0 * w * r)) / 2.0;
    KalmanModel m;
    m.A = Eigen::MatrixXd::Constant(1, 1, a);
    m.B = Eigen::MatrixXd::Ones(1, 1);
    m.C = Eigen::MatrixXd::Ones(1, 1);
    m.W = Eigen::MatrixXd::Constant(1, 1, w);
    m.V = Eigen::MatrixXd::Constant(1, 1, r);
    const SteadyStateKalman filter(m, "test");
    EXPECT_NEAR(filter.predictedCovariance()(0, 0), P, 1e-9 * P) << "a = " << a;
    EXPECT_NEAR(filter.gain()(0, 0), P / (P + r), 1e-9) << "a = " << a;
  }
}

TEST(SteadyStateKalman, EstimateErrorCovarianceOnANoisyPlantIsTheRiccatiSolution) {
  const KalmanModel m = unstableModel();
  SteadyStateKalman filter(m, "test");
  const ProcessNoise w = ProcessNoise::fromCovariance(m.W, 5, "W");
  const ProcessNoise v = ProcessNoise::fromCovariance(m.V, 6, "V");
  // The plant runs in closed loop with an LQR feedback on the estimate and a dither.
  const Eigen::MatrixXd K = feedback(m);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  const int steps = 200000, skip = 1000;
  for (int k = 0; k < steps; ++k) {
    filter.update(m.C * x + v.at(k, 2));
    const Eigen::Vector3d e = x - filter.estimate();
    if (k >= skip) second += e * e.transpose();
    const Eigen::VectorXd u =
        Eigen::VectorXd::Constant(1, std::sin(0.01 * k)) - K * filter.estimate();
    x = m.A * x + m.B * u + w.at(k, 3);
    filter.predict(u);
  }
  second /= static_cast<double>(steps - skip);
  const Eigen::MatrixXd& sigma = filter.filteredCovariance();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(second(i, i), sigma(i, i), 0.06 * sigma(i, i)) << "state " << i;
  }
  EXPECT_LT((second - sigma).norm(), 0.06 * sigma.norm());
}

TEST(SteadyStateKalman, InnovationsAreWhiteWithCovarianceSAndNisMeanP) {
  const KalmanModel m = unstableModel();
  SteadyStateKalman filter(m, "test");
  const ProcessNoise w = ProcessNoise::fromCovariance(m.W, 7, "W");
  const ProcessNoise v = ProcessNoise::fromCovariance(m.V, 8, "V");
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  const Eigen::MatrixXd K = feedback(m);
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  double nis_sum = 0.0;
  const int steps = 100000, skip = 1000;
  for (int k = 0; k < steps; ++k) {
    const Innovation in = filter.update(m.C * x + v.at(k, 2));
    if (k >= skip) {
      second += in.nu * in.nu.transpose();
      nis_sum += in.nis;
    }
    const Eigen::VectorXd u = -K * filter.estimate();
    x = m.A * x + m.B * u + w.at(k, 3);
    filter.predict(u);
  }
  const double count = steps - skip;
  second /= count;
  const Eigen::MatrixXd& S = filter.innovationCovariance();
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(second(i, i), S(i, i), 0.03 * S(i, i)) << i;
  // NIS is chi-square with p = 2 degrees of freedom: mean 2, sd of the mean sqrt(4 / count).
  EXPECT_NEAR(nis_sum / count, 2.0, 5.0 * std::sqrt(4.0 / count));
}

TEST(SteadyStateKalman, TheKnownDelayedInputOfAnAugmentedModelIsUsed) {
  // x(k+1) = A x + B u(k) + B_delayed u(k−1): without noise and from the true state the
  // estimate stays exact; from a wrong start its error decays like ((I − LC)A)^k.
  KalmanModel m = unstableModel();
  m.B_delayed.resize(3, 1);
  m.B_delayed << 0.0004, 0.02, -0.01;
  SteadyStateKalman exact(m, "test"), wrong(m, "test");
  Eigen::Vector3d x(0.1, -0.2, 0.05);
  Eigen::VectorXd u_prev = Eigen::VectorXd::Constant(1, 0.3);
  exact.reset(x, u_prev);
  wrong.reset(Eigen::Vector3d::Zero(), u_prev);
  Eigen::Vector3d e = x;
  for (int k = 0; k < 40; ++k) {
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, std::cos(0.3 * k));
    x = m.A * x + m.B * u + m.B_delayed * u_prev;
    u_prev = u;
    exact.predict(u);
    wrong.predict(u);
    exact.update(m.C * x);
    wrong.update(m.C * x);
    e = wrong.errorTransition() * e;
    EXPECT_LT((exact.estimate() - x).norm(), 1e-12) << "k = " << k;
    EXPECT_LT((x - wrong.estimate() - e).norm(), 1e-12) << "k = " << k;
  }
  EXPECT_THROW(exact.predict(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(exact.update(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(SteadyStateKalman, AnUndetectableModeIsRefusedWithTheRankAndTheEigenvalue) {
  KalmanModel m = unstableModel();
  // Only the velocity: the position's eigenvalue 1 is unmeasured and not stable.
  m.C = Eigen::RowVector3d(0.0, 1.0, 0.0);
  m.V = Eigen::MatrixXd::Constant(1, 1, 1e-4);
  const std::string what = refusal(m);
  EXPECT_NE(what.find("scenario.yaml: estimator"), std::string::npos) << what;
  EXPECT_NE(what.find("detectable"), std::string::npos) << what;
  EXPECT_NE(what.find("rank [lambda I - A; C] = 2 < n = 3"), std::string::npos) << what;
  EXPECT_NE(what.find("lambda = 1 "), std::string::npos) << what;
  // An unmeasured but stable mode is detectable: accepted.
  KalmanModel stable;
  stable.A = Eigen::Vector2d(0.5, 1.2).asDiagonal();
  stable.B = Eigen::MatrixXd::Ones(2, 1);
  stable.C = Eigen::RowVector2d(0.0, 1.0);
  stable.W = Eigen::MatrixXd::Identity(2, 2);
  stable.V = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_EQ(refusal(stable), "");
  stable.A(0, 0) = 1.2;
  stable.A(1, 1) = 0.5;
  EXPECT_NE(refusal(stable).find("lambda = 1.2 "), std::string::npos) << refusal(stable);
  // A complex pair on the unit circle, unmeasured: refused.
  KalmanModel rotation;
  rotation.A.resize(3, 3);
  rotation.A << 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.9;
  rotation.B = Eigen::MatrixXd::Ones(3, 1);
  rotation.C = Eigen::RowVector3d(0.0, 0.0, 1.0);
  rotation.W = Eigen::MatrixXd::Identity(3, 3);
  rotation.V = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_NE(refusal(rotation).find("rank [lambda I - A; C] = 2 < n = 3"), std::string::npos)
      << refusal(rotation);
}

TEST(SteadyStateKalman, WrongSizesAreRefused) {
  KalmanModel m = unstableModel();
  m.C = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_NE(refusal(m).find("estimator: C: value 2x2"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.W = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_NE(refusal(m).find("process covariance: value 2x2"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.V = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_NE(refusal(m).find("measurement covariance: value 3x3"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.B = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_NE(refusal(m).find("B: value 2x1"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.B_delayed = Eigen::MatrixXd::Ones(3, 2);
  EXPECT_NE(refusal(m).find("B_delayed: value 3x2"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.C = Eigen::MatrixXd(0, 3);
  EXPECT_NE(refusal(m).find("needs a measured entry"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.A(0, 1) = std::nan("");
  EXPECT_NE(refusal(m).find("finite"), std::string::npos) << refusal(m);
}

TEST(SteadyStateKalman, BadNoiseLevelsAreRefused) {
  EXPECT_TRUE(covarianceFromStd(Eigen::Vector2d(0.1, 2.0), "std")
                  .isApprox(Eigen::MatrixXd(Eigen::Vector2d(0.01, 4.0).asDiagonal()), 1e-15));
  for (double bad : {0.0, -1.0, std::nan(""), double(INFINITY)}) {
    try {
      covarianceFromStd(Eigen::Vector2d(0.1, bad), "estimator.measurement_std");
      ADD_FAILURE() << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("estimator.measurement_std[1]"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("finite and > 0"), std::string::npos);
    }
  }
  EXPECT_THROW(covarianceFromStd(Eigen::VectorXd(), "std"), ConfigError);
  KalmanModel m = unstableModel();
  m.V << 1.0, 1.0, 1.0, 1.0;  // singular: the two entries share one noise
  EXPECT_NE(refusal(m).find("singular"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.W(0, 0) = -1.0;
  EXPECT_NE(refusal(m).find("positive semidefinite"), std::string::npos) << refusal(m);
  m = unstableModel();
  m.W(0, 1) = 1e-3;
  EXPECT_NE(refusal(m).find("symmetric"), std::string::npos) << refusal(m);
}

}  // namespace
}  // namespace ncs
