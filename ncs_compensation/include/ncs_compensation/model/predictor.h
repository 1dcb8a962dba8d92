/**
 * @file predictor.h
 * @brief The controller node's m-step prediction, eq. (7), (8), with set-point feed-forward.
 *
 * From measurement X(s) the controller computes, with the nominal model (A, B),
 *   X̂(s|s) = X(s),   U(t|s) = N h(t) − K X̂(t|s),   X̂(t+1|s) = A X̂(t|s) + B U(t|s)
 * for t = s .. s+H. With h = 0 this is eq. (8): X̂(s+i|s) = (A − BK)^i X(s).
 *
 * With an operating point (x_op, u_op; scenario `operating_point`) the model acts on deviations:
 * X̃ = X − x_op, U = u_op + Ũ with Ũ(t|s) = N (h(t) − C x_op) − K X̃(t|s), X̃(t+1|s) = A X̃ + B Ũ.
 * X(s), h and the packet's U, X̂ stay physical (h absolute, in output units).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "ncs_compensation/model/setpoint_schedule.h"

namespace ncs {

/// Everything the controller needs; see computeFeedforward() for N = auto.
struct PredictorOptions {
  Eigen::MatrixXd A;  ///< n×n nominal state matrix
  Eigen::MatrixXd B;  ///< n×q nominal input matrix
  Eigen::MatrixXd K;  ///< q×n state-feedback gain, designed without the network
  Eigen::MatrixXd N;  ///< q×p set-point feed-forward gain
  int horizon = 3;    ///< H ≥ m: the packet holds U(s..s+H|s), H+1 values
  /// Operating point on the model state (n entries, physical units); empty: zero.
  Eigen::VectorXd x_op = {};
  /// Operating input (q entries, physical units); empty: zero.
  Eigen::VectorXd u_op = {};
  /// C x_op, the output at the operating point (p entries); empty: zero.
  Eigen::VectorXd y_op = {};
};

/// The packet contents computed from one measurement.
struct Prediction {
  int64_t source_k = 0;  ///< s, the measurement's sample index
  Eigen::MatrixXd u;     ///< q×(H+1); column j is U(s+j|s)
  Eigen::MatrixXd x;     ///< n×(H+1); column j is X̂(s+j|s)
};

/**
 * @brief N such that the nominal closed loop has unit DC gain from h to y:
 *        N = G⁺ with G = C (I − A + BK)⁻¹ B (p×q). Requires G to have full row rank p.
 * @throws ConfigError naming @p where when I − A + BK is singular or G is rank deficient.
 */
Eigen::MatrixXd computeFeedforward(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                                   const std::string& where);

class Predictor {
 public:
  Predictor() = default;
  /// @throws ConfigError naming @p where when dimensions disagree or H < 0.
  Predictor(PredictorOptions options, const std::string& where);

  /// Eq. (7)/(8) from X(s) = @p x_s with the schedule @p h.
  Prediction predict(int64_t s, const Eigen::VectorXd& x_s, const SetpointSchedule& h) const;

  const PredictorOptions& options() const { return options_; }
  int horizon() const { return options_.horizon; }

 private:
  PredictorOptions options_;
};

}  // namespace ncs
