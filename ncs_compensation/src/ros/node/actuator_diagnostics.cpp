// What the actuator reports (loop_node_base.h, docs/ros_loop.md): its ~counters, and its own
// diagnostics: the hold stretch, the ages of the applied instants, the fallback, the command
// topic's subscribers and the thresholds of the `diagnostics` block of config/actuator.yaml.
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/node/actuator_node.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"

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
  ++window_.instants;
  if (a.held) {
    ++window_.held;
    if (hold_.since_k < 0) hold_.since_k = a.k;
    hold_.for_k = a.k - hold_.since_k + 1;
    // Reported at once, not at the next periodic update: the ERROR follows the crossing within
    // one sampling period.
    if (!hold_.error &&
        static_cast<double>(hold_.for_k) > diagnostics_.hold_error_s / period_s_ + 1e-9) {
      hold_.error = true;
      requestDiagnostics();
    }
    return;
  }
  if (hold_.error) requestDiagnostics();  // recovered
  hold_ = HoldStretch{};
  window_.age_min = window_.ages == 0 ? a.age : std::min(window_.age_min, a.age);
  window_.age_max = window_.ages == 0 ? a.age : std::max(window_.age_max, a.age);
  window_.age_sum += a.age;
  ++window_.ages;
}

void ActuatorNode::assess(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double held_for_s = static_cast<double>(hold_.for_k) * period_s_;
  status.add("hold state", hold_.since_k < 0 ? "applying" : "holding");
  status.add("held since k", hold_.since_k);
  status.add("held for s", held_for_s);
  status.add("hold_error_s", diagnostics_.hold_error_s);
  status.add("window instants", window_.instants);
  status.add("window held", window_.held);
  status.add("mode", toString(options_.mode));
  // Consistent mode: instants whose applied input the correction did not know (taken as U(t|s));
  // they grow after a start or a plant restart only, so a steady rise means skipped instants.
  if (options_.mode == ActuatorMode::kConsistent)
    status.add("unknown inputs", buffer_.counters().unknown_inputs);
  if (window_.ages > 0) {
    status.add("age min", window_.age_min);
    status.add("age mean",
               static_cast<double>(window_.age_sum) / static_cast<double>(window_.ages));
    status.add("age max", window_.age_max);
  }
  const bool plant_alive = plantAlive(ros::Time::now());
  const bool safe = output_.lastSource() == OutputSource::kSafeCommand;
  status.add("safe state", safe ? "safe_command output" : "no");
  status.add("fallback", toString(options_.output.fallback));
  status.add("output", toString(output_.lastSource()));
  if (options_.command_output) {
    status.add("command without subscriber for s", command_.watch.silentForS());
  }
  if (output_.inFallback()) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::ERROR,
                        std::string(safe ? "safe state" : "fallback") + " (" +
                            toString(output_.lastSource()) +
                            "): no packet of age <= H applied "
                            "for hold_timeout_s = " +
                            std::to_string(options_.output.hold_timeout_s) + " s");
  } else if (hold_.error && plant_alive) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::ERROR,
                        "held for " + std::to_string(held_for_s) + " s (> hold_error_s)");
  } else if (window_.instants > 0 &&
             static_cast<double>(window_.held) >
                 diagnostics_.hold_warn_fraction * static_cast<double>(window_.instants)) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                        "held " + std::to_string(window_.held) + " of " +
                            std::to_string(window_.instants) + " instants");
  } else if (!plant_alive) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::OK, "idle (no plant)");
  }
  // Independent of the loop's state: a plant that no longer takes the command is an error even
  // while the loop itself is fine (or idle because that plant went).
  if (command_.watch.lost()) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::ERROR,
                        "command topic " + command_pub_.getTopic() + ": no subscriber for " +
                            std::to_string(command_.watch.silentForS()) + " s");
  }
  window_ = Window{};
}

CounterSnapshot ActuatorNode::snapshot() {
  std::unique_lock<std::mutex> lock(mutex_);
  const ActuatorCounters& c = buffer_.counters();
  std::vector<std::pair<std::string, uint64_t>> out = {{"accepted", c.accepted}};
  for (int r = 0; r < static_cast<int>(DropReason::kCount); ++r) {
    out.emplace_back(std::string("dropped_") + toString(static_cast<DropReason>(r)), c.dropped[r]);
  }
  out.emplace_back("applied", c.applied);
  out.emplace_back("held", c.held);
  out.emplace_back("unknown_inputs", c.unknown_inputs);
  out.emplace_back("ticks_late", counters_.ticks_late);
  out.emplace_back("plant_sessions", grid_.sessions);
  out.emplace_back("dds_samples_lost", control_in_->samplesLost());
  for (const auto& m : counters_.measurement_rejected)
    out.emplace_back("measurement_rejected_" + m.first, m.second);
  out.emplace_back("rejected_bad_layout", rejectedBadLayout());
  out.emplace_back("clipped", output_.clipped());
  out.emplace_back("safe_state_entries", output_.safeStateEntries());
  out.emplace_back("safe_state_instants", output_.safeStateInstants());
  out.emplace_back("safe_state_plant_silent", counters_.plant_silent_commands);
  out.emplace_back("fallback_entries", output_.fallbackEntries());
  out.emplace_back("fallback_instants", output_.fallbackInstants());
  if (options_.output.fallback == FallbackMode::kLocalFeedback)
    out.emplace_back("fallback_states_missing", output_.fallbackStatesMissing());
  if (options_.command_output) out.emplace_back("command_subscriber_lost", command_.watch.losses());
  if (options_.apply_on_arrival) {
    out.emplace_back("arrivals_applied", arrivals_.applied);
    const double mean_s =
        arrivals_.applied ? arrivals_.delay_sum_s / static_cast<double>(arrivals_.applied) : 0;
    out.emplace_back("arrival_delay_mean_us", static_cast<uint64_t>(std::max(0.0, mean_s) * 1e6));
    out.emplace_back("arrival_delay_max_us",
                     static_cast<uint64_t>(std::max(0.0, arrivals_.delay_max_s) * 1e6));
  }
  // Published (by the base) outside the lock: the normal-priority thread must not hold what the
  // real-time loop threads wait for (priority inversion under load).
  return {grid_.session, out};
}

}  // namespace ncs
