#include "ncs_compensation/model/setpoint_schedule.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

SetpointSchedule::SetpointSchedule(std::vector<SetpointStep> steps, int outputs,
                                   const std::string& where)
    : steps_(std::move(steps)), outputs_(outputs) {
  for (size_t i = 0; i < steps_.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (steps_[i].k < 0) {
      throw ConfigError(at + ".k", std::to_string(steps_[i].k),
                        "must be >= 0 (warm-up before k = 0 runs at h = 0)");
    }
    if (i > 0 && steps_[i].k <= steps_[i - 1].k) {
      throw ConfigError(at + ".k", std::to_string(steps_[i].k),
                        "steps must be strictly increasing in k");
    }
    if (steps_[i].value.size() != outputs) {
      throw ConfigError(at + ".value", vectorString(steps_[i].value),
                        "must have one entry per output (" + std::to_string(outputs) + ")");
    }
    if (!steps_[i].value.allFinite()) {
      throw ConfigError(at + ".value", vectorString(steps_[i].value), "entries must be finite");
    }
  }
}

SetpointSchedule SetpointSchedule::squareWave(double high, int64_t back_at_k) {
  return SetpointSchedule(
      {{0, Eigen::VectorXd::Constant(1, high)}, {back_at_k, Eigen::VectorXd::Zero(1)}}, 1,
      "square wave");
}

SetpointSchedule::ValueCheck SetpointSchedule::check(const Eigen::VectorXd& value) const {
  if (value.size() != outputs_) return ValueCheck::kWrongLength;
  if (!value.allFinite()) return ValueCheck::kNonFinite;
  return ValueCheck::kOk;
}

void SetpointSchedule::holdFrom(int64_t k, const Eigen::VectorXd& value, const std::string& where,
                                bool keep_earlier) {
  switch (check(value)) {
    case ValueCheck::kWrongLength:
      throw ConfigError(where, vectorString(value),
                        "must have one entry per output (" + std::to_string(outputs_) + ")");
    case ValueCheck::kNonFinite:
      throw ConfigError(where, vectorString(value), "entries must be finite");
    case ValueCheck::kOk:
      break;
  }
  holds_.erase(keep_earlier ? holds_.lower_bound(k) : holds_.begin(), holds_.end());
  holds_[k] = value;
}

void SetpointSchedule::setRestValue(const Eigen::VectorXd& value, const std::string& where) {
  switch (check(value)) {
    case ValueCheck::kWrongLength:
      throw ConfigError(where, std::to_string(value.size()) + " entries",
                        "must have one entry per output (" + std::to_string(outputs_) + ")");
    case ValueCheck::kNonFinite:
      throw ConfigError(where, vectorString(value), "entries must be finite");
    case ValueCheck::kOk:
      break;
  }
  rest_ = value.isZero(0.0) ? Eigen::VectorXd() : value;
}

Eigen::VectorXd SetpointSchedule::at(int64_t k) const {
  const auto hold = holds_.upper_bound(k);
  if (hold != holds_.begin()) return std::prev(hold)->second;
  Eigen::VectorXd value = rest_.size() ? rest_ : Eigen::VectorXd::Zero(outputs_);
  for (const auto& step : steps_) {
    if (step.k > k) break;
    value = step.value;
  }
  return value;
}

}  // namespace ncs
