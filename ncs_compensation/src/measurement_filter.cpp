#include "ncs_compensation/measurement_filter.h"

namespace ncs {

const char* toString(MeasurementVerdict verdict) {
  switch (verdict) {
    case MeasurementVerdict::kAccepted: return "accepted";
    case MeasurementVerdict::kNewSession: return "new_session";
    case MeasurementVerdict::kOlder: return "older";
    case MeasurementVerdict::kDuplicate: return "duplicate";
    case MeasurementVerdict::kMalformed: return "malformed";
    case MeasurementVerdict::kStaleSession: return "stale_session";
    case MeasurementVerdict::kCount: break;
  }
  return "unknown";
}

MeasurementVerdict MeasurementFilter::offer(uint64_t plant_session, int64_t k,
                                            const Eigen::VectorXd& x) {
  MeasurementVerdict v;
  if (x.size() != states_ || !x.allFinite()) {
    v = MeasurementVerdict::kMalformed;
  } else if (has_session_ && plant_session == session_) {
    v = k > newest_k_ ? MeasurementVerdict::kAccepted
        : k == newest_k_ ? MeasurementVerdict::kDuplicate : MeasurementVerdict::kOlder;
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
