#include "ncs_compensation/estimation/steady_state_kalman.h"

#include <Eigen/Eigenvalues>
#include <complex>
#include <cstdio>
#include <stdexcept>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/estimation/riccati.h"

namespace ncs {
namespace {

// Six significant digits: an eigenvalue computed as 1 + 2e-16 reads 1.
std::string shortDouble(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::string complexString(std::complex<double> z) {
  if (std::abs(z.imag()) <= 1e-12 * std::abs(z)) return shortDouble(z.real());
  return shortDouble(z.real()) + (z.imag() < 0 ? " - " : " + ") + shortDouble(std::abs(z.imag())) +
         "i";
}

void requireShape(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                  const std::string& where, const std::string& rule) {
  if (m.rows() != rows || m.cols() != cols) throw ConfigError(where, shapeString(m), rule);
  if (!m.allFinite()) throw ConfigError(where, matrixString(m), "entries must be finite");
}

void requireSize(const Eigen::VectorXd& v, int size, const char* what) {
  if (v.size() != size) {
    throw std::invalid_argument(std::string("SteadyStateKalman: ") + what + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(size));
  }
}

}  // namespace

Eigen::MatrixXd covarianceFromStd(const Eigen::VectorXd& std, const std::string& where) {
  if (std.size() == 0) throw ConfigError(where, "[]", "needs one standard deviation per entry");
  for (Eigen::Index i = 0; i < std.size(); ++i) {
    if (!(std(i) > 0.0) || !std::isfinite(std(i))) {
      throw ConfigError(where + "[" + std::to_string(i) + "]", formatDouble(std(i)),
                        "a standard deviation must be finite and > 0");
    }
  }
  return std.array().square().matrix().asDiagonal();
}

void requireCovariance(const Eigen::MatrixXd& covariance, const std::string& where) {
  requireSymmetricSemidefinite(covariance, where, false);
  const Eigen::VectorXd eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(covariance, Eigen::EigenvaluesOnly)
          .eigenvalues();
  if (!(eig(0) > 1e-12 * eig(eig.size() - 1))) {
    throw ConfigError(where, matrixString(covariance),
                      "must be positive definite, is singular (eigenvalues " + vectorString(eig) +
                          "): every entry needs noise of its own");
  }
}

void requireDetectable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                       const std::string& where) {
  const Eigen::Index n = A.rows();
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  const double scale = std::max(1.0, std::max(spectralNorm(A), spectralNorm(C)));
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    if (std::abs(eig(i)) < 1.0 - 1e-9) continue;
    Eigen::MatrixXcd pbh(n + C.rows(), n);
    pbh.topRows(n) = eig(i) * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>();
    pbh.bottomRows(C.rows()) = C.cast<std::complex<double>>();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pbh);
    svd.setThreshold(1e-9 * scale / svd.singularValues()(0));
    const Eigen::Index rank = svd.rank();
    if (rank < n) {
      throw ConfigError(where, "C = " + matrixString(C),
                        "(A, C) must be detectable: rank [lambda I - A; C] = " +
                            std::to_string(rank) + " < n = " + std::to_string(n) +
                            " at the eigenvalue lambda = " + complexString(eig(i)) + " of A (|" +
                            "lambda| = " + shortDouble(std::abs(eig(i))) +
                            " >= 1): that mode is neither measured nor stable");
    }
  }
}

SteadyStateKalman::SteadyStateKalman(const KalmanModel& model, const std::string& where)
    : model_(model) {
  const Eigen::Index n = model.A.rows(), q = model.B.cols(), p = model.C.rows();
  if (n == 0) throw ConfigError(where + ": A", shapeString(model.A), "needs at least one state");
  requireShape(model.A, n, n, where + ": A", "must be square (states x states)");
  requireShape(model.B, n, q, where + ": B", "must have one row per state");
  if (model.B_delayed.size() > 0) {
    requireShape(model.B_delayed, n, q, where + ": B_delayed", "must have the shape of B");
  }
  if (p == 0) throw ConfigError(where + ": C", shapeString(model.C), "needs a measured entry");
  requireShape(
      model.C, p, n, where + ": C",
      "must be " + std::to_string(p) + "x" + std::to_string(n) + " (measured entries x states)");
  if (model.W.rows() != n || model.W.cols() != n) {
    throw ConfigError(where + ": process covariance", shapeString(model.W),
                      "must be " + std::to_string(n) + "x" + std::to_string(n) + " (states)");
  }
  if (model.V.rows() != p || model.V.cols() != p) {
    throw ConfigError(
        where + ": measurement covariance", shapeString(model.V),
        "must be " + std::to_string(p) + "x" + std::to_string(p) + " (measured entries)");
  }
  requireCovariance(model.W, where + ": process covariance");
  requireCovariance(model.V, where + ": measurement covariance");
  requireDetectable(model.A, model.C, where);
  RiccatiNames names;
  names.problem = where + ": Kalman filter";
  names.Q = where + ": process covariance";
  names.R = where + ": measurement covariance";
  names.rule = "(A, C) must be detectable";
  // The filter's Riccati equation is the LQR's for the dual pair (Aᵀ, Cᵀ).
  P_ = solveDiscreteRiccati(model.A.transpose(), model.C.transpose(), model.W, model.V, names).X;
  S_ = model.C * P_ * model.C.transpose() + model.V;
  S_ = 0.5 * (S_ + S_.transpose());
  S_llt_.compute(S_);
  L_ = S_llt_.solve(model.C * P_).transpose();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Sigma_ = (I - L_ * model.C) * P_;
  Sigma_ = 0.5 * (Sigma_ + Sigma_.transpose());
  error_transition_ = (I - L_ * model.C) * model.A;
  error_radius_ = spectralRadius(error_transition_);
  reset(Eigen::VectorXd::Zero(n));
}

void SteadyStateKalman::reset(const Eigen::VectorXd& x, const Eigen::VectorXd& u_prev) {
  requireSize(x, states(), "the state");
  x_ = x;
  if (u_prev.size() == 0) {
    u_last_ = Eigen::VectorXd::Zero(inputs());
  } else {
    requireSize(u_prev, inputs(), "u(k-1)");
    u_last_ = u_prev;
  }
}

void SteadyStateKalman::predict(const Eigen::VectorXd& u_applied) {
  requireSize(u_applied, inputs(), "the applied input");
  Eigen::VectorXd next = model_.A * x_ + model_.B * u_applied;
  if (model_.B_delayed.size() > 0) next += model_.B_delayed * u_last_;
  x_ = std::move(next);
  u_last_ = u_applied;
}

Innovation SteadyStateKalman::update(const Eigen::VectorXd& y) {
  requireSize(y, measured(), "the measurement");
  Innovation out;
  out.nu = y - model_.C * x_;
  out.nis = out.nu.dot(S_llt_.solve(out.nu));
  x_ += L_ * out.nu;
  return out;
}

}  // namespace ncs
