// The scenario's operating point: the plant, set-points and results in physical units, the model
// on deviations (docs/design.md "Conventions", docs/lab.md "Operating point").
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "loop/continuous_scenario.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/evaluation/metrics.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {
namespace {

Scenario parse(const std::string& text) {
  return parseScenario(YamlReader::fromString(text, "op.yaml"));
}

// The paper scenario with its two set-point values replaced and @p extra appended.
std::string withSetpoints(const std::string& text, const std::string& first,
                          const std::string& second, const std::string& extra) {
  std::string t = replacedOnce(text, "{k: 0, value: [1.0]}", "{k: 0, value: [" + first + "]}");
  t = replacedOnce(t, "{k: 100, value: [0.0]}", "{k: 100, value: [" + second + "]}");
  return t + "\n" + extra + "\n";
}

ConfigError errorOf(const std::string& text) {
  return scenarioErrorOf(text, "op.yaml");
}

std::vector<LoopResult> runAll(const Scenario& s) {
  std::vector<LoopResult> out;
  const PlantModel plant = s.plantModel();
  const Predictor predictor = s.predictor();
  const std::vector<int64_t> ages = s.sampleAges(s.seed);
  for (Variant v : allVariants())
    out.push_back(simulateLoop(v, plant, predictor, s.setpoint, ages, s.loopOptions()));
  return out;
}

TEST(OperatingPoint, AbsentIsZerosAndExplicitZerosGiveTheSameRunsBitForBit) {
  const Scenario none = parse(paperScenarioText());
  EXPECT_FALSE(none.hasOperatingPoint());
  EXPECT_EQ(none.x_op, Eigen::VectorXd::Zero(2));
  EXPECT_EQ(none.u_op, Eigen::VectorXd::Zero(1));
  const Scenario zeros =
      parse(paperScenarioText() + "\noperating_point: {x: [0.0, 0.0], u: [0.0]}\n");
  EXPECT_FALSE(zeros.hasOperatingPoint());
  const auto a = runAll(none), b = runAll(zeros);
  ASSERT_EQ(a.size(), b.size());
  for (size_t v = 0; v < a.size(); ++v) {
    ASSERT_EQ(a[v].rows.size(), b[v].rows.size());
    for (size_t i = 0; i < a[v].rows.size(); ++i) {
      EXPECT_EQ(a[v].rows[i].x, b[v].rows[i].x);
      EXPECT_EQ(a[v].rows[i].u, b[v].rows[i].u);
    }
  }
}

TEST(OperatingPoint, WrongSizesAndValuesAreRefusedNamingTheKey) {
  const ConfigError x = errorOf(paperScenarioText() + "\noperating_point: {x: [1.0, 2.0, 3.0]}\n");
  EXPECT_NE(std::string(x.what()).find("operating_point.x"), std::string::npos) << x.what();
  EXPECT_NE(std::string(x.what()).find("3 entries"), std::string::npos) << x.what();
  EXPECT_NE(std::string(x.what()).find("(2)"), std::string::npos) << x.what();
  const ConfigError u = errorOf(paperScenarioText() + "\noperating_point: {u: [1.0, 2.0]}\n");
  EXPECT_NE(std::string(u.what()).find("operating_point.u"), std::string::npos) << u.what();
  EXPECT_NE(std::string(u.what()).find("(1)"), std::string::npos) << u.what();
  const ConfigError nan = errorOf(paperScenarioText() + "\noperating_point: {u: [.nan]}\n");
  EXPECT_NE(std::string(nan.what()).find("operating_point.u"), std::string::npos) << nan.what();
  const ConfigError key = errorOf(paperScenarioText() + "\noperating_point: {y: [1.0]}\n");
  EXPECT_NE(std::string(key.what()).find("operating_point"), std::string::npos) << key.what();
  // A continuous plant's x_op is on the physical state x (n = 2), not on [x; u(k-1)].
  const ConfigError augmented =
      errorOf(continuousScenarioText() + "\noperating_point: {x: [1.0, 2.0, 3.0]}\n");
  EXPECT_NE(std::string(augmented.what()).find("operating_point.x"), std::string::npos);
}

TEST(OperatingPoint, PredictorRefusesAPointOfTheWrongSize) {
  PredictorOptions o{Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Ones(2, 1),
                     Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Ones(1, 1), 2};
  o.x_op = Eigen::VectorXd::Ones(3);
  try {
    Predictor p(o, "c");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("c.operating_point.x"), std::string::npos) << e.what();
  }
}

// x_op = [0.4, -0.2] has y_op = C x_op = 0.5 * 0.4 + 0.2 * (-0.2) = 0.16.
const char* kPoint = "operating_point: {x: [0.4, -0.2], u: [0.7]}";

TEST(OperatingPoint, AtRestTheLoopStaysAtTheOperatingPointFromTheStart) {
  Scenario s = parse(withSetpoints(paperScenarioText(), "0.16", "0.16", kPoint));
  ASSERT_TRUE(s.hasOperatingPoint());
  EXPECT_NEAR(s.setpoint.at(-1)(0), 0.16, 1e-15);  // the warm-up holds y_op, not 0
  const Eigen::Vector2d x_op(0.4, -0.2);
  for (const LoopResult& r : runAll(s)) {
    for (const StepRecord& row : r.rows) {
      // Bumpless: the rest state is an equilibrium held by u_op, no step at the start.
      EXPECT_NEAR((row.x - x_op).norm(), 0.0, 1e-12) << toString(r.variant) << " k=" << row.k;
      EXPECT_NEAR(row.u(0), 0.7, 1e-12) << toString(r.variant) << " k=" << row.k;
    }
  }
}

TEST(OperatingPoint, TheMetricsMeasureTheFirstStepFromTheOperatingPointsOutput) {
  const Scenario s = parse(withSetpoints(paperScenarioText(), "0.46", "0.16", kPoint));
  const LoopResult r = runAll(s)[2];
  EXPECT_NEAR(r.rest_setpoint(0), 0.16, 1e-15);
  const RunMetrics m = computeMetrics(r);
  ASSERT_EQ(m.steps.size(), 2u);
  EXPECT_NEAR(m.steps[0].change, 0.3, 1e-12);  // 0.16 -> 0.46, not 0 -> 0.46
  EXPECT_NEAR(m.steps[1].change, 0.3, 1e-12);
}

TEST(OperatingPoint, ADisturbedLoopConvergesToTheOperatingPointWithUToUop) {
  Scenario s =
      parse(withSetpoints(paperScenarioText(), "0.16", "0.16",
                          std::string(kPoint) + "\ndisturbances: [{k: 10, x: [0.3, 0.1]}]"));
  s.uncertainty.kind = UncertaintyKind::kZero;
  const Eigen::Vector2d x_op(0.4, -0.2);
  for (const LoopResult& r : runAll(s)) {
    if (r.variant == Variant::kUncompensated) continue;  // may not settle within the run
    EXPECT_GT((r.rows[11].x - x_op).norm(), 0.1) << toString(r.variant);  // it was disturbed
    // Settled (the paper's loop decays by about 0.9 a sample: 1e-7 after 190 samples).
    EXPECT_LT((r.rows.back().x - x_op).norm(), 1e-6) << toString(r.variant);
    EXPECT_NEAR(r.rows.back().u(0), 0.7, 1e-6) << toString(r.variant);
  }
}

// The loop is linear on the deviations: a run at the operating point with set-points h is the
// run at 0 with h − y_op, shifted by (x_op, u_op), for every variant and the uncertain plant.
void expectShifted(const std::string& base, const Eigen::VectorXd& x_op, double u_op) {
  const Scenario at_op = parse(withSetpoints(base, "0.46", "0.16", kPoint));
  const Scenario at_zero = parse(withSetpoints(base, "0.3", "0.0", ""));
  const auto a = runAll(at_op), b = runAll(at_zero);
  for (size_t v = 0; v < a.size(); ++v) {
    for (size_t i = 0; i < a[v].rows.size(); ++i) {
      const StepRecord &p = a[v].rows[i], &z = b[v].rows[i];
      ASSERT_NEAR((p.x - x_op - z.x).norm(), 0.0, 1e-9) << toString(a[v].variant) << " k=" << i;
      ASSERT_NEAR(p.u(0) - u_op - z.u(0), 0.0, 1e-9) << toString(a[v].variant) << " k=" << i;
      ASSERT_EQ(p.age, z.age);
    }
  }
}

TEST(OperatingPoint, DeviationsOfAPhysicalRunAreTheRunAtZero) {
  expectShifted(paperScenarioText(), Eigen::Vector2d(0.4, -0.2), 0.7);
}

TEST(OperatingPoint, AnAugmentedModelExtendsThePointWithUop) {
  const Scenario s = parse(continuousScenarioText() + "\n" + kPoint + "\n");
  ASSERT_TRUE(s.isAugmented());
  EXPECT_EQ(s.modelOperatingPoint(), Eigen::Vector3d(0.4, -0.2, 0.7));
  expectShifted(continuousScenarioText(), Eigen::Vector3d(0.4, -0.2, 0.7), 0.7);
}

}  // namespace
}  // namespace ncs
