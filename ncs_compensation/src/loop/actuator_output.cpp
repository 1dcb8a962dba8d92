#include "ncs_compensation/loop/actuator_output.h"

#include <limits>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {

ActuatorOutputOptions parseActuatorOutputOptions(const YamlReader& r, int inputs) {
  ActuatorOutputOptions o;
  const double inf = std::numeric_limits<double>::infinity();
  auto limits = [&](const char* key, double fallback) {
    if (!r.has(key)) return Eigen::VectorXd::Constant(inputs, fallback).eval();
    const Eigen::VectorXd v = r.getVector(key);
    if (v.size() != inputs) {
      throw ConfigError(r.where(key), std::to_string(v.size()) + " entries",
                        "must have q = " + std::to_string(inputs) + " entries (one per input)");
    }
    return v;
  };
  o.u_min = limits("u_min", -inf);
  o.u_max = limits("u_max", inf);
  for (int i = 0; i < inputs; ++i) {
    if (!(o.u_min(i) < o.u_max(i))) {
      throw ConfigError(
          r.where("u_min") + "[" + std::to_string(i) + "]", std::to_string(o.u_min(i)),
          "must be below u_max[" + std::to_string(i) + "] = " + std::to_string(o.u_max(i)));
    }
  }
  o.hold_timeout_s = r.getDouble("hold_timeout_s", o.hold_timeout_s);
  if (!(o.hold_timeout_s >= 0 && o.hold_timeout_s < 3600)) {
    throw ConfigError(r.where("hold_timeout_s"), std::to_string(o.hold_timeout_s),
                      "must be in [0, 3600) s (0: hold without limit)");
  }
  o.safe_command = limits("safe_command", 0.0);
  for (int i = 0; i < inputs; ++i) {
    if (!(o.safe_command(i) >= o.u_min(i) && o.safe_command(i) <= o.u_max(i))) {
      throw ConfigError(r.where("safe_command") + "[" + std::to_string(i) + "]",
                        std::to_string(o.safe_command(i)), "must be within [u_min, u_max]");
    }
  }
  return o;
}

ActuatorOutput::ActuatorOutput(ActuatorOutputOptions options) : options_(std::move(options)) {}

void ActuatorOutput::reset(double now_s) {
  last_fresh_s_ = now_s;
  timer_started_ = true;
  in_safe_state_ = false;
}

OutputDecision ActuatorOutput::decide(const AppliedControl& applied, double now_s) {
  OutputDecision out;
  if (!timer_started_) reset(now_s);
  const bool fresh = !applied.held && applied.age >= 0;
  if (fresh) {
    last_fresh_s_ = now_s;
    in_safe_state_ = false;
  } else if (options_.hold_timeout_s > 0 && now_s - last_fresh_s_ >= options_.hold_timeout_s) {
    out.entered_safe_state = !in_safe_state_;
    if (out.entered_safe_state) ++safe_entries_;
    in_safe_state_ = true;
  }
  if (in_safe_state_) {
    out.safe_state = true;
    out.u = options_.safe_command;
    ++safe_instants_;
    return out;
  }
  out.u = applied.u.cwiseMax(options_.u_min).cwiseMin(options_.u_max);
  out.clipped = out.u != applied.u;
  if (out.clipped) ++clipped_;
  return out;
}

}  // namespace ncs
