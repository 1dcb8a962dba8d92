/**
 * @file msg_conversions.h
 * @brief Conversions between the loop's messages and the core types, with validation.
 *
 * Arrays in messages are validated (length, finite values) before use (docs/design.md §3): a
 * message that does not fit becomes an empty/invalid core value that the core gate rejects and
 * counts.
 */
#pragma once

#include <ros/time.h>

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Counters.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/PacketReceipt.h"
#include "ncs_compensation/common/stamp_check.h"
#include "ncs_compensation/loop/actuator_buffer.h"

namespace ncs {

/// The vector in @p values, or an empty vector when it does not have @p size entries.
Eigen::VectorXd toVector(const std::vector<double>& values, int size);
std::vector<double> toStd(const Eigen::VectorXd& v);

/**
 * @brief X(k) of a measurement, or an empty vector when the message is malformed: x not n finite
 *        entries, or u_prev neither empty (first sample) nor q finite entries.
 */
Eigen::VectorXd measurementState(const ncs_compensation::Measurement& msg, int states, int inputs);
/// The applied value u of @p msg when it is @p inputs finite numbers, else an empty vector (the
/// plant and the run logger refuse it alike).
Eigen::VectorXd appliedInput(const ncs_compensation::AppliedControl& msg, int inputs);

/// checkStamp of @p stamp against the receiver's ros::Time::now().
StampVerdict checkSampleStamp(const ros::Time& stamp);

/// A receipt (stamped now) of one packet the receiver classified as @p verdict.
ncs_compensation::PacketReceipt receiptMsg(const std::string& stream, uint64_t session,
                                           uint64_t sequence, int64_t source_k,
                                           const std::string& verdict);

/**
 * @brief The core packet of a message. When the declared sizes disagree with the array length or
 *        with the expected (q, H), the matrix is left empty so ActuatorBuffer counts it malformed.
 */
ControlPacket fromMsg(const ncs_compensation::ControlPacket& msg, int inputs, int horizon);
/// Fills a packet message's arrays (column-major u) and ids; stamps are the caller's.
void toMsg(const ControlPacket& packet, ncs_compensation::ControlPacket* msg);

/// An AppliedControl message for a core decision.
ncs_compensation::AppliedControl toMsg(const AppliedControl& applied, uint64_t plant_session,
                                       uint64_t controller_session, bool deadline_miss,
                                       const ros::Time& stamp);

/// A Counters message.
ncs_compensation::Counters countersMsg(
    const std::string& node, uint64_t session,
    const std::vector<std::pair<std::string, uint64_t>>& counters);

/// A random, non-zero session id (a restarted process gets a new one).
uint64_t newSessionId();

}  // namespace ncs
