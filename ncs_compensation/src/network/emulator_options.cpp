#include "ncs_compensation/network/emulator_options.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {
namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

/// Refuses typos and keys that belong to another model than the selected one: both would
/// otherwise be silently ignored.
void rejectKeysOfOtherModels(const YamlReader& r, const std::string& what, const std::string& model,
                             const std::vector<std::string>& own,
                             const std::vector<std::string>& all) {
  for (const auto& entry : r.node()) {
    if (!entry.first.IsScalar())
      throw ConfigError(r.location(), "(complex key)", "keys must be plain names");
    const std::string key = entry.first.Scalar();
    if (std::find(own.begin(), own.end(), key) != own.end()) continue;
    const bool of_other_model = std::find(all.begin(), all.end(), key) != all.end();
    const std::string takes = what + " model '" + model + "' takes: " + join(own);
    throw ConfigError(
        r.where(key), "(key)",
        of_other_model ? "belongs to another model; " + takes : "is not a known key; " + takes);
  }
}

template <typename Kind>
Kind parseName(const std::string& text, const std::string& where,
               const std::vector<std::pair<std::string, Kind>>& names) {
  std::vector<std::string> list;
  for (const auto& [name, kind] : names) {
    if (text == name) return kind;
    list.push_back(name);
  }
  throw ConfigError(where, "'" + text + "'", "must be one of: " + join(list));
}

const std::vector<std::pair<std::string, DelayModelKind>>& delayModelNames() {
  static const std::vector<std::pair<std::string, DelayModelKind>> names = {
      {"none", DelayModelKind::kNone},    {"constant", DelayModelKind::kConstant},
      {"iid", DelayModelKind::kIidTable}, {"markov", DelayModelKind::kMarkov},
      {"age", DelayModelKind::kAge},      {"trace", DelayModelKind::kTrace}};
  return names;
}

const std::vector<std::pair<std::string, LossModelKind>>& lossModelNames() {
  static const std::vector<std::pair<std::string, LossModelKind>> names = {
      {"none", LossModelKind::kNone},
      {"bernoulli", LossModelKind::kBernoulli},
      {"gilbert_elliott", LossModelKind::kGilbertElliott}};
  return names;
}

DelayOptions parseDelay(const YamlReader& d) {
  static const std::vector<std::string> all = {"model",
                                               "delay_s",
                                               "delays_s",
                                               "probabilities",
                                               "states_periods",
                                               "states",
                                               "transition_matrix",
                                               "jitter_s",
                                               "initial_state",
                                               "first_k",
                                               "file",
                                               "at_end",
                                               "topic",
                                               "switch_at_k",
                                               "switch_transition_matrix"};
  DelayOptions o;
  const std::string model = d.getString("model");
  o.model = parseDelayModelKind(model, d.where("model"));
  switch (o.model) {
    case DelayModelKind::kNone:
      rejectKeysOfOtherModels(d, "delay", model, {"model"}, all);
      break;
    case DelayModelKind::kConstant:
      rejectKeysOfOtherModels(d, "delay", model, {"model", "delay_s"}, all);
      o.delay_s = d.getDouble("delay_s");
      break;
    case DelayModelKind::kIidTable: {
      rejectKeysOfOtherModels(d, "delay", model, {"model", "delays_s", "probabilities"}, all);
      const Eigen::VectorXd delays = d.getVector("delays_s");
      o.delays_s.assign(delays.data(), delays.data() + delays.size());
      o.probabilities = d.getVector("probabilities");
      break;
    }
    case DelayModelKind::kMarkov: {
      rejectKeysOfOtherModels(
          d, "delay", model,
          {"model", "states_periods", "transition_matrix", "jitter_s", "initial_state"}, all);
      const Eigen::VectorXd states = d.getVector("states_periods");
      o.states_periods.assign(states.data(), states.data() + states.size());
      std::vector<int> indices(o.states_periods.size());
      for (size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<int>(i);
      o.chain = MarkovChain(indices, d.getMatrix("transition_matrix"), d.location());
      o.jitter_s = d.getDouble("jitter_s", 0.0);
      if (d.has("initial_state")) {
        const double initial = d.getDouble("initial_state");
        const auto it = std::find(o.states_periods.begin(), o.states_periods.end(), initial);
        if (it == o.states_periods.end()) {
          throw ConfigError(d.where("initial_state"), formatDouble(initial),
                            "must be one of delay.states_periods");
        }
        o.initial_index = static_cast<int>(it - o.states_periods.begin());
      }
      break;
    }
    case DelayModelKind::kAge: {
      rejectKeysOfOtherModels(d, "delay", model,
                              {"model", "states", "transition_matrix", "initial_state", "first_k",
                               "switch_at_k", "switch_transition_matrix"},
                              all);
      std::vector<int> ages;
      for (int64_t age : d.getIntList("states")) {
        if (age < 0 || age > std::numeric_limits<int>::max()) {
          throw ConfigError(d.where("states"), std::to_string(age),
                            "ages must be integers >= 0 (sampling periods)");
        }
        ages.push_back(static_cast<int>(age));
      }
      o.chain = MarkovChain(ages, d.getMatrix("transition_matrix"), d.location());
      if (d.has("initial_state")) {
        const int64_t initial = d.getInt("initial_state");
        o.initial_index = initial < 0 || initial > std::numeric_limits<int>::max()
                              ? -1
                              : o.chain.indexOf(static_cast<int>(initial));
        if (o.initial_index < 0) {
          throw ConfigError(d.where("initial_state"), std::to_string(initial),
                            "must be one of delay.states");
        }
      }
      o.first_k = d.getInt("first_k");
      // A scheduled change of network (issue 16): the same ages, another matrix from k on.
      if (d.has("switch_at_k") != d.has("switch_transition_matrix")) {
        throw ConfigError(
            d.where(d.has("switch_at_k") ? "switch_transition_matrix" : "switch_at_k"), "(missing)",
            "switch_at_k and switch_transition_matrix go together");
      }
      if (d.has("switch_at_k")) {
        o.switch_at_k = d.getInt("switch_at_k");
        if (o.switch_at_k < o.first_k || o.switch_at_k > std::numeric_limits<int32_t>::max()) {
          throw ConfigError(d.where("switch_at_k"), std::to_string(o.switch_at_k),
                            "must be in [first_k, 2^31 - 1] (a sample index of the run)");
        }
        o.switch_chain = MarkovChain(ages, d.getMatrix("switch_transition_matrix"),
                                     d.where("switch_transition_matrix"));
      }
      break;
    }
    case DelayModelKind::kTrace: {
      rejectKeysOfOtherModels(d, "delay", model, {"model", "file", "at_end", "topic"}, all);
      o.file = d.getString("file");
      const std::string at_end = d.getString("at_end", "error");
      o.at_end = parseName<TraceAtEnd>(
          at_end, d.where("at_end"), {{"error", TraceAtEnd::kError}, {"wrap", TraceAtEnd::kWrap}});
      o.topic = d.getString("topic", o.topic);
      break;
    }
  }
  return o;
}

LossOptions parseLoss(const YamlReader& l) {
  static const std::vector<std::string> all = {"model",         "probability",  "p_good_to_bad",
                                               "p_bad_to_good", "loss_in_good", "loss_in_bad"};
  LossOptions o;
  const std::string model = l.getString("model");
  o.model = parseLossModelKind(model, l.where("model"));
  switch (o.model) {
    case LossModelKind::kNone:
      rejectKeysOfOtherModels(l, "loss", model, {"model"}, all);
      break;
    case LossModelKind::kBernoulli:
      rejectKeysOfOtherModels(l, "loss", model, {"model", "probability"}, all);
      o.probability = l.getDouble("probability");
      break;
    case LossModelKind::kGilbertElliott:
      rejectKeysOfOtherModels(
          l, "loss", model,
          {"model", "p_good_to_bad", "p_bad_to_good", "loss_in_good", "loss_in_bad"}, all);
      o.p_good_to_bad = l.getDouble("p_good_to_bad");
      o.p_bad_to_good = l.getDouble("p_bad_to_good");
      o.loss_in_good = l.getDouble("loss_in_good", o.loss_in_good);
      o.loss_in_bad = l.getDouble("loss_in_bad", o.loss_in_bad);
      break;
  }
  return o;
}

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

std::string toString(Stream stream) {
  return stream == Stream::kControl ? "control" : "measurement";
}

Stream parseStream(const std::string& text, const std::string& where) {
  return parseName<Stream>(text, where,
                           {{"measurement", Stream::kMeasurement}, {"control", Stream::kControl}});
}

std::string toString(DelayModelKind kind) {
  for (const auto& [name, k] : delayModelNames()) {
    if (k == kind) return name;
  }
  return "unknown";
}

DelayModelKind parseDelayModelKind(const std::string& text, const std::string& where) {
  return parseName(text, where, delayModelNames());
}

std::string toString(LossModelKind kind) {
  for (const auto& [name, k] : lossModelNames()) {
    if (k == kind) return name;
  }
  return "unknown";
}

LossModelKind parseLossModelKind(const std::string& text, const std::string& where) {
  return parseName(text, where, lossModelNames());
}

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

EmulatorOptions parseEmulatorOptions(const YamlReader& r) {
  r.rejectUnknownKeys({"stream", "seed", "sampling_period_s", "actuator_phase", "delay", "loss",
                       "duplication", "reordering"});
  EmulatorOptions o;
  o.stream = parseStream(r.getString("stream"), r.where("stream"));
  if (r.has("seed")) o.seed = r.getUnsigned("seed");
  o.sampling_period_s = r.getDouble("sampling_period_s");
  o.actuator_phase = r.getDouble("actuator_phase", o.actuator_phase);
  if (r.has("delay")) o.delay = parseDelay(r.child("delay"));
  if (r.has("loss")) o.loss = parseLoss(r.child("loss"));
  if (r.has("duplication")) {
    const YamlReader d = r.child("duplication");
    d.rejectUnknownKeys({"probability", "extra_delay_s"});
    o.duplication.probability = d.getDouble("probability");
    o.duplication.extra_delay_s = d.getDouble("extra_delay_s", o.duplication.extra_delay_s);
  }
  if (r.has("reordering")) {
    const YamlReader d = r.child("reordering");
    d.rejectUnknownKeys({"probability", "extra_delay_s"});
    o.reordering.probability = d.getDouble("probability");
    o.reordering.extra_delay_s = d.getDouble("extra_delay_s", o.reordering.extra_delay_s);
  }
  validateEmulatorOptions(o, [&r](const std::string& key) { return r.where(key); });
  return o;
}

}  // namespace ncs
