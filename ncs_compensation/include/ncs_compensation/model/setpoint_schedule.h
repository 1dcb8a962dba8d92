/**
 * @file setpoint_schedule.h
 * @brief The set-point h(k) of eq. (2), known ahead over the whole run.
 *
 * Piecewise constant: h(k) is the value of the last step whose start index is ≤ k, and the rest
 * value before the first step (in particular during warm-up, k < 0, the paper's "initially at a
 * steady state"): 0, or C x_op with a scenario `operating_point` (setRestValue).
 * A set-point received at run time (controller_node's `setpoint` topic) is a hold: from its
 * index on it replaces the schedule, later steps included (docs/lab_model.md).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ncs {

/// One set-point change: from sample index @c k on, h = @c value.
struct SetpointStep {
  int64_t k = 0;          ///< first sample index with the new value (≥ 0)
  Eigen::VectorXd value;  ///< new set-point, one entry per output (p)
};

class SetpointSchedule {
 public:
  SetpointSchedule() = default;
  /**
   * @param steps strictly increasing in k, every k ≥ 0, every value of size @p outputs and finite
   * @throws ConfigError naming @p where otherwise
   */
  SetpointSchedule(std::vector<SetpointStep> steps, int outputs, const std::string& where);

  /// The square wave of the paper's §5: @p high from k = 0, back to 0 at @p back_at_k.
  static SetpointSchedule squareWave(double high, int64_t back_at_k);

  /// Why a run-time set-point is refused: kOk, or the drop reason.
  enum class ValueCheck { kOk, kWrongLength, kNonFinite };
  /// Checks a run-time set-point: exactly outputs() entries, all finite.
  ValueCheck check(const Eigen::VectorXd& value) const;

  /**
   * @brief h(t) = @p value for every t ≥ @p k, replacing the steps and any earlier hold from k on.
   * @param keep_earlier false forgets the holds before k (a controller never predicts before its
   *        newest measurement, so it keeps one hold and its memory stays bounded)
   * @throws ConfigError naming @p where when check(@p value) fails.
   */
  void holdFrom(int64_t k, const Eigen::VectorXd& value, const std::string& where,
                bool keep_earlier = true);

  /**
   * @brief h before the first step (the warm-up's set-point): the output at the operating point,
   *        C x_op (zero by default).
   * @throws ConfigError naming @p where when check(@p value) fails.
   */
  void setRestValue(const Eigen::VectorXd& value, const std::string& where);
  /// The value before the first step (empty: zero).
  const Eigen::VectorXd& restValue() const { return rest_; }

  /// h(k): the latest hold at or before k, else the steps' value (rest value before the first).
  Eigen::VectorXd at(int64_t k) const;
  const std::vector<SetpointStep>& steps() const { return steps_; }
  int outputs() const { return outputs_; }

 private:
  std::vector<SetpointStep> steps_;
  std::map<int64_t, Eigen::VectorXd> holds_;  // run-time set-points by first index
  int outputs_ = 1;
  Eigen::VectorXd rest_;  // before the first step; empty: zero
};

}  // namespace ncs
