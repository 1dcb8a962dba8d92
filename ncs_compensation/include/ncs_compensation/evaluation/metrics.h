/**
 * @file metrics.h
 * @brief Tracking metrics of a logged run, per set-point step and in total.
 *
 * Discrete sums over samples (not multiplied by T), so the figures do not depend on the sampling
 * period: e(k) = h(k) − y(k), IAE = Σ|e(k)|, ISE = Σ e(k)², summed over outputs.
 */
#pragma once

#include <cstdint>
#include <vector>

#include "ncs_compensation/loop/loop_simulator.h"

namespace ncs {

/// Metrics of one set-point step: the samples from its start up to the next step (or the end).
struct StepMetrics {
  int64_t start_k = 0;  ///< first sample with the new set-point
  int64_t end_k = 0;    ///< one past the last sample of the segment
  double change = 0.0;  ///< |Δh| of the largest-changing output
  double iae = 0.0;
  double ise = 0.0;
  double overshoot_pct = 0.0;   ///< max beyond the new value, in % of |Δh|; 0 if none
  double settling_steps = 0.0;  ///< steps until |e| stays ≤ 2 % of |Δh|; NaN if it never does
  double steady_state_error = 0.0;  ///< mean e over the last 10 % of the segment (≥ 1 sample)
};

/// Metrics of a whole run (one row of summary.csv).
struct RunMetrics {
  double iae = 0.0;
  double ise = 0.0;
  double overshoot_pct = 0.0;   ///< max over steps
  double settling_steps = 0.0;  ///< max over steps; NaN if some step never settles
  int64_t max_age = 0;
  int64_t held_steps = 0;
  uint64_t deadline_misses = 0;
  std::vector<StepMetrics> steps;
};

/// The tolerance band of the settling time, as a fraction of the step size.
constexpr double kSettlingBand = 0.02;

/// Computes all metrics from the logged rows (rows ordered by k, k = 0..N−1).
RunMetrics computeMetrics(const LoopResult& result);

}  // namespace ncs
