#include "ncs_compensation/loop/sensor_sampler.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {

namespace {

JointField parseJointField(const std::string& text, const std::string& at) {
  const size_t slash = text.rfind('/');
  const char* rule = "must be joint/field with field position, velocity or effort";
  if (slash == std::string::npos || slash == 0) throw ConfigError(at, "'" + text + "'", rule);
  JointField out;
  out.joint = text.substr(0, slash);
  const std::string field = text.substr(slash + 1);
  if (field == "position") {
    out.field = JointField::kPosition;
  } else if (field == "velocity") {
    out.field = JointField::kVelocity;
  } else if (field == "effort") {
    out.field = JointField::kEffort;
  } else {
    throw ConfigError(at, "'" + text + "'", rule);
  }
  return out;
}

}  // namespace

SensorOptions parseSensorOptions(const YamlReader& r, int states, bool measured_entries) {
  SensorOptions o;
  const std::string type = r.getString("input_type", "joint_state");
  const std::string count_rule =
      measured_entries ? "must list exactly p = " + std::to_string(states) +
                             " entries (the measured entries: the rows of the scenario's "
                             "estimator.C), in C's row order"
                       : "must list exactly n = " + std::to_string(states) +
                             " entries (the model's state size), in the model's order";
  if (type == "joint_state") {
    o.input_type = SensorInputType::kJointState;
    if (!r.has("state"))
      throw ConfigError(r.where("state"), "(missing)", "is required with input_type joint_state");
    const YAML::Node n = r.node()["state"];
    if (!n.IsSequence()) throw ConfigError(r.where("state"), "(not a list)", count_rule);
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string at = r.where("state") + "[" + std::to_string(i) + "]";
      if (!n[i].IsScalar()) throw ConfigError(at, "(not a string)", "must be joint/field");
      o.state.push_back(parseJointField(n[i].as<std::string>(), at));
    }
    if (static_cast<int>(o.state.size()) != states) {
      throw ConfigError(r.where("state"), std::to_string(o.state.size()) + " entries", count_rule);
    }
    if (r.has("indices"))
      throw ConfigError(r.where("indices"), "(set)", "only for input_type float64_multi_array");
  } else if (type == "float64_multi_array") {
    o.input_type = SensorInputType::kFloat64MultiArray;
    o.indices = r.getIntList("indices");
    if (static_cast<int>(o.indices.size()) != states) {
      throw ConfigError(r.where("indices"), std::to_string(o.indices.size()) + " entries",
                        count_rule);
    }
    for (size_t i = 0; i < o.indices.size(); ++i) {
      if (o.indices[i] < 0 || o.indices[i] > 65535) {
        throw ConfigError(r.where("indices") + "[" + std::to_string(i) + "]",
                          std::to_string(o.indices[i]), "must be an index into data, 0..65535");
      }
    }
    if (r.has("state"))
      throw ConfigError(r.where("state"), "(set)", "only for input_type joint_state");
  } else {
    throw ConfigError(r.where("input_type"), "'" + type + "'",
                      "must be joint_state or float64_multi_array");
  }
  o.max_input_age_s = r.getDouble("max_input_age_s", o.max_input_age_s);
  if (!(o.max_input_age_s > 0 && o.max_input_age_s < 3600)) {
    throw ConfigError(r.where("max_input_age_s"), std::to_string(o.max_input_age_s),
                      "must be in (0, 3600) s");
  }
  o.start_delay_s = r.getDouble("start_delay_s", o.start_delay_s);
  if (!(o.start_delay_s >= 0 && o.start_delay_s < 3600)) {
    throw ConfigError(r.where("start_delay_s"), std::to_string(o.start_delay_s),
                      "must be in [0, 3600) s");
  }
  o.connection_timeout_s = r.getDouble("connection_timeout_s", o.connection_timeout_s);
  if (!(o.connection_timeout_s > 0 && o.connection_timeout_s < 3600)) {
    throw ConfigError(r.where("connection_timeout_s"), std::to_string(o.connection_timeout_s),
                      "must be in (0, 3600) s");
  }
  o.expected_subscribers =
      static_cast<int>(r.getInt("expected_subscribers", o.expected_subscribers));
  if (o.expected_subscribers < 0 || o.expected_subscribers > 100) {
    throw ConfigError(r.where("expected_subscribers"), std::to_string(o.expected_subscribers),
                      "must be in 0..100");
  }
  return o;
}

const char* toString(InputDrop reason) {
  switch (reason) {
    case InputDrop::kUnknownJoint:
      return "unknown_joint";
    case InputDrop::kWrongCount:
      return "wrong_count";
    case InputDrop::kNonFinite:
      return "non_finite";
    case InputDrop::kCount:
      break;
  }
  return "unknown";
}

const char* toString(AppliedDrop reason) {
  switch (reason) {
    case AppliedDrop::kStale:
      return "stale";
    case AppliedDrop::kDuplicate:
      return "duplicate";
    case AppliedDrop::kMalformed:
      return "malformed";
    case AppliedDrop::kFuture:
      return "future";
    case AppliedDrop::kCount:
      break;
  }
  return "unknown";
}

SensorSampler::SensorSampler(SensorOptions options, int states, int inputs)
    : options_(std::move(options)), states_(states), last_u_(Eigen::VectorXd::Zero(inputs)) {}

std::optional<Eigen::VectorXd> SensorSampler::fromJointState(const JointStateView& msg,
                                                             InputDrop* reason) {
  auto drop = [&](InputDrop r) -> std::optional<Eigen::VectorXd> {
    ++input_dropped_[static_cast<size_t>(r)];
    if (reason) *reason = r;
    return std::nullopt;
  };
  Eigen::VectorXd x(states_);
  for (int i = 0; i < states_; ++i) {
    const JointField& e = options_.state[i];
    size_t j = 0;
    while (j < msg.name->size() && (*msg.name)[j] != e.joint) ++j;
    if (j == msg.name->size()) return drop(InputDrop::kUnknownJoint);
    // JointState: each field array is empty or has one entry per name.
    const std::vector<double>& values = *msg.fields[e.field];
    if (values.size() != msg.name->size()) return drop(InputDrop::kWrongCount);
    x(i) = values[j];
  }
  if (!x.allFinite()) return drop(InputDrop::kNonFinite);
  return x;
}

std::optional<Eigen::VectorXd> SensorSampler::fromArray(const std::vector<double>& data,
                                                        InputDrop* reason) {
  auto drop = [&](InputDrop r) -> std::optional<Eigen::VectorXd> {
    ++input_dropped_[static_cast<size_t>(r)];
    if (reason) *reason = r;
    return std::nullopt;
  };
  Eigen::VectorXd x(states_);
  for (int i = 0; i < states_; ++i) {
    const size_t idx = static_cast<size_t>(options_.indices[i]);
    if (idx >= data.size()) return drop(InputDrop::kWrongCount);
    x(i) = data[idx];
  }
  if (!x.allFinite()) return drop(InputDrop::kNonFinite);
  return x;
}

void SensorSampler::offer(const Eigen::VectorXd& x, double receipt_s) {
  ++inputs_;
  newest_ = x;
  newest_receipt_s_ = receipt_s;
}

SensorTake SensorSampler::take(double t_k_s) {
  SensorTake out;
  if (newest_) out.input_age_s = t_k_s - newest_receipt_s_;
  if (newest_ && out.input_age_s <= options_.max_input_age_s) {
    out.x = *newest_;
    in_stale_episode_ = false;
    ++samples_;
    return out;
  }
  ++stale_input_;
  out.stale_episode_started = !in_stale_episode_;
  in_stale_episode_ = true;
  return out;
}

bool SensorSampler::recordApplied(int64_t k, const Eigen::VectorXd& u, int64_t current_k) {
  ++applied_received_;
  auto drop = [&](AppliedDrop r) {
    ++applied_dropped_[static_cast<size_t>(r)];
    return false;
  };
  if (u.size() != last_u_.size() || !u.allFinite()) return drop(AppliedDrop::kMalformed);
  // The value for k acts from t_k: an instant later than the next one to sample is not the
  // actuator's, one already reported as u_prev is stale.
  if (k > current_k + 1) return drop(AppliedDrop::kFuture);
  if (k < current_k) return drop(AppliedDrop::kStale);
  if (applied_.count(k)) return drop(AppliedDrop::kDuplicate);
  applied_[k] = u;
  return true;
}

PrevInput SensorSampler::prevInput(int64_t k) {
  PrevInput out;
  const auto it = applied_.find(k - 1);
  if (it != applied_.end()) {
    last_u_ = it->second;
  } else {
    out.deadline_miss = true;
    ++prev_missing_;
  }
  out.u = last_u_;
  applied_.erase(applied_.begin(), applied_.upper_bound(k - 1));
  return out;
}

std::vector<std::pair<std::string, uint64_t>> SensorSampler::counters() const {
  std::vector<std::pair<std::string, uint64_t>> out = {{"inputs", inputs_}};
  for (int r = 0; r < static_cast<int>(InputDrop::kCount); ++r) {
    out.emplace_back(std::string("input_dropped_") + toString(static_cast<InputDrop>(r)),
                     input_dropped_[r]);
  }
  out.emplace_back("samples", samples_);
  out.emplace_back("stale_input", stale_input_);
  out.emplace_back("applied_received", applied_received_);
  for (int r = 0; r < static_cast<int>(AppliedDrop::kCount); ++r) {
    out.emplace_back(std::string("applied_") + toString(static_cast<AppliedDrop>(r)),
                     applied_dropped_[r]);
  }
  out.emplace_back("prev_input_missing", prev_missing_);
  return out;
}

}  // namespace ncs
