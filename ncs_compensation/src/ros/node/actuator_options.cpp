// The actuator's private parameters (config/actuator.yaml is their manual): read once, every key
// checked, unknown keys refused.
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/node/actuator_node.h"

namespace ncs {

ActuatorNodeOptions parseActuatorOptions(const YamlReader& r, int inputs, double actuator_phase,
                                         bool model_has_input_delay, const Eigen::VectorXd& u_op) {
  r.rejectUnknownKeys(
      withChannelKeys({"mode", "plant_silence_periods", "output_type", "apply_on_arrival", "u_min",
                       "u_max", "hold_timeout_s", "safe_command", "fallback",
                       "command_subscriber_timeout_s", "command_on_shutdown", "diagnostics"}));
  ActuatorNodeOptions o;
  const std::string mode = r.getString("mode", "compensated");
  if (mode == "compensated") {
    o.mode = ActuatorMode::kCompensated;
  } else if (mode == "uncompensated") {
    o.mode = ActuatorMode::kUncompensated;
  } else if (mode == "consistent") {
    o.mode = ActuatorMode::kConsistent;
  } else {
    throw ConfigError(r.where("mode"), "'" + mode + "'",
                      "must be compensated, uncompensated or consistent");
  }
  o.plant_silence_periods = r.getDouble("plant_silence_periods", o.plant_silence_periods);
  if (!(o.plant_silence_periods >= 1.0)) {
    throw ConfigError(r.where("plant_silence_periods"), std::to_string(o.plant_silence_periods),
                      "must be >= 1");
  }
  const std::string output_type = r.getString("output_type", "none");
  if (output_type != "none" && output_type != "float64_multi_array") {
    throw ConfigError(r.where("output_type"), "'" + output_type + "'",
                      "must be none or float64_multi_array");
  }
  o.command_output = output_type == "float64_multi_array";
  // On a real plant the value acts from the instant it is output: at θ > 0 the plant sees θT of
  // input delay the discrete model must contain (the augmented [x; u(k-1)] model), else the
  // zero-order-hold prediction is wrong.
  if (o.command_output && actuator_phase != 0.0 && !model_has_input_delay) {
    throw ConfigError(
        r.where("output_type"),
        "float64_multi_array with scenario actuator_phase " + std::to_string(actuator_phase),
        "a real plant needs actuator_phase 0 (U(k|s) applied at t_k), or a model that "
        "contains the θT input delay (plant.continuous: the augmented [x; u(k-1)] model)");
  }
  o.apply_on_arrival = r.getBool("apply_on_arrival", false);
  if (o.apply_on_arrival && o.mode == ActuatorMode::kConsistent) {
    throw ConfigError(r.where("apply_on_arrival"), "true with mode consistent",
                      "apply_on_arrival outputs U(s|s) on arrival (the delay-free reference); the "
                      "consistent correction needs the instant grid: set mode compensated");
  }
  o.output = parseActuatorOutputOptions(r, inputs, u_op);
  o.command_subscriber_timeout_s =
      r.getDouble("command_subscriber_timeout_s", o.command_subscriber_timeout_s);
  if (!(o.command_subscriber_timeout_s > 0 && o.command_subscriber_timeout_s < 3600)) {
    throw ConfigError(r.where("command_subscriber_timeout_s"),
                      std::to_string(o.command_subscriber_timeout_s), "must be in (0, 3600) s");
  }
  const std::string on_shutdown = r.getString("command_on_shutdown", "safe_command");
  if (on_shutdown != "safe_command" && on_shutdown != "none") {
    throw ConfigError(r.where("command_on_shutdown"), "'" + on_shutdown + "'",
                      "must be safe_command or none");
  }
  o.command_on_shutdown = on_shutdown == "safe_command";
  return o;
}

}  // namespace ncs
