/**
 * @file scenario.h
 * @brief A complete experiment description, loaded and validated from YAML.
 *
 * config/paper_scenario.yaml is the documented example and the parameter manual; every key is
 * described there with meaning, unit, range and default.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/model/plant_model.h"
#include "ncs_compensation/model/predictor.h"
#include "ncs_compensation/model/setpoint_schedule.h"

namespace ncs {

class YamlReader;

struct Scenario {
  std::string name;                 ///< free text, written into summary.md
  std::string source;               ///< file it was read from
  double sampling_period_s = 0.5;   ///< T > 0
  double actuator_phase = 0.5;      ///< θ in (0, 1): the actuator applies U(k) at t_k + θT
  int64_t steps = 200;              ///< N > 0 logged samples k = 0..N−1
  int64_t warmup_steps = 4;         ///< W ≥ H + 1
  uint64_t seed = 1;                ///< seed of the age sequence
  PlantMatrices plant;
  UncertaintyOptions uncertainty;
  Eigen::MatrixXd K;                ///< q×n state feedback
  bool feedforward_auto = true;     ///< N = unit DC gain (computeFeedforward)
  Eigen::MatrixXd N;                ///< q×p feed-forward gain (resolved when auto)
  int m = 3;                        ///< largest age under normal network conditions
  int horizon = 3;                  ///< H ≥ m: packet length − 1
  MarkovChain age_chain;            ///< P^r over ages, eq. (6)
  int initial_age_index = -1;       ///< index into age_chain.states(); −1 = stationary draw
  SetpointSchedule setpoint;

  PlantModel plantModel() const;
  Predictor predictor() const;
  LoopOptions loopOptions() const { return LoopOptions{steps, warmup_steps}; }
  /// Seeded age sequence r_k for k = −W..N−1 drawn from the age chain.
  std::vector<int64_t> sampleAges(uint64_t seed) const;
};

/// Loads and validates a scenario; throws ConfigError naming file, key, value and rule.
Scenario loadScenario(const std::string& path);
/// Same, from an already parsed document (used by tests and by the nodes' parameter adapters).
Scenario parseScenario(const YamlReader& root);

}  // namespace ncs
