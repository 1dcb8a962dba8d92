// The actuator's own diagnostics (loop_node_base.h, docs/ros_loop.md): the hold stretch, the ages
// of the applied instants and the thresholds of the `diagnostics` block of config/actuator.yaml.
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/node/actuator_node.h"

namespace ncs {

ActuatorDiagnostics parseActuatorDiagnostics(const YamlReader& params) {
  const YamlReader r = diagnosticsBlock(params);
  ActuatorDiagnostics d;
  d.hold_error_s = r.getDouble("hold_error_s", d.hold_error_s);
  if (!(d.hold_error_s > 0))
    throw ConfigError(r.where("hold_error_s"), std::to_string(d.hold_error_s), "must be > 0 s");
  d.hold_warn_fraction = r.getDouble("hold_warn_fraction", d.hold_warn_fraction);
  if (!(d.hold_warn_fraction >= 0 && d.hold_warn_fraction <= 1)) {
    throw ConfigError(r.where("hold_warn_fraction"), std::to_string(d.hold_warn_fraction),
                      "must be in [0, 1]");
  }
  return d;
}

void ActuatorNode::noteApplied(const AppliedControl& a) {
  ++window_instants_;
  if (a.held) {
    ++window_held_;
    if (held_since_k_ < 0) held_since_k_ = a.k;
    held_for_k_ = a.k - held_since_k_ + 1;
    // Reported at once, not at the next periodic update: the ERROR follows the crossing within
    // one sampling period.
    if (!hold_error_ &&
        static_cast<double>(held_for_k_) > diagnostics_.hold_error_s / period_s_ + 1e-9) {
      hold_error_ = true;
      requestDiagnostics();
    }
    return;
  }
  if (hold_error_) requestDiagnostics();  // recovered
  held_since_k_ = -1;
  held_for_k_ = 0;
  hold_error_ = false;
  window_age_min_ = window_ages_ == 0 ? a.age : std::min(window_age_min_, a.age);
  window_age_max_ = window_ages_ == 0 ? a.age : std::max(window_age_max_, a.age);
  window_age_sum_ += a.age;
  ++window_ages_;
}

void ActuatorNode::assess(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double held_for_s = static_cast<double>(held_for_k_) * period_s_;
  status.add("hold state", held_since_k_ < 0 ? "applying" : "holding");
  status.add("held since k", held_since_k_);
  status.add("held for s", held_for_s);
  status.add("hold_error_s", diagnostics_.hold_error_s);
  status.add("window instants", window_instants_);
  status.add("window held", window_held_);
  status.add("mode", toString(options_.mode));
  // Consistent mode: instants whose applied input the correction did not know (taken as U(t|s));
  // they grow after a start or a plant restart only, so a steady rise means skipped instants.
  if (options_.mode == ActuatorMode::kConsistent)
    status.add("unknown inputs", buffer_.counters().unknown_inputs);
  if (window_ages_ > 0) {
    status.add("age min", window_age_min_);
    status.add("age mean",
               static_cast<double>(window_age_sum_) / static_cast<double>(window_ages_));
    status.add("age max", window_age_max_);
  }
  const bool plant_alive = have_grid_ && (ros::Time::now() - last_measurement_receipt_).toSec() <
                                             options_.plant_silence_periods * period_s_;
  status.add("safe state", safe_state_ ? "safe_command output" : "no");
  if (safe_state_) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::ERROR,
                        "safe state: no packet of age <= H applied for hold_timeout_s = " +
                            std::to_string(options_.output.hold_timeout_s) + " s");
  } else if (hold_error_ && plant_alive) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::ERROR,
                        "held for " + std::to_string(held_for_s) + " s (> hold_error_s)");
  } else if (window_instants_ > 0 &&
             static_cast<double>(window_held_) >
                 diagnostics_.hold_warn_fraction * static_cast<double>(window_instants_)) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                        "held " + std::to_string(window_held_) + " of " +
                            std::to_string(window_instants_) + " instants");
  } else if (!plant_alive) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::OK, "idle (no plant)");
  }
  window_instants_ = window_held_ = window_ages_ = 0;
  window_age_sum_ = 0;
}

}  // namespace ncs
