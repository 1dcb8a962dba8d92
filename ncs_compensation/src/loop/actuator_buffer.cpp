#include "ncs_compensation/loop/actuator_buffer.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace ncs {

const char* toString(DropReason reason) {
  switch (reason) {
    case DropReason::kOlder:
      return "older";
    case DropReason::kDuplicate:
      return "duplicate";
    case DropReason::kMalformed:
      return "malformed";
    case DropReason::kFuture:
      return "future";
    case DropReason::kStaleSession:
      return "stale_session";
    case DropReason::kZeroStamp:
      return "zero_stamp";
    case DropReason::kFutureStamp:
      return "future_stamp";
    case DropReason::kPastStamp:
      return "past_stamp";
    case DropReason::kCount:
      break;
  }
  return "unknown";
}

const char* toString(ActuatorMode mode) {
  switch (mode) {
    case ActuatorMode::kCompensated:
      return "compensated";
    case ActuatorMode::kUncompensated:
      return "uncompensated";
    case ActuatorMode::kConsistent:
      return "consistent";
  }
  return "unknown";
}

uint64_t ActuatorCounters::droppedTotal() const {
  uint64_t total = 0;
  for (uint64_t d : dropped) total += d;
  return total;
}

ActuatorBuffer::ActuatorBuffer(int inputs, int horizon, ActuatorMode mode)
    : ActuatorBuffer(inputs, horizon, mode, ConsistentModel{}) {}

ActuatorBuffer::ActuatorBuffer(int inputs, int horizon, ActuatorMode mode, ConsistentModel model)
    : inputs_(inputs),
      horizon_(horizon),
      mode_(mode),
      last_applied_(Eigen::VectorXd::Zero(inputs)),
      rest_(Eigen::VectorXd::Zero(inputs)) {
  if (mode == ActuatorMode::kConsistent) {
    if (model.A.size() == 0) {
      throw std::invalid_argument("ActuatorBuffer: the consistent mode needs the nominal model");
    }
    if (model.inputSize() != inputs) {
      throw std::invalid_argument("ActuatorBuffer: model has " + std::to_string(model.inputSize()) +
                                  " inputs, buffer " + std::to_string(inputs));
    }
    correction_ = InputConsistentCorrection(std::move(model), horizon);
  }
}

void ActuatorBuffer::resetForPlantSession(uint64_t session) {
  plant_session_ = session;
  has_packet_ = false;
  packet_ = ControlPacket();
  last_applied_ = rest_;
  if (mode_ == ActuatorMode::kConsistent) correction_.reset();
}

void ActuatorBuffer::setRestValue(const Eigen::VectorXd& u) {
  if (u.size() != inputs_ || !u.allFinite()) {
    throw std::invalid_argument("ActuatorBuffer: rest value of " + std::to_string(u.size()) +
                                " entries for " + std::to_string(inputs_) + " inputs");
  }
  rest_ = u;
  if (!has_packet_) last_applied_ = rest_;
}

AcceptResult ActuatorBuffer::accept(const ControlPacket& packet, int64_t current_k) {
  AcceptResult result;
  auto drop = [&](DropReason reason) {
    ++counters_.dropped[static_cast<size_t>(reason)];
    result.reason = reason;
    return result;
  };
  if (packet.u.rows() != inputs_ || packet.u.cols() != horizon_ + 1 || !packet.u.allFinite()) {
    return drop(DropReason::kMalformed);
  }
  if (packet.stamp == StampVerdict::kZero) return drop(DropReason::kZeroStamp);
  if (packet.stamp == StampVerdict::kFuture) return drop(DropReason::kFutureStamp);
  if (packet.stamp == StampVerdict::kPast) return drop(DropReason::kPastStamp);
  if (plant_session_ != 0 && packet.plant_session != plant_session_) {
    return drop(DropReason::kStaleSession);
  }
  if (packet.source_k > current_k) return drop(DropReason::kFuture);
  if (has_packet_) {
    if (packet.source_k < packet_.source_k) return drop(DropReason::kOlder);
    if (packet.source_k == packet_.source_k) return drop(DropReason::kDuplicate);
  }
  packet_ = packet;
  has_packet_ = true;
  ++counters_.accepted;
  result.accepted = true;
  return result;
}

AppliedControl ActuatorBuffer::apply(int64_t k) {
  AppliedControl out = select(k);
  last_applied_ = out.u;
  if (mode_ == ActuatorMode::kConsistent) correction_.record(k, out.u);
  return out;
}

void ActuatorBuffer::recordOutput(int64_t k, const Eigen::VectorXd& u) {
  if (mode_ == ActuatorMode::kConsistent && u.size() == inputs_) correction_.record(k, u);
}

AppliedControl ActuatorBuffer::select(int64_t k) {
  AppliedControl out;
  out.k = k;
  ++counters_.applied;
  if (!has_packet_) {
    out.u = last_applied_;
    out.held = true;
    ++counters_.held;
    return out;
  }
  out.source_k = packet_.source_k;
  // A foreign source index near INT64_MIN would overflow k - s (undefined): such an age is
  // beyond any horizon, so it is held like a collapse.
  if (__builtin_sub_overflow(k, packet_.source_k, &out.age))
    out.age = std::numeric_limits<int64_t>::max();
  if (mode_ == ActuatorMode::kUncompensated) {
    out.u = packet_.u.col(0);
  } else if (out.age >= 0 && out.age <= horizon_) {
    out.u = mode_ == ActuatorMode::kConsistent
                ? correction_.control(packet_.u, packet_.source_k, k, &counters_.unknown_inputs)
                : Eigen::VectorXd(packet_.u.col(out.age));
  } else {
    // Network collapse (§3.3): nothing in the buffer is meant for instant k, keep the last value.
    out.u = last_applied_;
    out.held = true;
    ++counters_.held;
  }
  return out;
}

}  // namespace ncs
