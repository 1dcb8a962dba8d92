/**
 * @file scenario_estimator.h
 * @brief The scenario's `estimator:` block (issue 26): parsed and checked at load, so a scenario
 *        whose filter cannot exist (undetectable, wrong sizes, bad noise levels) never starts.
 */
#pragma once

#include "ncs_compensation/loop/scenario.h"

namespace ncs {

/**
 * @brief Reads `estimator: {C, measurement_std | measurement_covariance, process_std |
 *        process_covariance}` for @p scenario's model (its T, θ and plant already resolved) and
 *        builds the filter once (SteadyStateKalman) so that each of its refusals happens here.
 * @throws ConfigError naming the file, the key, the value and the rule
 */
EstimatorOptions parseEstimator(const YamlReader& estimator, const Scenario& scenario);

}  // namespace ncs
