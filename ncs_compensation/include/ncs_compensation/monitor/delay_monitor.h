/**
 * @file delay_monitor.h
 * @brief The live delay monitor's core: a sliding window of applied ages, the estimate of the age
 *        chain with intervals, the change test against the configured chain at a false-alarm rate
 *        per hour, and the horizon advice (ROS-free; the node is ros/node/delay_monitor_node).
 *
 * Test cadence and false alarms: a test runs every test_every_samples samples once the window
 * holds at least min_transitions pairs, i.e. n_h = 3600 / (test_every_samples · T) tests per
 * hour. Each test alarms with probability α under the configured chain, so the expected number of
 * alarming tests per hour is n_h · α whatever the overlap of consecutive windows (linearity of
 * expectation); α = false_alarms_per_hour / n_h makes it the configured rate (to the accuracy of
 * the χ² approximation, which the evaluation tool measures: evaluate_delay_monitor).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ncs_compensation/fit/horizon_advice.h"
#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/monitor/age_window.h"
#include "ncs_compensation/monitor/chain_estimate.h"

namespace ncs {

struct DelayMonitorOptions {
  MarkovChain reference;               ///< the configured age chain P0 (states = ages)
  double sampling_period_s = 0.5;      ///< T > 0, seconds
  int64_t window_samples = 1200;       ///< W ≥ 2 (node: ~window_s / T)
  int64_t test_every_samples = 20;     ///< ≥ 1, samples between tests
  int64_t min_transitions = 600;       ///< ≥ 1 and < W: pairs the window needs before a test
  double false_alarms_per_hour = 0.1;  ///< > 0, expected alarming tests per hour under P0
  double confidence = 0.95;            ///< of the intervals, in (0, 1)
  double hold_target = 0.01;           ///< horizon advice: wanted held fraction, [0, 1]
};

/**
 * @brief Checks the options; @p where maps a key to the location named in the error.
 * @throws ConfigError naming where(key), the value and the rule
 */
void validateDelayMonitorOptions(const DelayMonitorOptions& options,
                                 const std::string& where_prefix);

/// α per test = false_alarms_per_hour · test_every_samples · T / 3600 (must be < 1).
double alphaPerTest(const DelayMonitorOptions& options);

class DelayMonitor {
 public:
  explicit DelayMonitor(DelayMonitorOptions options);

  /// Adds the age applied at k (−1: none); returns the test when one ran at this sample.
  std::optional<ChangeTest> add(int64_t k, int64_t age);

  const AgeWindow& window() const { return window_; }
  const DelayMonitorOptions& options() const { return options_; }
  double alpha() const { return alpha_; }
  /// The G threshold for ν degrees of freedom: the χ²_ν quantile at 1 − α.
  double threshold(int dof) const { return chiSquareThreshold(alpha_, dof); }
  /// The estimate of the current window.
  ChainEstimate estimate() const;
  /// Horizon advice from an estimate (censored when the window holds censored ages).
  HorizonAdvice advice(const ChainEstimate& estimate) const;
  const std::optional<ChangeTest>& lastTest() const { return last_test_; }
  int64_t tests() const { return tests_; }
  int64_t alarms() const { return alarms_; }

 private:
  DelayMonitorOptions options_;
  double alpha_;
  AgeWindow window_;
  int64_t since_test_ = 0;
  std::optional<ChangeTest> last_test_;
  int64_t tests_ = 0, alarms_ = 0;
};

/// One simulated run of the monitor on an age chain that may switch (evaluate_delay_monitor).
struct MonitorRunResult {
  int64_t tests = 0;
  int64_t alarms_before_switch = 0;  ///< alarming tests at k < switch_k (false alarms)
  int64_t tests_before_switch = 0;
  /// Alarm episodes before the switch: runs of consecutive alarming tests (overlapping windows
  /// make one deviation alarm several tests in a row), counted once each.
  int64_t episodes_before_switch = 0;
  std::optional<int64_t> first_alarm_after_switch;  ///< k of the first alarm at k ≥ switch_k
};

/**
 * @brief Runs the monitor on @p samples ages drawn from @p before (k = 0..switch_k − 1) and
 *        @p after (k ≥ switch_k; the same states, the draw continues from the current state),
 *        Rng(seed), the first age from the stationary distribution of @p before.
 * @throws std::invalid_argument when the chains' states differ
 */
MonitorRunResult simulateMonitor(const DelayMonitorOptions& options, const MarkovChain& before,
                                 const MarkovChain& after, int64_t switch_k, int64_t samples,
                                 uint64_t seed);

}  // namespace ncs
