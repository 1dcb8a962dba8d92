/**
 * @file nis_monitor.h
 * @brief The health test of the Kalman filter (issue 26 item 2): the mean of the normalized
 *        innovation squared over a window against its 99 % chi-square band.
 *
 * With the right model and noise levels the NIS of each update is χ²_p, independent between
 * samples, so the sum over N samples is χ²_{Np} and the mean lies in
 * [χ²_{Np}⁻¹(0.005), χ²_{Np}⁻¹(0.995)] / N with probability 0.99. Above the band: the filter is
 * over-confident (noise levels too small, a wrong model); below: the noise levels are too large.
 */
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ncs {

class NisMonitor {
 public:
  /**
   * @param measured p, the degrees of freedom of one NIS (≥ 1)
   * @param window   N samples of the mean (≥ 1)
   * @throws ConfigError naming @p where when window < 1 or measured < 1
   */
  NisMonitor(int measured, int64_t window, const std::string& where);

  void add(double nis);
  bool full() const { return count_ >= static_cast<int64_t>(values_.size()); }
  /// Mean over the last min(count, N) values (0 before the first).
  double mean() const;
  double lower() const { return lower_; }  ///< the band's lower end for the mean of N
  double upper() const { return upper_; }  ///< the band's upper end for the mean of N
  /// True while the window is not full or its mean lies in [lower, upper].
  bool inBand() const { return !full() || (mean() >= lower_ && mean() <= upper_); }
  int64_t window() const { return static_cast<int64_t>(values_.size()); }

 private:
  std::vector<double> values_;
  int64_t count_ = 0;
  double sum_ = 0.0;
  double lower_ = 0.0, upper_ = 0.0;
};

}  // namespace ncs
