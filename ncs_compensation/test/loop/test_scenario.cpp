#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "loop/continuous_scenario.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/model/discretization.h"

namespace ncs {
namespace {

/// Replaces the first occurrence of @p from in the paper scenario text.
std::string edited(const std::string& from, const std::string& to) {
  return replacedOnce(paperScenarioText(), from, to);
}

/// Loads @p text and returns the ConfigError it raises (fails the test if it loads).
ConfigError errorOf(const std::string& text) {
  return scenarioErrorOf(text, "bad.yaml");
}

TEST(Scenario, LoadsThePaperScenario) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  EXPECT_DOUBLE_EQ(s.sampling_period_s, 0.5);
  EXPECT_EQ(s.steps, 200);
  EXPECT_EQ(s.m, 3);
  EXPECT_EQ(s.horizon, 3);
  EXPECT_EQ(s.warmup_steps, 4);
  EXPECT_DOUBLE_EQ(s.plant.A(0, 0), 1.0013);
  EXPECT_DOUBLE_EQ(s.plant.E1(1, 0), 0.15);
  EXPECT_DOUBLE_EQ(s.K(0, 1), 3.38);
  EXPECT_EQ(s.uncertainty.kind, UncertaintyKind::kSin);
  EXPECT_EQ(s.age_chain.states(), (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(s.age_chain.transitionMatrix()(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(s.setpoint.at(99)(0), 1.0);
  EXPECT_DOUBLE_EQ(s.setpoint.at(100)(0), 0.0);
  EXPECT_DOUBLE_EQ(s.setpoint.at(-1)(0), 0.0);
  EXPECT_TRUE(s.feedforward_auto);
  const auto ages = s.sampleAges(s.seed);
  EXPECT_EQ(ages.size(), 204u);
  EXPECT_EQ(ages, s.sampleAges(s.seed));
}

struct BadCase {
  const char* from;
  const char* to;
  const char* where;  // expected error location
  const char* rule;   // expected fragment of the rule
};

TEST(Scenario, RejectsBadValuesNamingKeyValueAndRule) {
  const BadCase cases[] = {
      {"sampling_period_s: 0.5", "sampling_period_s: 0", "bad.yaml: sampling_period_s", "> 0"},
      {"sampling_period_s: 0.5", "sampling_period_s: -1", "bad.yaml: sampling_period_s", "> 0"},
      {"sampling_period_s: 0.5", "sampling_period_s: .nan", "bad.yaml: sampling_period_s",
       "finite"},
      {"B: [[0.0013], [0.05]]", "B: [[0.0013], [0.05], [1.0]]", "bad.yaml: plant.B", "rows"},
      {"C: [[0.5, 0.2]]", "C: [[0.5, 0.2, 0.1]]", "bad.yaml: plant.C", "columns"},
      {"K: [[10.3, 3.38]]", "K: [[10.3]]", "bad.yaml: controller.K", "inputs x states"},
      {"- [0.2, 0.3, 0.5]", "- [0.2, 0.3, 0.6]", "bad.yaml: delay.transition_matrix[1]",
       "sum to 1"},
      {"- [0.4, 0.6, 0.0]", "- [0.4, 0.3, 0.3]", "bad.yaml: delay.transition_matrix",
       "at most one"},
      {"states: [1, 2, 3]", "states: [1, 2, 4]", "bad.yaml: delay.states", "0..m"},
      {"horizon: 3", "horizon: 2", "bad.yaml: controller.horizon", ">= m"},
      {"m: 3", "m: -1", "bad.yaml: controller.m", ">= 0"},
      {"warmup_steps: 4", "warmup_steps: 3", "bad.yaml: warmup_steps", "horizon + 1"},
      {"steps: 200", "steps: 0", "bad.yaml: steps", "> 0"},
      {"steps: 200", "steps: 2.5", "bad.yaml: steps", "integer"},
      {"kind: sin", "kind: cosine", "bad.yaml: uncertainty.kind", "one of"},
      {"{k: 100, value: [0.0]}", "{k: 100, value: [0.0, 1.0]}", "bad.yaml: setpoint.steps[1].value",
       "one entry per output"},
      {"{k: 100, value: [0.0]}", "{k: 0, value: [0.0]}", "bad.yaml: setpoint.steps[1].k",
       "increasing"},
      {"seed: 1", "sead: 1", "bad.yaml: sead", "not a known key"},
      {"A: [[1.0013, 0.05], [0.05, 1.0013]]", "A: [[1.0013, 0.05], [0.05]]", "bad.yaml: plant.A[1]",
       "every row"},
  };
  for (const auto& c : cases) {
    const ConfigError e = errorOf(edited(c.from, c.to));
    EXPECT_EQ(e.where(), c.where) << c.to << " -> " << e.what();
    EXPECT_NE(e.rule().find(c.rule), std::string::npos) << c.to << " -> " << e.what();
    EXPECT_FALSE(e.value().empty()) << c.to;
  }
}

TEST(Scenario, MissingFileIsAnIoErrorNotAConfigError) {
  try {
    loadScenario("/nonexistent/scenario.yaml");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "/nonexistent/scenario.yaml: cannot be opened for reading: No such file or directory");
  }
}

TEST(Scenario, ExplicitFeedforwardAndInitialState) {
  Scenario s = parseScenario(
      YamlReader::fromString(edited("feedforward: auto", "feedforward: [[1.0]]") + "\n", "x.yaml"));
  EXPECT_FALSE(s.feedforward_auto);
  EXPECT_DOUBLE_EQ(s.N(0, 0), 1.0);
  s = parseScenario(
      YamlReader::fromString(edited("# initial_state: 1", "initial_state: 2"), "x.yaml"));
  EXPECT_EQ(s.initial_age_index, 1);
  EXPECT_EQ(s.sampleAges(9).front(), 2);
}

}  // namespace
}  // namespace ncs

namespace ncs {
namespace {

TEST(Scenario, ActuatorPhaseMustLieInsideThePeriod) {
  for (const char* bad : {"actuator_phase: -0.1", "actuator_phase: 1", "actuator_phase: 1.5"}) {
    const ConfigError e = errorOf(edited("actuator_phase: 0.5", bad));
    EXPECT_EQ(e.where(), "bad.yaml: actuator_phase") << bad;
    EXPECT_NE(e.rule().find("[0, 1)"), std::string::npos);
  }
}

TEST(Scenario, ActuatorPhaseZeroNeedsAgesOfAtLeastOne) {
  // The paper's ages {1, 2, 3} are fine at θ = 0 (a lab plant's command acts from t_k).
  const std::string theta0 = edited("actuator_phase: 0.5", "actuator_phase: 0");
  EXPECT_EQ(parseScenario(YamlReader::fromString(theta0, "ok.yaml")).actuator_phase, 0.0);
  std::string with_age0 = theta0;
  with_age0.replace(with_age0.find("states: [1, 2, 3]"), 17, "states: [0, 1, 2]");
  const ConfigError e = errorOf(with_age0);
  EXPECT_EQ(e.where(), "bad.yaml: delay.states");
  EXPECT_NE(e.rule().find(">= 1 with actuator_phase 0"), std::string::npos);
}

TEST(Scenario, ContinuousPlantIsDiscretizedWithTheActuatorPhase) {
  const Scenario s = parseScenario(YamlReader::fromString(continuousScenarioText(), "c.yaml"));
  ASSERT_TRUE(s.isContinuous());
  ASSERT_TRUE(s.isAugmented());
  EXPECT_EQ(s.measuredStates(), 2);
  ASSERT_EQ(s.plant.stateSize(), 3);  // [x1; x2; u(k-1)]
  const DelayedInputDiscretization d =
      discretizeDelayedInput(s.continuous.A, s.continuous.B, 0.5, 0.5, "test");
  EXPECT_EQ(Eigen::MatrixXd(s.plant.A.topLeftCorner(2, 2)), d.Phi);
  EXPECT_EQ(Eigen::MatrixXd(s.plant.A.topRightCorner(2, 1)), d.Gamma1);
  EXPECT_EQ(Eigen::MatrixXd(s.plant.B.topRows(2)), d.Gamma0);
  EXPECT_EQ(s.plant.A.row(2), Eigen::RowVectorXd::Zero(3));
  EXPECT_EQ(s.plant.B(2, 0), 1.0);
  EXPECT_EQ(s.K, (Eigen::MatrixXd(1, 3) << 0.5, 0.5, 0.0).finished());  // [K 0]
  EXPECT_EQ(s.plant.C, (Eigen::MatrixXd(1, 3) << 0.5, 0.2, 0.0).finished());
  EXPECT_EQ(s.plant.D.rows(), 3);
  EXPECT_EQ(s.plant.D.row(2), Eigen::RowVectorXd::Zero(2));
  EXPECT_EQ(s.plant.E1.col(2), Eigen::VectorXd::Zero(2));
  // N = auto gives unit DC gain on the augmented model.
  const Eigen::MatrixXd closed = Eigen::MatrixXd::Identity(3, 3) - s.plant.A + s.plant.B * s.K;
  EXPECT_NEAR((s.plant.C * closed.inverse() * s.plant.B * s.N)(0, 0), 1.0, 1e-12);
  // The measurement's x and u_prev make the model state.
  const Eigen::VectorXd X =
      s.modelState(Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_EQ(X, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(s.modelState(Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd()),
            Eigen::Vector3d(1.0, 2.0, 0.0));
}

TEST(Scenario, ContinuousPlantFollowsTheSamplingPeriodActuallyUsed) {
  Scenario s = parseScenario(YamlReader::fromString(continuousScenarioText(), "c.yaml"));
  s.setSamplingPeriod(0.02, "sampling_period_s");
  const DelayedInputDiscretization d =
      discretizeDelayedInput(s.continuous.A, s.continuous.B, 0.02, 0.5, "test");
  EXPECT_EQ(Eigen::MatrixXd(s.plant.A.topLeftCorner(2, 2)), d.Phi);
  EXPECT_EQ(Eigen::MatrixXd(s.plant.B.topRows(2)), d.Gamma0);
  // The ROS run's T reaches the scenario as the parameter sampling_period_s: same result.
  const Scenario ros = parseScenario(YamlReader::fromString(
      continuousScenarioText("sampling_period_s: 0.5", "sampling_period_s: 0.02"), "c.yaml"));
  EXPECT_EQ(ros.plant.A, s.plant.A);
  EXPECT_EQ(ros.N, s.N);
  // A discrete scenario does not depend on T.
  Scenario paper = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const Eigen::MatrixXd A = paper.plant.A;
  paper.setSamplingPeriod(0.02, "sampling_period_s");
  EXPECT_EQ(paper.plant.A, A);
  EXPECT_THROW(paper.setSamplingPeriod(0.0, "sampling_period_s"), ConfigError);
}

TEST(Scenario, ContinuousGainMayCoverTheAugmentedState) {
  const Scenario s = parseScenario(YamlReader::fromString(
      continuousScenarioText("K: [[0.5, 0.5]]", "K: [[0.5, 0.5, 0.1]]"), "c.yaml"));
  EXPECT_EQ(s.K, (Eigen::MatrixXd(1, 3) << 0.5, 0.5, 0.1).finished());
}

TEST(Scenario, ContinuousPlantRefusals) {
  const auto message = [](const std::string& text) { return std::string(errorOf(text).what()); };
  // Both the discrete and the continuous pair.
  const std::string both = message(continuousScenarioText(
      "  C: [[0.5, 0.2]]", "  A: [[1.0, 0.0], [0.0, 1.0]]\n  C: [[0.5, 0.2]]"));
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  // A gain of the wrong size names both admissible sizes.
  const std::string k =
      message(continuousScenarioText("K: [[0.5, 0.5]]", "K: [[0.5, 0.5, 0.1, 0.2]]"));
  EXPECT_NE(k.find("1x2"), std::string::npos) << k;
  EXPECT_NE(k.find("1x3"), std::string::npos) << k;
  // A continuous B that does not match A.
  const std::string b =
      message(continuousScenarioText("B: [[0.0], [1.0]]", "B: [[0.0], [1.0], [2.0]]"));
  EXPECT_NE(b.find("continuous.B"), std::string::npos) << b;
  // An unknown key under continuous.
  const std::string extra =
      message(continuousScenarioText("B: [[0.0], [1.0]]}", "B: [[0.0], [1.0]], Ts: 1}"));
  EXPECT_NE(extra.find("Ts"), std::string::npos) << extra;
}

TEST(Scenario, FallbackGainDefaultsToKAndActsOnTheSameState) {
  const Scenario paper = parseScenario(YamlReader::fromString(paperScenarioText(), "p.yaml"));
  EXPECT_TRUE(paper.fallback_K_is_K);
  EXPECT_EQ(paper.fallback_K, paper.K);
  const std::string line = "# fallback_K: [[10.3, 3.38]]";
  const Scenario own =
      parseScenario(YamlReader::fromString(edited(line, "fallback_K: [[5.0, 2.0]]"), "o.yaml"));
  EXPECT_FALSE(own.fallback_K_is_K);
  EXPECT_EQ(own.fallback_K, (Eigen::MatrixXd(1, 2) << 5.0, 2.0).finished());
  EXPECT_EQ(own.K, paper.K) << "K is the controller's, whatever K_fb is";
  EXPECT_EQ(own.N, paper.N) << "N = auto follows K, not K_fb";
  // The wrong size is refused naming the key, the value and the rule (K's state).
  const std::string wrong = errorOf(edited(line, "fallback_K: [[5.0]]")).what();
  EXPECT_NE(wrong.find("bad.yaml: controller.fallback_K"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("1x1"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("1x2"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find("same state"), std::string::npos) << wrong;
  const std::string rows = errorOf(edited(line, "fallback_K: [[5.0, 2.0], [1.0, 1.0]]")).what();
  EXPECT_NE(rows.find("2x2"), std::string::npos) << rows;
  // Continuous at θ > 0 (augmented [x; u(k-1)]): q x n is used as [K_fb 0], q x (n+q) as given.
  const std::string k = "K: [[0.5, 0.5]]";
  const Scenario padded = parseScenario(YamlReader::fromString(
      continuousScenarioText(k, k + "\n  fallback_K: [[1.0, 2.0]]"), "c.yaml"));
  EXPECT_EQ(padded.fallback_K, (Eigen::MatrixXd(1, 3) << 1.0, 2.0, 0.0).finished());
  const Scenario full = parseScenario(YamlReader::fromString(
      continuousScenarioText(k, k + "\n  fallback_K: [[1.0, 2.0, 0.25]]"), "c.yaml"));
  EXPECT_EQ(full.fallback_K, (Eigen::MatrixXd(1, 3) << 1.0, 2.0, 0.25).finished());
  const std::string four =
      errorOf(continuousScenarioText(k, k + "\n  fallback_K: [[1.0, 2.0, 0.5, 0.5]]")).what();
  EXPECT_NE(four.find("1x2"), std::string::npos) << four;
  EXPECT_NE(four.find("1x3"), std::string::npos) << four;
  // fallback_K is an admissible key and {file: ...} reads a gain file as for K (unknown key: no).
  const std::string typo = errorOf(edited(line, "fallback_K: {flie: gain.yaml}")).what();
  EXPECT_NE(typo.find("flie"), std::string::npos) << typo;
}

TEST(Scenario, GainFromAFileRelativeToTheScenario) {
  // controller.K: {file: ..} takes the top-level K of a gain.yaml (design_gain's output).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ncs_gain_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "gains");
  std::ofstream(dir / "gains" / "gain.yaml") << "K: [[7.5, 2.25]]\nms_radius: 0.9\ngamma: 0.8\n";
  std::ofstream(dir / "s.yaml") << edited("K: [[10.3, 3.38]]", "K: {file: gains/gain.yaml}");
  const Scenario s = loadScenario((dir / "s.yaml").string());
  EXPECT_EQ(s.K, (Eigen::MatrixXd(1, 2) << 7.5, 2.25).finished());
  EXPECT_EQ(s.K_given, s.K);
  // N = auto follows the loaded K (unit DC gain), as for an inline K.
  const Scenario inline_k = parseScenario(
      YamlReader::fromString(edited("K: [[10.3, 3.38]]", "K: [[7.5, 2.25]]"), "i.yaml"));
  EXPECT_NEAR((s.N - inline_k.N).norm(), 0.0, 1e-12);
  // A missing gain file is an I/O error naming it; an unknown key of K is refused.
  std::ofstream(dir / "missing.yaml") << edited("K: [[10.3, 3.38]]", "K: {file: nope.yaml}");
  try {
    loadScenario((dir / "missing.yaml").string());
    ADD_FAILURE() << "missing gain file accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.yaml"), std::string::npos) << e.what();
  }
  const std::string typo = errorOf(edited("K: [[10.3, 3.38]]", "K: {flie: gain.yaml}")).what();
  EXPECT_NE(typo.find("flie"), std::string::npos) << typo;
  // Read from the parameter server (as the nodes read /scenario), the file's folder comes from
  // source_file, which the launch files set to the scenario's path.
  const std::string relative = edited("K: [[10.3, 3.38]]", "K: {file: gains/gain.yaml}");
  const YAML::Node with_source =
      YAML::Load(relative + "source_file: " + (dir / "s.yaml").string() + "\n");
  const Scenario from_param = parseScenario(YamlReader(with_source, "param /scenario:"));
  EXPECT_EQ(from_param.K, (Eigen::MatrixXd(1, 2) << 7.5, 2.25).finished());
  EXPECT_EQ(from_param.source_file, (dir / "s.yaml").string());
  try {
    parseScenario(YamlReader(YAML::Load(relative), "param /scenario:"));
    ADD_FAILURE() << "a relative gain file without source_file accepted";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("param /scenario: controller.K.file"), std::string::npos) << what;
    EXPECT_NE(what.find("gains/gain.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("scenario/source_file"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

TEST(Scenario, DisturbancesAreParsedAndCheckedAgainstStepsAndStates) {
  EXPECT_TRUE(loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml").disturbances.empty());
  const std::string anchor = "setpoint:\n";
  const Scenario s = parseScenario(YamlReader::fromString(
      edited(anchor, "disturbances: [{k: 50, x: [0.5, -0.25]}, {k: 199, x: [0, 1]}]\n" + anchor),
      "ok.yaml"));
  ASSERT_EQ(s.disturbances.size(), 2u);
  EXPECT_EQ(s.disturbances[0].k, 50);
  EXPECT_DOUBLE_EQ(s.disturbances[0].x(1), -0.25);
  EXPECT_EQ(s.loopOptions().disturbances.size(), 2u);
  struct Case {
    std::string yaml, where, value, rule;
  };
  for (const Case& c : std::vector<Case>{
           {"disturbances: [{k: 200, x: [1, 0]}]", "bad.yaml: disturbances[0].k", "200",
            "[0, steps - 1 = 199]"},
           {"disturbances: [{k: -1, x: [1, 0]}]", "bad.yaml: disturbances[0].k", "-1", "[0,"},
           {"disturbances: [{k: 5, x: [1]}]", "bad.yaml: disturbances[0].x", "1 entries",
            "one entry per state of the plant (2)"},
           {"disturbances: [{k: 5, x: [1, .nan]}]", "bad.yaml: disturbances[0].x", ".nan",
            "finite"},
           {"disturbances: {k: 5}", "bad.yaml: disturbances", "(not a list)", "list of"},
           {"disturbances: [{k: 5, x: [1, 0], y: 1}]", "bad.yaml: disturbances[0]", "", "y"}}) {
    const ConfigError e = errorOf(edited(anchor, c.yaml + "\n" + anchor));
    EXPECT_EQ(e.where().substr(0, c.where.size()), c.where) << c.yaml << " -> " << e.what();
    EXPECT_NE(e.value().find(c.value), std::string::npos) << c.yaml << " -> " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.rule), std::string::npos)
        << c.yaml << " -> " << e.what();
  }
}

}  // namespace
}  // namespace ncs
