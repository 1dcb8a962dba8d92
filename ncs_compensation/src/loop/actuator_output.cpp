#include "ncs_compensation/loop/actuator_output.h"

#include <limits>
#include <stdexcept>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {

const char* toString(FallbackMode mode) {
  switch (mode) {
    case FallbackMode::kSafeCommand:
      return "safe_command";
    case FallbackMode::kHoldLast:
      return "hold_last";
    case FallbackMode::kLocalFeedback:
      return "local_feedback";
  }
  return "unknown";
}

const char* toString(OutputSource source) {
  switch (source) {
    case OutputSource::kBuffer:
      return "buffer";
    case OutputSource::kSafeCommand:
      return "safe_command";
    case OutputSource::kHoldLast:
      return "hold_last";
    case OutputSource::kLocalFeedback:
      return "local_feedback";
  }
  return "unknown";
}

ActuatorOutputOptions parseActuatorOutputOptions(const YamlReader& r, int inputs,
                                                 const Eigen::VectorXd& u_op) {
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
  const bool safe_is_u_op = !r.has("safe_command") && u_op.size() == inputs;
  if (safe_is_u_op) o.safe_command = u_op;
  for (int i = 0; i < inputs; ++i) {
    if (!(o.safe_command(i) >= o.u_min(i) && o.safe_command(i) <= o.u_max(i))) {
      throw ConfigError(r.where("safe_command") + "[" + std::to_string(i) + "]",
                        std::to_string(o.safe_command(i)) +
                            (safe_is_u_op ? " (default: the scenario's operating_point.u)" : ""),
                        "must be within [u_min, u_max]");
    }
  }
  const std::string fallback = r.getString("fallback", toString(o.fallback));
  bool known = false;
  for (FallbackMode m :
       {FallbackMode::kSafeCommand, FallbackMode::kHoldLast, FallbackMode::kLocalFeedback}) {
    if (fallback == toString(m)) {
      o.fallback = m;
      known = true;
    }
  }
  if (!known) {
    throw ConfigError(r.where("fallback"), "'" + fallback + "'",
                      "must be safe_command, hold_last or local_feedback");
  }
  if (o.fallback != FallbackMode::kSafeCommand && o.hold_timeout_s == 0) {
    throw ConfigError(r.where("fallback"), fallback + " with hold_timeout_s 0",
                      "the fallback is entered after hold_timeout_s without a fresh packet; with "
                      "0 (hold without limit) it could never engage: set hold_timeout_s > 0");
  }
  return o;
}

ActuatorOutput::ActuatorOutput(ActuatorOutputOptions options) : options_(std::move(options)) {
  if (options_.fallback == FallbackMode::kLocalFeedback &&
      options_.fallback_K.rows() != options_.safe_command.size()) {
    throw std::invalid_argument("ActuatorOutput: local_feedback needs K_fb with q rows, got " +
                                shapeString(options_.fallback_K));
  }
  if (options_.state_op.size() != 0 && (options_.state_op.size() != options_.fallback_K.cols() ||
                                        options_.u_op.size() != options_.safe_command.size())) {
    throw std::invalid_argument("ActuatorOutput: operating point of " +
                                std::to_string(options_.state_op.size()) + " states and " +
                                std::to_string(options_.u_op.size()) + " inputs for K_fb " +
                                shapeString(options_.fallback_K));
  }
  // Without an operating point it is zero: one formula, u_op − K_fb (X − X_op), which gives
  // −K_fb X exactly at zero.
  if (options_.fallback == FallbackMode::kLocalFeedback && options_.state_op.size() == 0) {
    options_.state_op = Eigen::VectorXd::Zero(options_.fallback_K.cols());
    options_.u_op = Eigen::VectorXd::Zero(options_.fallback_K.rows());
  }
}

void ActuatorOutput::reset(double now_s) {
  last_fresh_s_ = now_s;
  timer_started_ = true;
  in_fallback_ = false;
  missing_in_row_ = 0;
  last_output_.resize(0);  // a restarted plant starts at rest, without our last command
  last_source_ = OutputSource::kBuffer;
}

bool ActuatorOutput::fallbackDue(double now_s) const {
  return in_fallback_ || (options_.hold_timeout_s > 0 && timer_started_ &&
                          now_s - last_fresh_s_ >= options_.hold_timeout_s);
}

OutputDecision ActuatorOutput::decide(const AppliedControl& applied, double now_s,
                                      const Eigen::VectorXd* state) {
  OutputDecision out;
  if (!timer_started_) reset(now_s);
  const bool fresh = !applied.held && applied.age >= 0 && applied.age <= options_.horizon;
  if (fresh) {
    last_fresh_s_ = now_s;
    out.left_fallback = in_fallback_;
    in_fallback_ = false;
  } else if (fallbackDue(now_s)) {
    out.entered_fallback = !in_fallback_;
    if (out.entered_fallback) {
      ++fallback_entries_;
      missing_in_row_ = 0;
    }
    in_fallback_ = true;
  }
  if (in_fallback_) {
    fallback(state, &out);
  } else {
    clip(applied.u, &out);
  }
  out.entered_safe_state = out.safe_state && last_source_ != OutputSource::kSafeCommand;
  if (out.entered_safe_state) ++safe_entries_;
  if (out.safe_state) ++safe_instants_;
  last_output_ = out.u;
  last_source_ = out.source;
  return out;
}

void ActuatorOutput::fallback(const Eigen::VectorXd* state, OutputDecision* out) {
  out->fallback = true;
  ++fallback_instants_;
  switch (options_.fallback) {
    case FallbackMode::kSafeCommand:
      return safe(out);
    case FallbackMode::kHoldLast:
      return hold(out);
    case FallbackMode::kLocalFeedback:
      break;
  }
  if (state && state->size() == options_.fallback_K.cols() && state->allFinite()) {
    missing_in_row_ = 0;
    clip(options_.u_op - options_.fallback_K * (*state - options_.state_op), out);
    out->source = OutputSource::kLocalFeedback;
    return;
  }
  // No state of this instant: the plant keeps the last value for a few instants (a late or lost
  // sample), but a sensor that stays silent must not leave it there.
  out->state_missing = true;
  ++states_missing_;
  ++missing_in_row_;
  if (missing_in_row_ > options_.missing_state_limit) return safe(out);
  hold(out);
}

void ActuatorOutput::clip(const Eigen::VectorXd& u, OutputDecision* out) {
  out->u = u.cwiseMax(options_.u_min).cwiseMin(options_.u_max);
  out->clipped = out->u != u;
  if (out->clipped) ++clipped_;
}

void ActuatorOutput::safe(OutputDecision* out) {
  out->u = options_.safe_command;
  out->source = OutputSource::kSafeCommand;
  out->safe_state = true;
}

void ActuatorOutput::hold(OutputDecision* out) {
  if (last_output_.size() == 0) return safe(out);  // nothing output yet: nothing to hold
  out->u = last_output_;
  out->source = OutputSource::kHoldLast;
}

}  // namespace ncs
