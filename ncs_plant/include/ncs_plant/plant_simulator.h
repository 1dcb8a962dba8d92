/**
 * @file plant_simulator.h
 * @brief The plant host's ROS-free core: the sampling clock and the simulated plant with its
 *        sensor (docs/design.md §1).
 *
 * Sample index k is the clock of the loop: t_k = t_0 + kT. The sensor samples X(k) at t_k; the
 * plant steps at t_{k+1} with the value the actuator applied for instant k. A missing value is a
 * deadline miss: the previous input is held, counted and reported.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <vector>

#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/model/plant_model.h"

namespace ncs {

/// t_k = t_0 + kT, with times in seconds on one steady clock.
class SampleClock {
 public:
  /// @param t0_s time of sample k = 0; @param period_s T > 0
  SampleClock(double t0_s, double period_s) : t0_s_(t0_s), period_s_(period_s) {}
  double instantOf(int64_t k) const { return t0_s_ + static_cast<double>(k) * period_s_; }
  /// The sample index whose interval [t_k, t_{k+1}) contains @p t_s.
  int64_t indexAt(double t_s) const;
  double period() const { return period_s_; }

 private:
  double t0_s_;
  double period_s_;
};

/// One sensor sample.
struct Sample {
  int64_t k = 0;
  uint64_t sequence = 0;  ///< per-session sequence number (the node carries it in the message)
  Eigen::VectorXd x;
};

/// What happened in one plant step.
struct PlantStep {
  int64_t k = 0;      ///< the instant whose input was applied
  Eigen::VectorXd u;  ///< input actually used
  bool deadline_miss = false;
};

class PlantSimulator {
 public:
  /**
   * @brief Starts at rest (X = X_op, 0 by default, input u_op) at sample index @p first_k (−W for a
   * warm start).
   * @param disturbances the scenario's state impulses: X(k) += x before X(k) is sampled, as the
   *        offline simulator does (loop_simulator.h), so a ROS run replays exactly
   */
  PlantSimulator(PlantModel plant, int64_t first_k, std::vector<Disturbance> disturbances = {});

  /// The sensor sample of the current instant k.
  Sample sample();
  /**
   * @brief Advances from k to k+1 with the actuator's value for k, or holds the previous input
   *        when @p u is empty (deadline miss) or has the wrong size or non-finite entries
   *        (counted as a rejected input and held as well).
   */
  PlantStep step(const std::optional<Eigen::VectorXd>& u);

  int64_t k() const { return k_; }
  const Eigen::VectorXd& state() const { return x_; }
  uint64_t deadlineMisses() const { return deadline_misses_; }
  uint64_t rejectedInputs() const { return rejected_inputs_; }
  const PlantModel& model() const { return plant_; }

 private:
  /// Adds the disturbances of instant k_ to x_.
  void disturb();

  PlantModel plant_;
  std::vector<Disturbance> disturbances_;
  int64_t k_;
  Eigen::VectorXd x_;
  Eigen::VectorXd last_u_;
  uint64_t sequence_ = 0;
  uint64_t deadline_misses_ = 0;
  uint64_t rejected_inputs_ = 0;
};

}  // namespace ncs
