/**
 * @file sample_estimator.h
 * @brief The estimator as the sensor runs it once per sample (issue 26): the steady-state Kalman
 *        filter (steady_state_kalman.h) and its NIS test (nis_monitor.h) on the sampling grid.
 *
 * At the sample of k: a prediction with u(k−1), the value the actuator really applied for k − 1
 * (the sensor's u_prev; none at the first sample, where the prior x̂ = 0 is the plant at rest),
 * then, when the sensor has a fresh input, an update with the p measured entries y(k). Without
 * one there is no measurement for k (as without an estimator) and the filter only predicts.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>

#include "ncs_compensation/estimation/nis_monitor.h"
#include "ncs_compensation/estimation/steady_state_kalman.h"

namespace ncs {

/// What one sample gave: x̂(k|k) and the innovation when y(k) was measured.
struct EstimatorSample {
  std::optional<Eigen::VectorXd> estimate;  ///< x̂(k|k), n entries; empty without y(k)
  Innovation innovation;                    ///< valid when estimate is set
};

class SampleEstimator {
 public:
  /**
   * @param nis_window samples of the NIS mean (≥ 1)
   * @throws ConfigError naming @p where (the filter's refusals) or @p window_where (the window)
   */
  SampleEstimator(const KalmanModel& model, int64_t nis_window, const std::string& where,
                  const std::string& window_where);

  /**
   * @brief The sample of k.
   * @param u_prev u(k−1) as applied (q entries), or nullptr at the first sample
   * @param y      the p measured entries, or nullptr when the input is stale or missing
   */
  EstimatorSample sample(const Eigen::VectorXd* u_prev, const Eigen::VectorXd* y);

  /**
   * @brief The scenario's operating point (x_op: n entries on the estimated state, u_op: q): the
   *        filter then runs on the deviations the model is linearized for, u − u_op and
   *        y − C x_op, and gives x̂ = x_op + x̃̂ in physical units; the prior is the plant at rest
   *        at x_op. Without it (the default) both are zero.
   */
  void setOperatingPoint(const Eigen::VectorXd& x_op, const Eigen::VectorXd& u_op);

  const SteadyStateKalman& filter() const { return filter_; }
  const NisMonitor& nis() const { return nis_; }
  int64_t updates() const { return updates_; }
  int64_t predictionsOnly() const { return predictions_only_; }

 private:
  SteadyStateKalman filter_;
  NisMonitor nis_;
  int64_t updates_ = 0, predictions_only_ = 0;
  Eigen::VectorXd x_op_, u_op_, y_op_;  // empty: no operating point
};

}  // namespace ncs
