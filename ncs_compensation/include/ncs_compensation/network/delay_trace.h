/**
 * @file delay_trace.h
 * @brief Recorded per-packet delays for trace replay by the delay proxy (docs/delay_proxy.md).
 *
 * A trace is one record per packet in arrival order: the delay the packet had, or that it was
 * lost. It comes from a CSV file (loadDelayTraceCsv) or from a bag of recorded ProxyEvent ground
 * truth (loadDelayTraceBag in the ncs_proxy_ros library).
 */
#pragma once

#include <string>
#include <vector>

namespace ncs {

/// One packet of a delay trace.
struct TraceRecord {
  double delay_s =
      0.0;  ///< delay from proxy arrival to release, seconds, finite and ≥ 0 (ignored when lost)
  bool lost = false;  ///< the packet was lost
};

/**
 * @brief Reads a delay trace from CSV.
 *
 * The first line that is neither empty nor a comment ('#') is the header: comma-separated column
 * names, one of them `delay_s` (seconds), optionally `lost` (0 or 1); other columns are ignored
 * (a logged ground truth can be replayed as it is). Every record has as many fields as the header;
 * `delay_s` is a finite number ≥ 0, and may be empty or `nan` on a lost record.
 * @throws ConfigError naming "file:line", the value and the rule; also for a file without records
 */
std::vector<TraceRecord> loadDelayTraceCsv(const std::string& path);

/**
 * @brief Checks records given in code or read from a bag: delays finite and ≥ 0 unless lost, at
 *        least one record.
 * @throws ConfigError naming "<where>[index]"
 */
void validateTrace(const std::vector<TraceRecord>& trace, const std::string& where);

}  // namespace ncs
