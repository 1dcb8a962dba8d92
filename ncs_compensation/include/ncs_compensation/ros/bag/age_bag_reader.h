/**
 * @file age_bag_reader.h
 * @brief Ages r_k from ncs_compensation/AppliedControl messages in a ROS bag (rosbag C++ API).
 *
 * The one ROS-using piece of fit_delay_chain. Messages with age -1 ("no packet yet", start-up)
 * are skipped and counted (AgeTally::no_packet); any other negative age is an error. A change of
 * plant_session starts a new segment: no transition is scored across it.
 */
#pragma once

#include <string>

#include "ncs_compensation/fit/fit_tool.h"

namespace ncs {

/// Last name components of the default topic: the compensated loop's actuator output.
constexpr const char* kDefaultAppliedTopicSuffix = "compensated/actuator/applied";

/**
 * @param topic empty: the AppliedControl topic whose name ends in /compensated/actuator/applied
 *              (whole components, so not .../uncompensated/actuator/applied), else the only
 *              AppliedControl topic
 * @throws AgeInputError kMissingFile, kNotABag, kUnindexedBag, kTruncatedBag (with the number of
 *         complete messages found before the cut), kWrongType, kNoTopic, kNegativeAge, kMalformed
 */
BagAges readAgeBag(const std::string& path, const std::string& topic, const KRange& k_range,
                   const ProgressCallback& progress);

}  // namespace ncs
