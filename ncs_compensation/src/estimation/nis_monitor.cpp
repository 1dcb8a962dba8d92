#include "ncs_compensation/estimation/nis_monitor.h"

#include <algorithm>
#include <cmath>

#include "ncs_compensation/common/chi_square.h"
#include "ncs_compensation/common/config_error.h"

namespace ncs {

NisMonitor::NisMonitor(int measured, int64_t window, const std::string& where) {
  if (measured < 1) {
    throw ConfigError(where, std::to_string(measured), "needs at least one measured entry");
  }
  if (window < 1 || window > 10000000) {
    throw ConfigError(where, std::to_string(window), "must be in [1, 10000000] samples");
  }
  values_.assign(static_cast<size_t>(window), 0.0);
  const double dof = static_cast<double>(measured) * static_cast<double>(window);
  lower_ = chiSquareQuantile(0.005, dof) / static_cast<double>(window);
  upper_ = chiSquareQuantile(0.995, dof) / static_cast<double>(window);
}

void NisMonitor::add(double nis) {
  const size_t slot = static_cast<size_t>(count_ % static_cast<int64_t>(values_.size()));
  sum_ += nis - values_[slot];
  values_[slot] = nis;
  ++count_;
  // Renew the running sum once per window: no drift from rounding over a long run.
  if (slot + 1 == values_.size()) {
    sum_ = 0.0;
    for (double v : values_) sum_ += v;
  }
}

double NisMonitor::mean() const {
  const int64_t n = std::min<int64_t>(count_, window());
  return n == 0 ? 0.0 : sum_ / static_cast<double>(n);
}

}  // namespace ncs
