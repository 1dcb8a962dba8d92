/**
 * @file steady_state_kalman.h
 * @brief The steady-state Kalman filter of the scenario's `estimator:` block (issue 26), beyond
 *        the paper, which measures the whole state: x̂(k|k) from p noisy measured entries.
 *
 * Model, on the estimated state x (n entries, the physical state's units):
 *   x(k+1) = A x(k) + B u(k) + B_delayed u(k−1) + w(k),  w ~ N(0, W)
 *   y(k)   = C x(k) + v(k),                               v ~ N(0, V)
 * u(k) is the input the actuator applied for instant k; B_delayed is the augmented model's block
 * for θ > 0 (the model state [x; u(k−1)] of eq. (1), whose u(k−1) is known, so only x is
 * estimated), empty for θ = 0. The gain is the steady state of the Riccati recursion:
 *   P = A P Aᵀ − A P Cᵀ (C P Cᵀ + V)⁻¹ C P Aᵀ + W   (P = Cov e(k|k−1)),
 *   S = C P Cᵀ + V,  L = P Cᵀ S⁻¹,  Σ = (I − L C) P   (Σ = Cov e(k|k)),
 * and the estimate error e = x − x̂ evolves on its own: e(k|k) = (I − L C) A e(k−1|k−1) + noise.
 */
#pragma once

#include <Eigen/Dense>
#include <string>

namespace ncs {

struct KalmanModel {
  Eigen::MatrixXd A;          ///< n×n transition of the estimated state
  Eigen::MatrixXd B;          ///< n×q, the input applied for k
  Eigen::MatrixXd B_delayed;  ///< n×q, the input applied for k−1 (θ > 0), or empty
  Eigen::MatrixXd C;          ///< p×n, what each measured entry is
  Eigen::MatrixXd W;          ///< n×n process covariance per sample, symmetric positive definite
  Eigen::MatrixXd V;          ///< p×p measurement covariance, symmetric positive definite
};

/// What one update saw: ν = y − C x̂(k|k−1) and NIS = νᵀ S⁻¹ ν (χ²_p for a right model).
struct Innovation {
  Eigen::VectorXd nu;  ///< p innovations, measured units
  double nis = 0.0;    ///< normalized innovation squared, dimensionless
};

/**
 * @brief diag(std²) from standard deviations.
 * @throws ConfigError naming @p where when @p std is empty or an entry is not finite and > 0
 */
Eigen::MatrixXd covarianceFromStd(const Eigen::VectorXd& std, const std::string& where);

/**
 * @brief Refuses a covariance that is not square, symmetric with finite entries, or not positive
 *        definite: smallest eigenvalue ≤ 1e-12 × the largest (singular).
 * @throws ConfigError naming @p where, the matrix and the rule
 */
void requireCovariance(const Eigen::MatrixXd& covariance, const std::string& where);

/**
 * @brief The PBH test: every eigenvalue λ of A with |λ| ≥ 1 has rank [λI − A; C] = n.
 * @throws ConfigError naming @p where with C, the rank, the eigenvalue and the rule
 */
void requireDetectable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                       const std::string& where);

class SteadyStateKalman {
 public:
  /**
   * @brief Checks @p model (sizes; W, V covariances; (A, C) detectable) and solves the Riccati
   *        equation (estimation/riccati.h). x̂ starts at 0 (the model's rest), u(k−1) at 0.
   * @throws ConfigError naming @p where (the scenario's estimator block) on any refusal
   */
  SteadyStateKalman(const KalmanModel& model, const std::string& where);

  /// x̂(k+1|k) = A x̂(k|k) + B u(k) + B_delayed u(k−1); u(k) = @p u_applied (q entries).
  /// @throws std::invalid_argument on a wrong size
  void predict(const Eigen::VectorXd& u_applied);
  /// x̂(k|k) = x̂(k|k−1) + L ν with ν = y − C x̂(k|k−1); @p y has p entries.
  /// @throws std::invalid_argument on a wrong size
  Innovation update(const Eigen::VectorXd& y);
  /// Restarts at x̂ = @p x (n) with u(k−1) = @p u_prev (q, or empty: 0).
  void reset(const Eigen::VectorXd& x, const Eigen::VectorXd& u_prev = Eigen::VectorXd());

  const Eigen::VectorXd& estimate() const { return x_; }             ///< x̂ after the last call, n
  const Eigen::MatrixXd& gain() const { return L_; }                 ///< L, n×p
  const Eigen::MatrixXd& predictedCovariance() const { return P_; }  ///< P, n×n
  const Eigen::MatrixXd& filteredCovariance() const { return Sigma_; }  ///< Σ, n×n
  const Eigen::MatrixXd& innovationCovariance() const { return S_; }    ///< S, p×p
  /// (I − L C) A, the transition of the estimate error e(k|k).
  const Eigen::MatrixXd& errorTransition() const { return error_transition_; }
  /// ρ((I − L C) A) < 1 (detectable (A, C), W > 0): the error's decay per sample.
  double errorRadius() const { return error_radius_; }
  int states() const { return static_cast<int>(model_.A.rows()); }
  int measured() const { return static_cast<int>(model_.C.rows()); }
  int inputs() const { return static_cast<int>(model_.B.cols()); }
  const KalmanModel& model() const { return model_; }

 private:
  KalmanModel model_;
  Eigen::MatrixXd P_, Sigma_, S_, L_, error_transition_;
  Eigen::LLT<Eigen::MatrixXd> S_llt_;
  double error_radius_ = 0.0;
  Eigen::VectorXd x_, u_last_;
};

}  // namespace ncs
