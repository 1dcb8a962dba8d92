/**
 * @file applied_control_bag.h
 * @brief AppliedControl messages of a bag in either version: the current one (2, with
 *        `fallback`, msg/AppliedControl.msg) and version 1, recorded before it (md5
 *        kAppliedControlV1Md5). bag_to_results and fit_delay_chain read both; `rosbag fix` with
 *        migration_rules/AppliedControl.bmr upgrades a bag for everything else (rosbag play into
 *        the run logger or ncs watch; docs/reports.md "Older bags").
 */
#pragma once

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <rosbag/message_instance.h>
#include <std_msgs/Header.h>

#include <string>
#include <vector>

#include "ncs_compensation/AppliedControl.h"

namespace ncs {

/// md5 of ncs_compensation/AppliedControl version 1 (the fields up to safe_state).
constexpr const char* kAppliedControlV1Md5 = "4a33a2adec45329ad61ecf413cd8aba1";

/// ncs_compensation/AppliedControl version 1, as older bags hold it (read; tests write it).
struct AppliedControlV1 {
  std_msgs::Header header;
  uint64_t plant_session = 0;
  uint64_t controller_session = 0;
  int64_t k = 0;
  std::vector<double> u;
  int64_t age = 0;
  int64_t source_k = 0;
  uint8_t held = 0;
  uint8_t deadline_miss = 0;
  uint8_t clipped = 0;
  uint8_t safe_state = 0;
};

/// The current version of a version-1 message: `fallback` is FALLBACK_SAFE_COMMAND where it was
/// in the safe state (version 1's only fallback), else FALLBACK_NONE.
ncs_compensation::AppliedControl upgrade(const AppliedControlV1& v1);

/// True when @p md5 is one of the versions this build reads.
bool readableAppliedControl(const std::string& md5);

/// The message of @p m in the current version, or null when it is neither version.
boost::shared_ptr<const ncs_compensation::AppliedControl> instantiateApplied(
    const rosbag::MessageInstance& m);

}  // namespace ncs

namespace ros {
namespace message_traits {

template <>
struct MD5Sum<ncs::AppliedControlV1> {
  static const char* value() { return ncs::kAppliedControlV1Md5; }
  static const char* value(const ncs::AppliedControlV1&) { return value(); }
};
template <>
struct DataType<ncs::AppliedControlV1> {
  static const char* value() { return "ncs_compensation/AppliedControl"; }
  static const char* value(const ncs::AppliedControlV1&) { return value(); }
};
template <>
struct Definition<ncs::AppliedControlV1> {
  // The full text version 1 was recorded with (rosbag fix rebuilds the old class from it).
  static const char* value() {
    return "# What the actuator applied at sample k (docs/design.md §1): one message per sampling "
           "instant.\n"
           "Header header            # header.stamp = actual actuation instant\n"
           "uint64 plant_session\n"
           "uint64 controller_session  # of the buffered packet (0 when none)\n"
           "int64 k                  # sample index\n"
           "float64[] u              # value applied during [t_k, t_k+1), q entries\n"
           "int64 age                # r_k = k - source_k, the paper's Markov delay; -1 when no "
           "packet yet\n"
           "int64 source_k           # s of the buffered packet\n"
           "bool held                # hold-last was used (r_k > H, or no packet yet)\n"
           "bool deadline_miss       # the actuator tick came too late for instant k\n"
           "bool clipped             # some entry of u was clipped to the actuator's [u_min, "
           "u_max]\n"
           "bool safe_state          # u is the safe command: no packet with age <= H applied for "
           "hold_timeout_s\n"
           "\n"
           "================================================================================\n"
           "MSG: std_msgs/Header\n"
           "# Standard metadata for higher-level stamped data types.\n"
           "# This is generally used to communicate timestamped data \n"
           "# in a particular coordinate frame.\n"
           "# \n"
           "# sequence ID: consecutively increasing ID \n"
           "uint32 seq\n"
           "#Two-integer timestamp that is expressed as:\n"
           "# * stamp.sec: seconds (stamp_secs) since epoch (in Python the variable is called "
           "'secs')\n"
           "# * stamp.nsec: nanoseconds since stamp_secs (in Python the variable is called "
           "'nsecs')\n"
           "# time-handling sugar is provided by the client library\n"
           "time stamp\n"
           "#Frame this data is associated with\n"
           "string frame_id\n";
  }
  static const char* value(const ncs::AppliedControlV1&) { return value(); }
};
template <>
struct HasHeader<ncs::AppliedControlV1> : TrueType {};

}  // namespace message_traits

namespace serialization {

template <>
struct Serializer<ncs::AppliedControlV1> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.plant_session);
    stream.next(m.controller_session);
    stream.next(m.k);
    stream.next(m.u);
    stream.next(m.age);
    stream.next(m.source_k);
    stream.next(m.held);
    stream.next(m.deadline_miss);
    stream.next(m.clipped);
    stream.next(m.safe_state);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization
}  // namespace ros
