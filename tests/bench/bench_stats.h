// Percentile summary shared by the benchmark probes (tests/bench): prints, asserts nothing.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace ncs_bench {

/// "n=N p50=… p99=… max=…" of @p seconds, in milliseconds (nearest-rank percentiles);
/// "n=0" when there is no sample.
inline std::string summaryMs(std::vector<double> seconds) {
  if (seconds.empty()) return "n=0";
  std::sort(seconds.begin(), seconds.end());
  auto rank = [&](double p) {
    size_t i = static_cast<size_t>(p * static_cast<double>(seconds.size()));
    return seconds[std::min(i, seconds.size() - 1)] * 1e3;
  };
  char buf[160];
  std::snprintf(buf, sizeof buf, "n=%zu p50=%.3f p99=%.3f max=%.3f", seconds.size(), rank(0.50),
                rank(0.99), seconds.back() * 1e3);
  return buf;
}

}  // namespace ncs_bench
