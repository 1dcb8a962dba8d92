#include "ncs_compensation/common/resource_bound.h"

#include <cstdio>

#include "ncs_compensation/common/config_error.h"

namespace ncs {

std::string formatBytes(double bytes) {
  const double mib = bytes / (1024.0 * 1024.0), gib = mib / 1024.0;
  char text[64];
  if (gib >= 1e4) {
    std::snprintf(text, sizeof text, "%.1e GiB", gib);
  } else if (gib >= 1.0) {
    std::snprintf(text, sizeof text, "%.1f GiB", gib);
  } else {
    std::snprintf(text, sizeof text, "%.1f MiB", mib);
  }
  return text;
}

void requireMemoryWithinBound(const std::string& where, const std::string& value, double bytes,
                              const std::string& what) {
  if (bytes <= kMemoryBoundBytes) return;
  throw ConfigError(where, value,
                    "needs an estimated " + formatBytes(bytes) + " of memory (" + what +
                        "), above the bound of " + formatBytes(kMemoryBoundBytes));
}

}  // namespace ncs
