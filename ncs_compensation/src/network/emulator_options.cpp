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
