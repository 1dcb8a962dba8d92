#include "ncs_compensation/monitor/age_window.h"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace ncs {

AgeWindow::AgeWindow(std::vector<int64_t> states, int64_t window_samples)
    : states_(std::move(states)), window_(window_samples) {
  if (states_.empty()) throw std::invalid_argument("age window: no states");
  if (std::set<int64_t>(states_.begin(), states_.end()).size() != states_.size()) {
    throw std::invalid_argument("age window: repeated state values");
  }
  if (window_ < 2) {
    throw std::invalid_argument("age window: window_samples = " + std::to_string(window_) +
                                " must be >= 2 (one transition)");
  }
  top_ = static_cast<int>(std::max_element(states_.begin(), states_.end()) - states_.begin());
  const auto n = static_cast<Eigen::Index>(states_.size());
  counts_ = Eigen::MatrixXd::Zero(n, n);
}

int AgeWindow::stateIndex(int64_t age, bool* censored) const {
  if (censored) *censored = false;
  if (age < 0) return -1;
  if (age > states_[static_cast<size_t>(top_)]) {
    if (censored) *censored = true;
    return top_;
  }
  const auto it = std::find(states_.begin(), states_.end(), age);
  return it == states_.end() ? -1 : static_cast<int>(it - states_.begin());
}

bool AgeWindow::add(int64_t k, int64_t age) {
  if (!window_obs_.empty() && k <= window_obs_.back().k) {
    ++counters_.out_of_order;
    return false;
  }
  ++counters_.samples;
  Observation obs{k, age, -1, false};
  obs.index = stateIndex(age, &obs.censored);
  if (age < 0) {
    ++counters_.no_packet;
  } else if (obs.index < 0) {
    ++counters_.not_a_state;
  }
  if (obs.censored) ++counters_.censored;
  if (!window_obs_.empty()) {
    const Observation& last = window_obs_.back();
    if (k - last.k > 1) {
      ++counters_.gaps;
      counters_.missing += k - last.k - 1;
    } else if (last.index >= 0 && obs.index >= 0) {
      counts_(last.index, obs.index) += 1.0;
    }
  }
  window_obs_.push_back(obs);
  if (obs.index >= 0) ++in_window_states_;
  if (obs.censored) ++in_window_censored_;
  // Evict what fell out of (k − W, k]; the pair to its successor leaves with it.
  while (window_obs_.front().k <= k - window_) {
    const Observation old = window_obs_.front();
    window_obs_.pop_front();
    const Observation& next = window_obs_.front();
    if (next.k == old.k + 1 && old.index >= 0 && next.index >= 0) {
      counts_(old.index, next.index) -= 1.0;
    }
    if (old.index >= 0) --in_window_states_;
    if (old.censored) --in_window_censored_;
  }
  return true;
}

std::vector<std::pair<int64_t, int64_t>> AgeWindow::observations() const {
  std::vector<std::pair<int64_t, int64_t>> out;
  out.reserve(window_obs_.size());
  for (const Observation& o : window_obs_) out.emplace_back(o.k, o.age);
  return out;
}

}  // namespace ncs
