/**
 * @file fit_tool.h
 * @brief fit_delay_chain's command line, ROS-free: the ROS bag reader is passed in by the main
 *        (src/tools/fit_delay_chain_main.cpp), so that everything else is tested without ROS.
 */
#pragma once

#include <functional>
#include <string>

#include "ncs_compensation/fit/age_log_reader.h"

namespace ncs {

struct BagAges {
  AgeTally tally;
  std::string topic;  ///< the topic that was read (chosen by default or given)
};

/// Reads the ages of ncs_compensation/AppliedControl messages; @p topic empty = default topic.
using BagAgeReader =
    std::function<BagAges(const std::string& path, const std::string& topic, const KRange& k_range,
                          const ProgressCallback& progress)>;

/// The usage text, with options and exit codes.
const char* fitDelayChainUsage();

/// Runs the tool; returns its exit code (messages on stderr, the table on stdout).
int runFitDelayChain(int argc, char** argv, const BagAgeReader& read_bag);

}  // namespace ncs
