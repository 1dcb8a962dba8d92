/**
 * @file delay_trace_bag.h
 * @brief Delay traces from bags of recorded ProxyEvent ground truth (the node's side of trace
 *        replay; the core reads CSV, see ncs_compensation/delay_trace.h).
 *
 * Built into the ncs_proxy_ros library only (rosbag); the core stays ROS-free.
 */
#pragma once

#include <string>
#include <vector>

#include "ncs_compensation/network/delay_trace.h"
#include "ncs_compensation/network/emulator_options.h"

namespace ncs {

/**
 * @brief Reads the per-packet delays of a recorded proxy from @p topic of the bag @p path.
 *
 * Messages of type ncs_compensation/ProxyEvent, or any type with the same fields (same MD5 sum).
 * One record per packet in arrival order (sorted by t_in, stable): "duplicate" events are skipped
 * (the copy is not a packet of its own); lost_* and trace_exhausted events become lost records;
 * every other event gives delay_s = intended_delay_s.
 * @throws ConfigError naming the file (and topic / message index), the value and the rule: file
 *         missing or not a bag, topic absent or of another type, events of more than one stream,
 *         a delivered event whose intended_delay_s is not finite and ≥ 0, or no record at all
 */
std::vector<TraceRecord> loadDelayTraceBag(const std::string& path, const std::string& topic);

/**
 * @brief The trace of delay model `trace`: a bag (file name ending in ".bag", topic delay.topic) or
 *        CSV (anything else). Returns no records for any other model.
 */
std::vector<TraceRecord> loadDelayTrace(const DelayOptions& delay);

}  // namespace ncs
