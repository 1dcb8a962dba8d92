#include "ncs_compensation/loop/measurement_filter.h"

namespace ncs {

const char* toString(MeasurementVerdict verdict) {
  switch (verdict) {
    case MeasurementVerdict::kAccepted:
      return "accepted";
    case MeasurementVerdict::kNewSession:
      return "new_session";
    case MeasurementVerdict::kOlder:
      return "older";
    case MeasurementVerdict::kDuplicate:
      return "duplicate";
    case MeasurementVerdict::kMalformed:
      return "malformed";
    case MeasurementVerdict::kStaleSession:
      return "stale_session";
    case MeasurementVerdict::kZeroStamp:
      return "zero_stamp";
    case MeasurementVerdict::kFutureStamp:
      return "future_stamp";
    case MeasurementVerdict::kPastStamp:
      return "past_stamp";
    case MeasurementVerdict::kCount:
      break;
  }
  return "unknown";
}

MeasurementVerdict MeasurementFilter::offer(uint64_t plant_session, int64_t k,
                                            const Eigen::VectorXd& x, StampVerdict stamp) {
  MeasurementVerdict v;
  if (x.size() != states_ || !x.allFinite()) {
    v = MeasurementVerdict::kMalformed;
  } else if (stamp == StampVerdict::kZero) {
    v = MeasurementVerdict::kZeroStamp;
  } else if (stamp == StampVerdict::kFuture) {
    v = MeasurementVerdict::kFutureStamp;
  } else if (stamp == StampVerdict::kPast) {
    v = MeasurementVerdict::kPastStamp;
  } else if (has_session_ && plant_session == session_) {
    v = k > newest_k_    ? MeasurementVerdict::kAccepted
        : k == newest_k_ ? MeasurementVerdict::kDuplicate
                         : MeasurementVerdict::kOlder;
  } else if (retired_.count(plant_session)) {
    v = MeasurementVerdict::kStaleSession;
  } else {
    if (has_session_) retired_.insert(session_);
    has_session_ = true;
    session_ = plant_session;
    v = MeasurementVerdict::kNewSession;
  }
  if (isAccepted(v)) newest_k_ = k;
  ++counts_[static_cast<size_t>(v)];
  return v;
}

}  // namespace ncs
