/**
 * @file input_consistent.h
 * @brief The "consistent" actuator's correction: it completes the controller's prediction with the
 *        inputs it really applied (beyond the paper; docs/consistent.md).
 *
 * The controller predicts from X(s) with its own inputs, eq. (7):
 *   X̂(t+1|s) = A X̂(t|s) + B U(t|s),   U(t|s) = N h(t) − K X̂(t|s),   X̂(s|s) = X(s).
 * The actuator applied u(t) of older packets at t = s..k−1 instead, so at instant k (age r = k − s)
 * it integrates the same model from X(s) with the inputs it really applied,
 *   X̃(t+1|s) = A X̃(t|s) + B u(t),   X̃(s|s) = X(s),
 * and applies
 *   u(k) = N h(k) − K X̃(k|s) = U(k|s) − K (X̃(k|s) − X̂(k|s)),
 *   X̃(k|s) − X̂(k|s) = Σ_{j=0}^{r−1} A^{r−1−j} B (u(s+j) − U(s+j|s)).
 * N h(k) = U(k|s) + K X̂(k|s) is the feed-forward the controller used and X(s) cancels in the
 * difference, so the actuator needs A, B, K and the packet U(s..s+H|s) only: neither X(s), N nor
 * h(k) (a set-point changed on the controller reaches it in the same packet). When the applied
 * inputs are the packet's own U(t|s) the difference is exactly zero and u(k) = U(k|s): the paper's
 * compensation bit for bit.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace ncs {

/// The nominal model the consistent actuator integrates (the controller's, PredictorOptions).
struct ConsistentModel {
  Eigen::MatrixXd A;  ///< n×n nominal state matrix of eq. (1)
  Eigen::MatrixXd B;  ///< n×q nominal input matrix
  Eigen::MatrixXd K;  ///< q×n state-feedback gain
  int stateSize() const { return static_cast<int>(A.rows()); }
  int inputSize() const { return static_cast<int>(B.cols()); }
};

/// The inputs applied at the last H + 1 instants and the correction computed from them.
class InputConsistentCorrection {
 public:
  InputConsistentCorrection() = default;
  /**
   * @param model  A (n×n), B (n×q), K (q×n), all finite
   * @param horizon H ≥ 0: ages 0..H are corrected, so inputs of the last H instants are kept
   * @throws std::invalid_argument for inconsistent sizes (a programming error: the scenario loader
   *         validates the user's matrices)
   */
  InputConsistentCorrection(ConsistentModel model, int horizon);

  /**
   * @brief u(k) for the packet U(s..s+H|s) = @p u_packet (q×(H+1)) at age r = k − s ∈ 0..H.
   * An input not in the history (before the first apply(), after a reset, or a skipped instant) is
   * taken as the packet's own U(t|s), as the paper's actuator assumes; each is counted.
   * @param unknown_inputs incremented once per such instant
   */
  Eigen::VectorXd control(const Eigen::MatrixXd& u_packet, int64_t s, int64_t k,
                          uint64_t* unknown_inputs) const;

  /// Records the value applied at instant @p k (call in increasing k).
  void record(int64_t k, const Eigen::VectorXd& u);
  /// Forgets every recorded input (plant restart).
  void reset();
  const ConsistentModel& model() const { return model_; }

 private:
  /// The input applied at @p t, or nullptr when it is not in the history.
  const Eigen::VectorXd* applied(int64_t t) const;

  ConsistentModel model_;
  int horizon_ = 0;
  std::vector<int64_t> slot_k_;            ///< instant stored in each ring slot (INT64_MIN: empty)
  std::vector<Eigen::VectorXd> slot_u_;    ///< ring of H + 1 applied inputs, slot t mod (H + 1)
  mutable Eigen::VectorXd d_, next_, du_;  ///< control()'s work vectors (n, n, q)
};

}  // namespace ncs
