#include "ncs_compensation/fit/horizon_advice.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace ncs {

HorizonAdvice horizonAdvice(const std::vector<int64_t>& states, const Eigen::VectorXd& stationary,
                            bool top_censored, double hold_target, int min_h, int max_h) {
  if (static_cast<Eigen::Index>(states.size()) != stationary.size() || states.empty()) {
    throw std::invalid_argument("horizon advice: " + std::to_string(states.size()) +
                                " states but " + std::to_string(stationary.size()) +
                                " stationary probabilities");
  }
  if (min_h > max_h) throw std::invalid_argument("horizon advice: min_h > max_h");
  const auto top = std::max_element(states.begin(), states.end());
  const double pi_top = stationary(top - states.begin());
  HorizonAdvice advice;
  advice.hold_target = hold_target;
  for (int h = min_h; h <= max_h; ++h) {
    HoldProbability row;
    row.horizon = h;
    for (size_t i = 0; i < states.size(); ++i) {
      if (states[i] > h) row.p_held += stationary(static_cast<Eigen::Index>(i));
    }
    if (top_censored && h >= *top) {
      // The top state lumps ages >= s_max: anything from 0 up to its whole mass is held.
      row.p_held = pi_top;
      row.exact = false;
    }
    row.p_held = std::clamp(row.p_held, 0.0, 1.0);
    if (advice.smallest_h < 0 && row.p_held <= hold_target) advice.smallest_h = h;
    advice.table.push_back(row);
  }
  return advice;
}

std::string horizonAdviceText(const HorizonAdvice& advice) {
  std::string t = "horizon     P(held) = Pr{age > H} under the stationary distribution\n";
  char line[96];
  for (const HoldProbability& row : advice.table) {
    std::snprintf(line, sizeof(line), "  H = %2d    %s%.6g\n", row.horizon,
                  row.exact ? "" : "<= ", row.p_held);
    t += line;
  }
  std::snprintf(line, sizeof(line), "%.6g", advice.hold_target);
  t += std::string("  smallest H with P(held) <= ") + line + ": " +
       (advice.smallest_h < 0
            ? std::string("none up to H = ") +
                  std::to_string(advice.table.empty() ? 0 : advice.table.back().horizon)
            : std::to_string(advice.smallest_h)) +
       "\n";
  return t;
}

}  // namespace ncs
