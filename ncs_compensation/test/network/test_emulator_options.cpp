// Parsing and validation of the delay proxy options (config/delay_proxy.yaml is the manual).
#include <gtest/gtest.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/network/network_emulator.h"

namespace ncs {
namespace {

const std::string kBase = "stream: measurement\nsampling_period_s: 0.5\n";
const std::string kControl = "stream: control\nsampling_period_s: 0.5\n";
const std::string kAge =
    "delay: {model: age, states: [1, 2, 3], first_k: -4, "
    "transition_matrix: [[0.4, 0.6, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]}\n";

EmulatorOptions parse(const std::string& yaml) {
  return parseEmulatorOptions(YamlReader::fromString(yaml, "proxy.yaml"));
}

TEST(EmulatorOptions, TheManualIsThePaperAgeModelOnTheControlChannel) {
  const EmulatorOptions o =
      parseEmulatorOptions(YamlReader::fromFile(NCS_CONFIG_DIR "/delay_proxy.yaml"));
  const Scenario paper = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  EXPECT_EQ(o.stream, Stream::kControl);
  EXPECT_EQ(o.delay.model, DelayModelKind::kAge);
  EXPECT_EQ(o.seed, paper.seed);
  EXPECT_EQ(o.sampling_period_s, paper.sampling_period_s);
  EXPECT_EQ(o.delay.first_k, -paper.warmup_steps);
  EXPECT_EQ(o.delay.chain.states(), paper.age_chain.states());
  EXPECT_EQ(o.delay.chain.transitionMatrix(), paper.age_chain.transitionMatrix());
  EXPECT_EQ(o.delay.initial_index, paper.initial_age_index);
  EXPECT_EQ(o.actuator_phase, 0.5);
  EXPECT_EQ(o.loss.model, LossModelKind::kNone);
  EXPECT_EQ(o.duplication.probability, 0.0);
  EXPECT_EQ(o.reordering.probability, 0.0);
}

TEST(EmulatorOptions, DefaultsAndEveryModelsKeys) {
  EmulatorOptions o = parse(kBase);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_EQ(o.delay.model, DelayModelKind::kNone);
  EXPECT_EQ(o.loss.model, LossModelKind::kNone);

  o = parse(kBase +
            "seed: 42\nactuator_phase: 0.25\ndelay: {model: constant, delay_s: 0.2}\n"
            "loss: {model: bernoulli, probability: 0.1}\n"
            "duplication: {probability: 0.05, extra_delay_s: 0.01}\n"
            "reordering: {probability: 0.02, extra_delay_s: 0.3}\n");
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.actuator_phase, 0.25);
  EXPECT_EQ(o.delay.delay_s, 0.2);
  EXPECT_EQ(o.loss.probability, 0.1);
  EXPECT_EQ(o.duplication.extra_delay_s, 0.01);
  EXPECT_EQ(o.reordering.extra_delay_s, 0.3);

  o = parse(kBase + "delay: {model: iid, delays_s: [0.1, 0.2], probabilities: [0.25, 0.75]}");
  EXPECT_EQ(o.delay.delays_s, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(o.delay.probabilities(1), 0.75);

  o = parse(kBase +
            "delay: {model: markov, states_periods: [0.5, 2], transition_matrix: [[0.9, 0.1], "
            "[0.5, 0.5]], "
            "initial_state: 2}");
  EXPECT_EQ(o.delay.states_periods, (std::vector<double>{0.5, 2.0}));
  EXPECT_EQ(o.delay.initial_index, 1);
  EXPECT_EQ(o.delay.jitter_s, 0.0);

  o = parse(kControl + kAge);
  EXPECT_EQ(o.delay.first_k, -4);
  EXPECT_EQ(o.delay.initial_index, -1);

  o = parse(
      kBase +
      "delay: {model: trace, file: a.bag}\nloss: {model: gilbert_elliott, p_good_to_bad: 0.1, "
      "p_bad_to_good: 0.3}");
  EXPECT_EQ(o.delay.file, "a.bag");
  EXPECT_EQ(o.delay.topic, "proxy_events");
  EXPECT_EQ(o.delay.at_end, TraceAtEnd::kError);
  EXPECT_EQ(o.loss.loss_in_good, 0.0);
  EXPECT_EQ(o.loss.loss_in_bad, 1.0);
  EXPECT_EQ(toString(DelayModelKind::kIidTable), "iid");
  EXPECT_EQ(toString(Stream::kControl), "control");
  EXPECT_EQ(toString(LossModelKind::kGilbertElliott), "gilbert_elliott");
}

struct BadOption {
  std::string yaml;
  std::string where;  ///< after "proxy.yaml: "
  std::string value;  ///< substring of the value
  std::string rule;   ///< substring of the rule
};

TEST(EmulatorOptions, EveryBadValueNamesKeyValueAndRule) {
  const std::string P3 = "transition_matrix: [[0.4, 0.6, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]";
  const std::vector<BadOption> cases = {
      {"sampling_period_s: 0.5\n", "stream", "(missing)", "is required"},
      {"stream: sensor\nsampling_period_s: 0.5\n", "stream", "'sensor'",
       "one of: measurement, control"},
      {kBase + "seed: -1\n", "seed", "-1", ">= 0"},
      {kBase + "seed: 1.5\n", "seed", "'1.5'", "must be an integer"},
      {"stream: control\n", "sampling_period_s", "(missing)", "is required"},
      {"stream: control\nsampling_period_s: 0\n", "sampling_period_s", "0", "must be > 0"},
      {kBase + "actuator_phase: 1\n", "actuator_phase", "1", "must be in [0, 1)"},
      {kBase + "delays: {model: none}\n", "delays", "(key)", "not a known key"},
      {kBase + "delay: {model: gamma}\n", "delay.model", "'gamma'",
       "none, constant, iid, markov, age, trace"},
      {kBase + "delay: {delay_s: 0.1}\n", "delay.model", "(missing)", "is required"},
      {kBase + "delay: {model: constant}\n", "delay.delay_s", "(missing)", "is required"},
      {kBase + "delay: {model: constant, delay_s: -0.1}\n", "delay.delay_s", "-0.1",
       "finite and >= 0"},
      {kBase + "delay: {model: constant, delay_s: .nan}\n", "delay.delay_s", ".nan",
       "must be finite"},
      {kBase + "delay: {model: constant, delay_s: 0.1, jitter_s: 0.01}\n", "delay.jitter_s",
       "(key)", "belongs to another model; delay model 'constant' takes: model, delay_s"},
      {kBase + "delay: {model: constant, delay_sec: 0.1}\n", "delay.delay_sec", "(key)",
       "not a known key"},
      {kBase + "delay: {model: iid, delays_s: [0.1, 0.2, 0.3], probabilities: [0.5, 0.5]}\n",
       "delay.probabilities", "2 entries", "one probability per entry of delay.delays_s (3)"},
      {kBase + "delay: {model: iid, delays_s: [0.1, 0.2], probabilities: [0.5, 0.4]}\n",
       "delay.probabilities", "[0.5, 0.4]", "sums to 0.9"},
      {kBase + "delay: {model: iid, delays_s: [0.1, 0.2], probabilities: [-0.1, 1.1]}\n",
       "delay.probabilities[0]", "-0.1", "[0, 1]"},
      {kBase + "delay: {model: iid, delays_s: [0.1, -0.2], probabilities: [0.5, 0.5]}\n",
       "delay.delays_s[1]", "-0.2", ">= 0"},
      {kBase + "delay: {model: markov, states_periods: [1, 2, 3], transition_matrix: [[0.5, 0.5], "
               "[0.5, 0.5]]}\n",
       "delay.transition_matrix", "2x2", "must be 3x3"},
      {kBase + "delay: {model: markov, states_periods: [1, 2], transition_matrix: [[0.5, 0.5], "
               "[0.5, 0.4]]}\n",
       "delay.transition_matrix[1]", "0.4", "sum to 1"},
      {kBase + "delay: {model: markov, states_periods: [-1, 2], transition_matrix: [[0.5, 0.5], "
               "[0.5, 0.5]]}\n",
       "delay.states_periods[0]", "-1", ">= 0 (sampling periods)"},
      {kBase +
           "delay: {model: markov, states_periods: [1, 2], transition_matrix: [[1, 0], [0, 1]], "
           "jitter_s: -0.01}\n",
       "delay.jitter_s", "-0.01", ">= 0 (seconds)"},
      {kBase +
           "delay: {model: markov, states_periods: [1, 2], transition_matrix: [[1, 0], [0, 1]], "
           "initial_state: 0.7}\n",
       "delay.initial_state", "0.7", "one of delay.states_periods"},
      {kBase +
           "delay: {model: markov, states_periods: [1, 2], transition_matrix: [[1, 0], [0, 1]], "
           "first_k: 0}\n",
       "delay.first_k", "(key)", "belongs to another model; delay model 'markov' takes"},
      {kBase + kAge, "delay.model", "'age'", "control stream only"},
      {kControl + "delay: {model: age, states: [1, 2, 3], first_k: -4, "
                  "transition_matrix: [[0.4, 0.3, 0.3], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]}\n",
       "delay.transition_matrix", "[[0.4, 0.3, 0.3]",
       "P(1 -> 3) = 0.3 > 0, but an age can grow by at most one "
       "per step (r_{k+1} <= r_k + 1)"},
      {kControl + "delay: {model: age, states: [1, 2, 3], " + P3 + "}\n", "delay.first_k",
       "(missing)", "is required"},
      {kControl + "delay: {model: age, states: [-1, 2, 3], first_k: 0, " + P3 + "}\n",
       "delay.states", "-1", "integers >= 0"},
      {kControl + "delay: {model: age, states: [1, 2, 3], first_k: 0, initial_state: 4, " + P3 +
           "}\n",
       "delay.initial_state", "4", "one of delay.states"},
      {kControl + kAge + "loss: {model: bernoulli, probability: 0.1}\n", "loss.model",
       "'bernoulli'", "must be none with delay model 'age'"},
      {kControl + kAge + "reordering: {probability: 0.1, extra_delay_s: 0.2}\n",
       "reordering.probability", "0.1", "must be 0 with delay model 'age'"},
      {kBase + "delay: {model: trace, file: t.csv, at_end: stop}\n", "delay.at_end", "'stop'",
       "error, wrap"},
      {kBase + "delay: {model: trace}\n", "delay.file", "(missing)", "is required"},
      {kBase + "delay: {model: trace, file: t.csv, topic: ''}\n", "delay.topic", "''",
       "ProxyEvent topic"},
      {kBase + "loss: {model: sometimes}\n", "loss.model", "'sometimes'",
       "none, bernoulli, gilbert_elliott"},
      {kBase + "loss: {probability: 0.1}\n", "loss.model", "(missing)", "is required"},
      {kBase + "loss: {model: bernoulli, probability: 1.5}\n", "loss.probability", "1.5", "[0, 1]"},
      {kBase + "loss: {model: bernoulli}\n", "loss.probability", "(missing)", "is required"},
      {kBase + "loss: {model: gilbert_elliott, p_good_to_bad: 0.1, p_bad_to_good: -0.1}\n",
       "loss.p_bad_to_good", "-0.1", "[0, 1]"},
      {kBase + "loss: {model: gilbert_elliott, p_good_to_bad: 0.1, p_bad_to_good: 0.2, "
               "loss_in_bad: 2}\n",
       "loss.loss_in_bad", "2", "[0, 1]"},
      {kBase + "loss: {model: gilbert_elliott, probability: 0.1}\n", "loss.probability", "(key)",
       "belongs to another model; loss model 'gilbert_elliott'"},
      {kBase + "duplication: {probability: 2}\n", "duplication.probability", "2", "[0, 1]"},
      {kBase + "duplication: {probability: 0.1, extra_delay_s: -1}\n", "duplication.extra_delay_s",
       "-1", ">= 0"},
      {kBase + "duplication: {probability: 0.1, delay_s: 1}\n", "duplication.delay_s", "(key)",
       "not a known key"},
      {kBase + "duplication: {extra_delay_s: 0.1}\n", "duplication.probability", "(missing)",
       "is required"},
      {kBase + "reordering: {probability: 0.2}\n", "reordering.extra_delay_s", "0",
       "> 0 when reordering.probability > 0"},
      {kBase + "reordering: {probability: -0.2, extra_delay_s: 0.1}\n", "reordering.probability",
       "-0.2", "[0, 1]"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    try {
      parse(cases[i].yaml);
      ADD_FAILURE() << "case " << i << " was accepted:\n" << cases[i].yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.where(), "proxy.yaml: " + cases[i].where) << i << ": " << e.what();
      EXPECT_NE(e.value().find(cases[i].value), std::string::npos) << i << ": " << e.what();
      EXPECT_NE(e.rule().find(cases[i].rule), std::string::npos) << i << ": " << e.what();
    }
  }
}

TEST(EmulatorOptions, OptionsBuiltInCodeAreValidatedByTheEmulator) {
  EmulatorOptions o;
  o.sampling_period_s = -1.0;
  try {
    NetworkEmulator emulator(o);
    FAIL() << "accepted T = -1";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "EmulatorOptions.sampling_period_s");
    EXPECT_EQ(e.value(), "-1");
  }
  o = EmulatorOptions{};
  o.delay.model = DelayModelKind::kAge;  // empty chain, measurement stream
  EXPECT_THROW(NetworkEmulator emulator(o), ConfigError);
  o.stream = Stream::kControl;
  try {
    NetworkEmulator emulator(o);
    FAIL() << "accepted an age model without states";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "EmulatorOptions.delay.states");
  }
}

}  // namespace
}  // namespace ncs
