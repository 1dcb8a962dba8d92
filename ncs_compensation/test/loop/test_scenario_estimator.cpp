// The scenario's estimator block: parsed into C, W, V for the model's state, the filter's model
// on the augmented state for θ > 0, and every refusal naming file, key, value and rule.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "loop/continuous_scenario.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {
namespace {

Scenario withEstimator(const std::string& block, const std::string& base = paperScenarioText()) {
  return parseScenario(YamlReader::fromString(base + "\nestimator:\n" + block, "s.yaml"));
}

std::string refusal(const std::string& block, const std::string& base = paperScenarioText()) {
  try {
    withEstimator(block, base);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ScenarioEstimator, AbsentByDefaultAndParsedWhenGiven) {
  const Scenario paper = parseScenario(YamlReader::fromString(paperScenarioText(), "s.yaml"));
  EXPECT_FALSE(paper.hasEstimator());
  EXPECT_EQ(paper.kalmanModel().A.size(), 0);
  const Scenario s =
      withEstimator("  C: [[1.0, 0.0]]\n  measurement_std: [0.1]\n  process_std: [0.01, 0.02]\n");
  ASSERT_TRUE(s.hasEstimator());
  EXPECT_EQ(s.estimator.C, Eigen::RowVector2d(1.0, 0.0));
  EXPECT_NEAR(s.estimator.V(0, 0), 0.01, 1e-15);
  EXPECT_NEAR(s.estimator.W(1, 1), 4e-4, 1e-15);
  EXPECT_EQ(s.estimator.W(0, 1), 0.0);
  const KalmanModel m = s.kalmanModel();
  EXPECT_EQ(m.A, s.plant.A);
  EXPECT_EQ(m.B, s.plant.B);
  EXPECT_EQ(m.B_delayed.size(), 0);
  SteadyStateKalman filter(m, "test");
  EXPECT_LT(filter.errorRadius(), 1.0);
  const Scenario cov = withEstimator(
      "  C: [[1.0, 0.0]]\n  measurement_covariance: [[0.01]]\n"
      "  process_covariance: [[1e-4, 1e-5], [1e-5, 4e-4]]\n");
  EXPECT_EQ(cov.estimator.W(0, 1), 1e-5);
}

TEST(ScenarioEstimator, OnTheAugmentedModelOnlyXIsEstimated) {
  // The continuous oscillator at θ = 0.5: model state [x; u(k-1)], 3 entries; the filter's 2.
  const Scenario s =
      withEstimator("  C: [[1.0, 0.0]]\n  measurement_std: [0.01]\n  process_std: [0.001, 0.01]\n",
                    continuousScenarioText());
  ASSERT_TRUE(s.isAugmented());
  const KalmanModel m = s.kalmanModel();
  EXPECT_EQ(m.A, s.plant.A.topLeftCorner(2, 2));
  EXPECT_EQ(m.B, s.plant.B.topRows(2));
  EXPECT_EQ(m.B_delayed, s.plant.A.topRightCorner(2, 1));
  EXPECT_GT(m.B_delayed.norm(), 0.0);
  // C on the augmented state is refused: C acts on the physical x.
  EXPECT_NE(refusal("  C: [[1.0, 0.0, 0.0]]\n  measurement_std: [0.01]\n"
                    "  process_std: [0.001, 0.01]\n",
                    continuousScenarioText())
                .find("s.yaml: estimator.C: value 1x3 is invalid: must be p x 2"),
            std::string::npos);
}

TEST(ScenarioEstimator, RefusalsNameKeyValueAndRule) {
  const std::string process = "  process_std: [0.01, 0.02]\n";
  const std::string measurement = "  measurement_std: [0.1]\n";
  struct Case {
    std::string block, expected;
  };
  const std::vector<Case> cases = {
      {"  C: [[1.0, 0.0]]\n" + measurement + process + "  gain: 1\n", "gain"},
      {"  C: [[1.0, 0.0, 0.0]]\n" + measurement + process, "estimator.C: value 1x3"},
      {"  C: [[1.0, 0.0]]\n" + process, "estimator.measurement_std: value (missing)"},
      {"  C: [[1.0, 0.0]]\n" + measurement, "estimator.process_std: value (missing)"},
      {"  C: [[1.0, 0.0]]\n" + measurement + process + "  measurement_covariance: [[0.01]]\n",
       "estimator.measurement_covariance: value (given with measurement_std) is invalid: give "
       "either measurement_std or measurement_covariance, not both"},
      {"  C: [[1.0, 0.0]]\n" + measurement + process + "  process_covariance: [[1, 0], [0, 1]]\n",
       "not both"},
      {"  C: [[1.0, 0.0]]\n  measurement_std: [0.1, 0.2]\n" + process,
       "estimator.measurement_std: value 2 entries is invalid: needs one standard deviation per "
       "measured entry (1)"},
      {"  C: [[1.0, 0.0]]\n  measurement_std: [0.0]\n" + process,
       "estimator.measurement_std[0]: value 0 is invalid: a standard deviation must be finite "
       "and > 0"},
      {"  C: [[1.0, 0.0]]\n" + measurement + "  process_std: [0.01, -0.02]\n",
       "estimator.process_std[1]: value -0.02"},
      {"  C: [[1.0, 0.0]]\n" + measurement + "  process_std: [0.01, .nan]\n",
       "estimator.process_std[1]: value '.nan' is invalid: must be finite"},
      {"  C: [[1.0, 0.0]]\n" + measurement + "  process_covariance: [[1.0, 1.0], [1.0, 1.0]]\n",
       "estimator.process_covariance: value [[1, 1], [1, 1]] is invalid: must be positive "
       "definite, is singular"},
      {"  C: [[1.0, 0.0]]\n" + measurement + "  process_covariance: [[1.0]]\n",
       "estimator.process_covariance: value 1x1 is invalid: must be 2x2 (state)"},
      {"  C: [[1.0, 0.0], [2.0, 0.0]]\n  measurement_std: [0.1, 0.1]\n" + process, "(accepted)"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(refusal(c.block).find(c.expected), std::string::npos)
        << c.block << " -> " << refusal(c.block);
  }
}

TEST(ScenarioEstimator, AnUndetectablePlantIsRefusedAtLoad) {
  // The paper plant's eigenvalues 1.0513 and 0.9513: measuring x1 - x2 misses the unstable mode
  // along [1, 1].
  const std::string what =
      refusal("  C: [[1.0, -1.0]]\n  measurement_std: [0.1]\n  process_std: [0.01, 0.02]\n");
  EXPECT_NE(what.find("s.yaml: estimator: value C = [[1, -1]] is invalid: (A, C) must be "
                      "detectable: rank [lambda I - A; C] = 1 < n = 2 at the eigenvalue "
                      "lambda = 1.0513"),
            std::string::npos)
      << what;
}

}  // namespace
}  // namespace ncs
