/**
 * @file monitor_config.h
 * @brief The delay monitor's parameters (config/delay_monitor.yaml is their manual), parsed from
 *        YAML: a file for the evaluation tool, the node's private parameters converted to YAML.
 */
#pragma once

#include <string>

#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/monitor/delay_monitor.h"

namespace ncs {

class YamlReader;

struct MonitorConfig {
  DelayMonitorOptions monitor;
  double window_s = 600.0;              ///< ~window_s, seconds
  double test_period_s = 10.0;          ///< ~test_period_s, seconds
  double publish_period_s = 1.0;        ///< ~publish_period_s, seconds between estimates published
  double stability_period_s = 30.0;     ///< ~stability_period_s, seconds between live MS tests
  double stability_margin_warn = 0.05;  ///< WARN when 1 − ρ(T) of the live chain is below this
  /// ~actuator_mode: the watched loop's actuator (its `mode`), whose loop the live mean-square
  /// test models: kCompensated (the paper's loop) or kConsistent; kUncompensated is refused.
  ActuatorMode actuator_mode = ActuatorMode::kCompensated;
};

/**
 * @brief Reads the keys of config/delay_monitor.yaml. The chain is `states`/`transition_matrix`
 *        when given, otherwise @p scenario_chain (the scenario's P^r); T is @p sampling_period_s.
 * @throws ConfigError naming r.where(key), the value and the rule (unknown keys refused)
 */
MonitorConfig parseMonitorConfig(const YamlReader& r, const MarkovChain& scenario_chain,
                                 double sampling_period_s);

}  // namespace ncs
