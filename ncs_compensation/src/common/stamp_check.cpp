#include "ncs_compensation/common/stamp_check.h"

#include <cmath>

namespace ncs {

const char* toString(StampVerdict verdict) {
  switch (verdict) {
    case StampVerdict::kPlausible:
      return "plausible";
    case StampVerdict::kZero:
      return "zero_stamp";
    case StampVerdict::kFuture:
      return "future_stamp";
    case StampVerdict::kPast:
      return "past_stamp";
    case StampVerdict::kCount:
      break;
  }
  return "unknown";
}

StampVerdict checkStamp(double stamp_s, double now_s, const StampLimits& limits) {
  if (stamp_s == 0.0) return StampVerdict::kZero;
  // Written so that a NaN stamp is never plausible.
  if (!(stamp_s <= now_s + limits.max_lead_s)) return StampVerdict::kFuture;
  if (!(stamp_s >= now_s - limits.max_age_s)) return StampVerdict::kPast;
  return StampVerdict::kPlausible;
}

}  // namespace ncs
