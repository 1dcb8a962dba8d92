#include "ncs_compensation/monitor/delay_monitor.h"

#include <stdexcept>

#include "ncs_compensation/common/config_error.h"

namespace ncs {

namespace {

std::vector<int64_t> wideStates(const MarkovChain& chain) {
  return std::vector<int64_t>(chain.states().begin(), chain.states().end());
}

}  // namespace

void validateDelayMonitorOptions(const DelayMonitorOptions& o, const std::string& where_prefix) {
  auto where = [&](const std::string& key) { return where_prefix + key; };
  if (o.reference.size() == 0)
    throw ConfigError(where("states"), "(none)", "an age chain is required");
  std::string violation;
  if (!o.reference.respectsAgeStructure(&violation)) {
    throw ConfigError(where("transition_matrix"), violation, "ages grow by at most 1 per sample");
  }
  if (!(o.sampling_period_s > 0.0)) {
    throw ConfigError(where("sampling_period_s"), std::to_string(o.sampling_period_s),
                      "must be > 0");
  }
  if (o.window_samples < 2 || o.window_samples > 100000000) {
    throw ConfigError(where("window_s"), std::to_string(o.window_samples) + " samples",
                      "the window must hold 2 to 1e8 samples");
  }
  if (o.test_every_samples < 1) {
    throw ConfigError(where("test_period_s"), std::to_string(o.test_every_samples) + " samples",
                      "must be at least one sample");
  }
  if (o.min_transitions < 1 || o.min_transitions >= o.window_samples) {
    throw ConfigError(
        where("min_transitions"), std::to_string(o.min_transitions),
        "must be in [1, window samples - 1 = " + std::to_string(o.window_samples - 1) + "]");
  }
  if (!(o.false_alarms_per_hour > 0.0)) {
    throw ConfigError(where("false_alarms_per_hour"), std::to_string(o.false_alarms_per_hour),
                      "must be > 0");
  }
  if (!(alphaPerTest(o) < 1.0)) {
    throw ConfigError(where("false_alarms_per_hour"), std::to_string(o.false_alarms_per_hour),
                      "must be below the tests per hour, 3600 / test_period_s");
  }
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) {
    throw ConfigError(where("confidence"), std::to_string(o.confidence), "must be in (0, 1)");
  }
  if (!(o.hold_target >= 0.0 && o.hold_target <= 1.0)) {
    throw ConfigError(where("hold_target"), std::to_string(o.hold_target), "must be in [0, 1]");
  }
}

double alphaPerTest(const DelayMonitorOptions& o) {
  return o.false_alarms_per_hour * static_cast<double>(o.test_every_samples) * o.sampling_period_s /
         3600.0;
}

DelayMonitor::DelayMonitor(DelayMonitorOptions options)
    : options_(std::move(options)),
      alpha_(alphaPerTest(options_)),
      window_(wideStates(options_.reference), options_.window_samples) {
  validateDelayMonitorOptions(options_, "delay monitor: ");
}

std::optional<ChangeTest> DelayMonitor::add(int64_t k, int64_t age) {
  if (!window_.add(k, age)) return std::nullopt;
  if (++since_test_ < options_.test_every_samples) return std::nullopt;
  if (window_.counts().sum() < static_cast<double>(options_.min_transitions)) return std::nullopt;
  since_test_ = 0;
  last_test_ = likelihoodRatioTest(window_.counts(), options_.reference.transitionMatrix(), alpha_);
  ++tests_;
  if (last_test_->alarm) ++alarms_;
  return last_test_;
}

ChainEstimate DelayMonitor::estimate() const {
  return estimateAgeChain(window_.states(), window_.counts(), options_.confidence);
}

HorizonAdvice DelayMonitor::advice(const ChainEstimate& estimate) const {
  return horizonAdvice(estimate.states, estimate.stationary, window_.censoredInWindow() > 0,
                       options_.hold_target);
}

MonitorRunResult simulateMonitor(const DelayMonitorOptions& options, const MarkovChain& before,
                                 const MarkovChain& after, int64_t switch_k, int64_t samples,
                                 uint64_t seed) {
  if (before.states() != after.states()) {
    throw std::invalid_argument(
        "simulateMonitor: the chains before and after the switch have other states");
  }
  DelayMonitor monitor(options);
  Rng rng(seed);
  MonitorRunResult r;
  int index = MarkovChain::sampleIndex(before.stationary(), rng);
  bool alarming = false;
  for (int64_t k = 0; k < samples; ++k) {
    if (k > 0) index = (k < switch_k ? before : after).sampleNextIndex(index, rng);
    const auto test = monitor.add(k, before.states()[static_cast<size_t>(index)]);
    if (!test) continue;
    ++r.tests;
    if (k < switch_k) {
      ++r.tests_before_switch;
      if (test->alarm) ++r.alarms_before_switch;
      if (test->alarm && !alarming) ++r.episodes_before_switch;
      alarming = test->alarm;
    } else if (test->alarm && !r.first_alarm_after_switch) {
      r.first_alarm_after_switch = k;
    }
  }
  return r;
}

}  // namespace ncs
