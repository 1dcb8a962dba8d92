#include "ncs_compensation/model/discretization.h"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

void validateContinuousPair(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const std::string& where) {
  if (A.rows() == 0 || A.cols() != A.rows()) {
    throw ConfigError(where + ".A", shapeString(A), "must be square and non-empty");
  }
  if (B.rows() != A.rows() || B.cols() == 0) {
    throw ConfigError(
        where + ".B", shapeString(B),
        "must have " + std::to_string(A.rows()) + " rows (rows of A) and at least one column");
  }
  if (!A.allFinite())
    throw ConfigError(where + ".A", matrixString(A), "all entries must be finite");
  if (!B.allFinite())
    throw ConfigError(where + ".B", matrixString(B), "all entries must be finite");
}

ZohPair zeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tau_s,
                      const std::string& where) {
  if (!std::isfinite(tau_s) || tau_s < 0.0) {
    throw ConfigError(where, formatDouble(tau_s),
                      "the hold interval must be finite and >= 0 seconds");
  }
  const Eigen::Index n = A.rows(), q = B.cols();
  // exp([[A, B], [0, 0]] τ) = [[e^{Aτ}, ∫_0^τ e^{As} ds B], [0, I]] (Van Loan, 1978).
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + q, n + q);
  block.topLeftCorner(n, n) = A * tau_s;
  block.topRightCorner(n, q) = B * tau_s;
  // Scaling and squaring halves the norm once per squaring: an infinite or absurd norm would
  // loop or overflow, so it is refused before (1e12: 40 squarings).
  const double norm = block.cwiseAbs().rowwise().sum().maxCoeff();
  if (!(norm < 1e12)) {
    throw ConfigError(where, formatDouble(tau_s),
                      "||[A B] * T||_inf = " + formatDouble(norm) +
                          " must be < 1e12 to discretize (check the units of A, B and T)");
  }
  const Eigen::MatrixXd e = block.exp();
  ZohPair z{e.topLeftCorner(n, n), e.topRightCorner(n, q)};
  if (!z.Ad.allFinite() || !z.Bd.allFinite()) {
    throw ConfigError(where, formatDouble(tau_s),
                      "the matrix exponential overflowed: A * T is too large to discretize");
  }
  return z;
}

DelayedInputDiscretization discretizeDelayedInput(const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& B, double period_s,
                                                  double theta, const std::string& where) {
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    throw ConfigError(where + " sampling_period_s", formatDouble(period_s),
                      "must be > 0 (seconds)");
  }
  if (!std::isfinite(theta) || theta < 0.0 || theta >= 1.0) {
    throw ConfigError(where + " actuator_phase", formatDouble(theta), "must be in [0, 1)");
  }
  const double late = (1.0 - theta) * period_s, early = theta * period_s;
  const ZohPair after = zeroOrderHold(A, B, late, where);    // U(k) on [t_k + θT, t_k+1)
  const ZohPair before = zeroOrderHold(A, B, early, where);  // U(k−1) on [t_k, t_k + θT)
  DelayedInputDiscretization d;
  d.Phi = zeroOrderHold(A, B, period_s, where).Ad;
  d.Gamma0 = after.Bd;
  d.Gamma1 = after.Ad * before.Bd;
  return d;
}

AugmentedPair augment(const DelayedInputDiscretization& d) {
  const Eigen::Index n = d.Phi.rows(), q = d.Gamma0.cols();
  AugmentedPair a;
  a.A = Eigen::MatrixXd::Zero(n + q, n + q);
  a.A.topLeftCorner(n, n) = d.Phi;
  a.A.topRightCorner(n, q) = d.Gamma1;
  a.B = Eigen::MatrixXd::Zero(n + q, q);
  a.B.topRows(n) = d.Gamma0;
  a.B.bottomRows(q) = Eigen::MatrixXd::Identity(q, q);
  return a;
}

}  // namespace ncs
