// The checks of the delay proxy's options (config/delay_proxy.yaml): every value against its rule,
// refused with the key, the value and the rule (ConfigError).
#include <cmath>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/network/emulator_options.h"

namespace ncs {
namespace {

void checkNonNegative(double value, const std::string& where, const std::string& unit) {
  if (!std::isfinite(value) || value < 0.0) {
    throw ConfigError(where, formatDouble(value), "must be finite and >= 0 (" + unit + ")");
  }
}

void checkProbability(double value, const std::string& where) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    throw ConfigError(where, formatDouble(value), "must be a probability in [0, 1]");
  }
}

void checkInitialIndex(const DelayOptions& d, const WhereFunction& where) {
  if (d.initial_index < -1 || d.initial_index >= d.chain.size()) {
    throw ConfigError(where("delay.initial_state"), "index " + std::to_string(d.initial_index),
                      "must index a state of the chain (or -1 for a stationary draw)");
  }
}

void validateDelay(const EmulatorOptions& o, const WhereFunction& where) {
  const DelayOptions& d = o.delay;
  switch (d.model) {
    case DelayModelKind::kNone:
      break;
    case DelayModelKind::kConstant:
      checkNonNegative(d.delay_s, where("delay.delay_s"), "seconds");
      break;
    case DelayModelKind::kIidTable: {
      if (d.delays_s.empty())
        throw ConfigError(where("delay.delays_s"), "[]", "must list at least one delay");
      for (size_t i = 0; i < d.delays_s.size(); ++i) {
        checkNonNegative(d.delays_s[i], where("delay.delays_s") + "[" + std::to_string(i) + "]",
                         "seconds");
      }
      if (static_cast<size_t>(d.probabilities.size()) != d.delays_s.size()) {
        throw ConfigError(where("delay.probabilities"),
                          std::to_string(d.probabilities.size()) + " entries",
                          "needs one probability per entry of delay.delays_s (" +
                              std::to_string(d.delays_s.size()) + ")");
      }
      for (Eigen::Index i = 0; i < d.probabilities.size(); ++i) {
        checkProbability(d.probabilities(i),
                         where("delay.probabilities") + "[" + std::to_string(i) + "]");
      }
      const double sum = d.probabilities.sum();
      if (std::abs(sum - 1.0) > 1e-9) {
        throw ConfigError(where("delay.probabilities"), vectorString(d.probabilities),
                          "sums to " + formatDouble(sum) + "; must sum to 1 (within 1e-9)");
      }
      break;
    }
    case DelayModelKind::kMarkov: {
      if (d.states_periods.empty()) {
        throw ConfigError(where("delay.states_periods"), "[]",
                          "must list at least one delay state");
      }
      for (size_t i = 0; i < d.states_periods.size(); ++i) {
        checkNonNegative(d.states_periods[i],
                         where("delay.states_periods") + "[" + std::to_string(i) + "]",
                         "sampling periods");
      }
      if (static_cast<size_t>(d.chain.size()) != d.states_periods.size()) {
        throw ConfigError(where("delay.transition_matrix"), shapeString(d.chain.transitionMatrix()),
                          "needs one row and column per entry of delay.states_periods (" +
                              std::to_string(d.states_periods.size()) + ")");
      }
      checkNonNegative(d.jitter_s, where("delay.jitter_s"), "seconds");
      checkInitialIndex(d, where);
      break;
    }
    case DelayModelKind::kAge: {
      if (o.stream != Stream::kControl) {
        throw ConfigError(where("delay.model"), "'age'",
                          "the age model shapes the control stream only (needs stream: control)");
      }
      if (d.chain.size() == 0)
        throw ConfigError(where("delay.states"), "[]", "must list at least one age");
      for (int age : d.chain.states()) {
        if (age < 0)
          throw ConfigError(where("delay.states"), std::to_string(age), "ages must be >= 0");
      }
      std::string violation;
      if (!d.chain.respectsAgeStructure(&violation)) {
        throw ConfigError(where("delay.transition_matrix"),
                          matrixString(d.chain.transitionMatrix()), violation);
      }
      checkInitialIndex(d, where);
      if (d.switch_chain.size() > 0) {
        if (d.switch_chain.states() != d.chain.states()) {
          throw ConfigError(where("delay.switch_transition_matrix"),
                            std::to_string(d.switch_chain.size()) + " states",
                            "the chain after the switch has the states of delay.states");
        }
        if (!d.switch_chain.respectsAgeStructure(&violation)) {
          throw ConfigError(where("delay.switch_transition_matrix"),
                            matrixString(d.switch_chain.transitionMatrix()), violation);
        }
      }
      if (o.loss.model != LossModelKind::kNone) {
        throw ConfigError(where("loss.model"), "'" + toString(o.loss.model) + "'",
                          "must be none with delay model 'age': the age model fixes every release "
                          "instant, a lost packet would break the drawn age chain");
      }
      if (o.reordering.probability > 0.0) {
        throw ConfigError(where("reordering.probability"), formatDouble(o.reordering.probability),
                          "must be 0 with delay model 'age': holding a packet back would break the "
                          "drawn age chain");
      }
      break;
    }
    case DelayModelKind::kTrace:
      if (d.file.empty())
        throw ConfigError(where("delay.file"), "''", "must name a CSV or bag file");
      if (d.topic.empty())
        throw ConfigError(where("delay.topic"), "''", "must name the ProxyEvent topic");
      break;
  }
}

}  // namespace

void validateEmulatorOptions(const EmulatorOptions& o, const WhereFunction& where) {
  if (!std::isfinite(o.sampling_period_s) || o.sampling_period_s <= 0.0) {
    throw ConfigError(where("sampling_period_s"), formatDouble(o.sampling_period_s),
                      "must be > 0 (seconds)");
  }
  if (!std::isfinite(o.actuator_phase) || o.actuator_phase < 0.0 || o.actuator_phase >= 1.0) {
    throw ConfigError(where("actuator_phase"), formatDouble(o.actuator_phase),
                      "must be in [0, 1): the actuator ticks at t_k + actuator_phase * T");
  }
  const LossOptions& l = o.loss;
  if (l.model == LossModelKind::kBernoulli)
    checkProbability(l.probability, where("loss.probability"));
  if (l.model == LossModelKind::kGilbertElliott) {
    checkProbability(l.p_good_to_bad, where("loss.p_good_to_bad"));
    checkProbability(l.p_bad_to_good, where("loss.p_bad_to_good"));
    checkProbability(l.loss_in_good, where("loss.loss_in_good"));
    checkProbability(l.loss_in_bad, where("loss.loss_in_bad"));
  }
  checkProbability(o.duplication.probability, where("duplication.probability"));
  checkNonNegative(o.duplication.extra_delay_s, where("duplication.extra_delay_s"), "seconds");
  checkProbability(o.reordering.probability, where("reordering.probability"));
  checkNonNegative(o.reordering.extra_delay_s, where("reordering.extra_delay_s"), "seconds");
  if (o.reordering.probability > 0.0 && o.reordering.extra_delay_s <= 0.0) {
    throw ConfigError(where("reordering.extra_delay_s"), formatDouble(o.reordering.extra_delay_s),
                      "must be > 0 when reordering.probability > 0: a hold of 0 reorders nothing");
  }
  validateDelay(o, where);
}

}  // namespace ncs
