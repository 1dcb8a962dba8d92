#include "ncs_compensation/evaluation/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ncs {
namespace {

StepMetrics stepMetrics(const std::vector<StepRecord>& rows, size_t begin, size_t end,
                        const Eigen::VectorXd& previous_setpoint) {
  StepMetrics m;
  m.start_k = rows[begin].k;
  m.end_k = rows[end - 1].k + 1;
  const Eigen::VectorXd target = rows[begin].setpoint;
  const Eigen::VectorXd delta = target - previous_setpoint;
  Eigen::Index channel = 0;
  m.change = delta.cwiseAbs().maxCoeff(&channel);
  for (size_t i = begin; i < end; ++i) {
    const Eigen::VectorXd e = rows[i].setpoint - rows[i].y;
    m.iae += e.cwiseAbs().sum();
    m.ise += e.squaredNorm();
  }
  const size_t tail = std::max<size_t>(1, (end - begin) / 10);
  double tail_sum = 0.0;
  for (size_t i = end - tail; i < end; ++i) tail_sum += target(channel) - rows[i].y(channel);
  m.steady_state_error = tail_sum / static_cast<double>(tail);
  if (m.change <= 0.0) {
    // Not a change of set-point (e.g. a repeated value): overshoot and settling are undefined.
    m.settling_steps = 0.0;
    return m;
  }
  const double sign = delta(channel) > 0 ? 1.0 : -1.0;
  double overshoot = 0.0;
  for (size_t i = begin; i < end; ++i) {
    overshoot = std::max(overshoot, sign * (rows[i].y(channel) - target(channel)) / m.change);
  }
  m.overshoot_pct = 100.0 * overshoot;
  // Settled from the first sample after which the error never leaves the band again.
  const double band = kSettlingBand * m.change;
  size_t settled_from = end;
  for (size_t i = end; i-- > begin;) {
    if (std::abs(target(channel) - rows[i].y(channel)) > band) break;
    settled_from = i;
  }
  m.settling_steps = settled_from == end ? std::numeric_limits<double>::quiet_NaN()
                                         : static_cast<double>(settled_from - begin);
  return m;
}

}  // namespace

RunMetrics computeMetrics(const LoopResult& result) {
  RunMetrics run;
  run.deadline_misses = result.deadline_misses;
  const auto& rows = result.rows;
  if (rows.empty()) return run;
  for (const auto& row : rows) {
    const Eigen::VectorXd e = row.setpoint - row.y;
    run.iae += e.cwiseAbs().sum();
    run.ise += e.squaredNorm();
    run.max_age = std::max(run.max_age, row.age);
    run.held_steps += row.held ? 1 : 0;
  }
  // Segments start where the set-point changes; the first starts at the first row, whose
  // predecessor is the warm-up set-point: 0, or C x_op with an operating point.
  const Eigen::Index p = rows.front().setpoint.size();
  Eigen::VectorXd previous =
      result.rest_setpoint.size() == p ? result.rest_setpoint : Eigen::VectorXd::Zero(p).eval();
  size_t begin = 0;
  for (size_t i = 1; i <= rows.size(); ++i) {
    if (i == rows.size() || rows[i].setpoint != rows[i - 1].setpoint) {
      run.steps.push_back(stepMetrics(rows, begin, i, previous));
      previous = rows[i - 1].setpoint;
      begin = i;
    }
  }
  for (const auto& step : run.steps) {
    if (step.change <= 0.0) continue;
    run.overshoot_pct = std::max(run.overshoot_pct, step.overshoot_pct);
    run.settling_steps = std::isnan(step.settling_steps) || std::isnan(run.settling_steps)
                             ? std::numeric_limits<double>::quiet_NaN()
                             : std::max(run.settling_steps, step.settling_steps);
  }
  return run;
}

}  // namespace ncs
