/**
 * @file measurement_filter.h
 * @brief The controller's gate for measurements (docs/design.md §1): only a measurement newer than
 *        any seen from the current plant session is predicted from.
 *
 * A new plant session (the plant restarted) starts over; measurements of a session that has been
 * replaced are stale and refused, so the controller never predicts from pre-restart states.
 */
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <set>

#include "ncs_compensation/common/stamp_check.h"

namespace ncs {

enum class MeasurementVerdict {
  kAccepted = 0,  ///< newest of the current session: predict from it
  kNewSession,    ///< first of a new plant session (also accepted)
  kOlder,         ///< older than the newest seen of this session
  kDuplicate,     ///< same k as the newest seen
  kMalformed,     ///< wrong size or non-finite state
  kStaleSession,  ///< from a plant session that has been replaced
  kZeroStamp,     ///< sample stamp zero (stamp_check.h)
  kFutureStamp,   ///< sample stamp too far ahead of the receiver's clock
  kPastStamp,     ///< sample stamp too far behind the receiver's clock
  kCount
};
const char* toString(MeasurementVerdict verdict);
inline bool isAccepted(MeasurementVerdict v) {
  return v == MeasurementVerdict::kAccepted || v == MeasurementVerdict::kNewSession;
}

class MeasurementFilter {
 public:
  /// @param states n, the expected size of X(k)
  explicit MeasurementFilter(int states) : states_(states) {}

  /**
   * @brief Classifies (and counts) one measurement. A malformed state or an implausible stamp
   *        (@p stamp, the receiver's checkStamp of t_k) is refused before the session logic, so
   *        it can neither start nor retire a plant session.
   */
  MeasurementVerdict offer(uint64_t plant_session, int64_t k, const Eigen::VectorXd& x,
                           StampVerdict stamp = StampVerdict::kPlausible);

  /// Count of each verdict so far.
  uint64_t count(MeasurementVerdict v) const { return counts_[static_cast<size_t>(v)]; }
  uint64_t currentSession() const { return session_; }

 private:
  int states_;
  bool has_session_ = false;
  uint64_t session_ = 0;
  int64_t newest_k_ = 0;
  std::set<uint64_t> retired_;
  std::array<uint64_t, static_cast<size_t>(MeasurementVerdict::kCount)> counts_{};
};

}  // namespace ncs
