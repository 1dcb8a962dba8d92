// Chain input for the stability tool, the Monte Carlo evidence, and the stability.yaml contract.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/stability/stability_analysis.h"

namespace ncs {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

ConfigError expectConfigError(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "", "");
}

TEST(StabilityAnalysis, ChainFileReadsStatesAndMatrixAndIgnoresOtherKeys) {
  const std::string path = writeTemp(
      "fit_ok.yaml",
      "states: [1, 2, 3]\ntransition_matrix: [[0.5, 0.5, 0], [0.2, 0.3, 0.5], [0.1, 0.4, 0.5]]\n"
      "log_likelihood: -12.5\nconfidence: {lower: [[0]]}\n");
  const MarkovChain chain = loadChainFile(path);
  EXPECT_EQ(chain.states(), (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(chain.transitionMatrix()(2, 1), 0.4);
}

TEST(StabilityAnalysis, ChainFileErrorsNameFileKeyValueAndRule) {
  const std::string bad =
      writeTemp("fit_bad.yaml", "states: [1, 2]\ntransition_matrix: [[0.5, 0.6], [0.5, 0.5]]\n");
  ConfigError e = expectConfigError([&] { loadChainFile(bad); });
  EXPECT_EQ(e.where(), bad + ": transition_matrix[0]");
  EXPECT_NE(e.rule().find("must sum to 1"), std::string::npos) << e.what();
  const std::string missing = writeTemp("fit_missing.yaml", "transition_matrix: [[1]]\n");
  e = expectConfigError([&] { loadChainFile(missing); });
  EXPECT_NE(std::string(e.what()).find("states"), std::string::npos) << e.what();
  const std::string shape =
      writeTemp("fit_shape.yaml", "states: [1, 2]\ntransition_matrix: [[1, 0]]\n");
  e = expectConfigError([&] { loadChainFile(shape); });
  EXPECT_NE(e.rule().find("2x2"), std::string::npos) << e.what();
}

TEST(StabilityAnalysis, ChainMustFitTheModelsAges) {
  Eigen::MatrixXd P(2, 2);
  P << 0.5, 0.5, 0.5, 0.5;
  const MarkovChain too_old({3, 4}, P, "fit.yaml");
  const ConfigError e = expectConfigError([&] { checkChainAgainstModel(too_old, 3, "fit.yaml"); });
  EXPECT_EQ(e.where(), "fit.yaml.states");
  EXPECT_NE(e.rule().find("0..m = 0..3"), std::string::npos) << e.what();
  const MarkovChain jump({1, 3}, P, "fit.yaml");
  EXPECT_THROW(checkChainAgainstModel(jump, 3, "fit.yaml"), ConfigError);  // 1 -> 3 skips an age
  EXPECT_NO_THROW(checkChainAgainstModel(MarkovChain({1, 2}, P, "fit.yaml"), 3, "fit.yaml"));
}

TEST(StabilityAnalysis, MonteCarloIsSeededAndExactForAOneModeChain) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const ExtendedModel model(s.plant, s.K, s.m, Formulation::kDerived, "paper");
  const PlantModel plant = s.plantModel();
  MonteCarloOptions o;
  o.paths = 50;
  o.steps = 40;
  const MonteCarloResult a = monteCarloMeanSquare(model, plant.uncertainty(), s.age_chain, o);
  const MonteCarloResult b = monteCarloMeanSquare(model, plant.uncertainty(), s.age_chain, o);
  EXPECT_EQ(a.final_mean_sq, b.final_mean_sq);
  o.seed = 2;
  EXPECT_NE(monteCarloMeanSquare(model, plant.uncertainty(), s.age_chain, o).final_mean_sq,
            a.final_mean_sq);
  ASSERT_EQ(a.checkpoints.size(), 4u);
  EXPECT_EQ(a.checkpoints[0].first, 10);
  EXPECT_EQ(a.checkpoints[3].first, 40);
  // One mode (age 2 for ever): every path is the same product of Π(2, F(k)).
  const MarkovChain fixed({2}, Eigen::MatrixXd::Ones(1, 1), "test");
  const MonteCarloResult one = monteCarloMeanSquare(model, plant.uncertainty(), fixed, o);
  Eigen::VectorXd z = Eigen::VectorXd::Constant(8, 1.0 / std::sqrt(8.0));
  for (int64_t k = 0; k < o.steps; ++k) z = model.Pi(2, plant.uncertainty().at(k)) * z;
  EXPECT_NEAR(one.final_mean_sq, z.squaredNorm(), 1e-15 * (1.0 + z.squaredNorm()));
  o.paths = 0;
  EXPECT_THROW(monteCarloMeanSquare(model, plant.uncertainty(), s.age_chain, o), ConfigError);
}

TEST(StabilityAnalysis, WritesTheStabilityYamlContract) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  StabilityOptions o;
  o.robustness = false;
  o.monte_carlo.paths = 20;
  o.monte_carlo.steps = 30;
  const StabilityReport r = analyseStability(s, s.age_chain, "scenario delay section",
                                             NCS_CONFIG_DIR "/paper_certificate.yaml", o);
  const std::string path = ::testing::TempDir() + "/ncs_stab_yaml/sub/stability.yaml";
  writeStabilityYaml(path, r);
  const YamlReader y = YamlReader::fromFile(path);
  EXPECT_NEAR(y.getDouble("ms_radius_nominal"), r.nominal.radius, 0.0);
  EXPECT_EQ(y.getVector("mode_radii").size(), 3);
  const YamlReader lmi = y.child("lmi");
  EXPECT_EQ(lmi.getString("formulation"), "derived");
  EXPECT_EQ(lmi.getString("status"), toString(r.lmi.status));
  EXPECT_EQ(lmi.getDouble("margin"), r.lmi.margin);
  EXPECT_TRUE(lmi.node()["robustness_gamma"].IsNull());  // --no-robustness
  EXPECT_EQ(lmi.getString("solver"), "CSDP 6.2.0");
  const YamlReader cert = y.child("certificate");
  EXPECT_EQ(cert.getVector("max_eigenvalues").size(), 3);
  EXPECT_FALSE(cert.getBool("satisfied", true));
  const YamlReader mc = y.child("monte_carlo");
  EXPECT_EQ(mc.getInt("paths"), 20);
  EXPECT_EQ(mc.getInt("steps"), 30);
  EXPECT_EQ(mc.getDouble("final_mean_sq"), r.monte_carlo.final_mean_sq);
  EXPECT_FALSE(y.getBool("stable", true));
}

TEST(StabilityAnalysis, ComparesBothRunningLoopsWhateverTheSelectedFormulation) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  StabilityOptions o;
  o.robustness = false;
  o.monte_carlo.paths = 5;
  o.monte_carlo.steps = 10;
  o.formulation = Formulation::kConsistent;
  EXPECT_TRUE(
      analyseStability(s, s.age_chain, "scenario delay section", "", o).modes_compared.empty());
  o.compare_modes = true;
  const StabilityReport r = analyseStability(s, s.age_chain, "scenario delay section", "", o);
  ASSERT_EQ(r.modes_compared.size(), 2u);
  EXPECT_EQ(r.modes_compared[0].formulation, Formulation::kDerived);
  EXPECT_EQ(r.modes_compared[1].formulation, Formulation::kConsistent);
  EXPECT_EQ(r.modes_compared[1].nominal.radius, r.nominal.radius);  // the selected one, reused
  EXPECT_EQ(r.modes_compared[1].lmi_status, r.lmi.status);
  const ExtendedModel derived(s.plant, s.K, s.m, Formulation::kDerived, "paper");
  EXPECT_EQ(r.modes_compared[0].nominal.radius,
            meanSquareStability(nominalModes(derived, s.age_chain), s.age_chain).radius);
  EXPECT_FALSE(r.modes_compared[0].robustness.has_value());
  const std::string path = ::testing::TempDir() + "/ncs_stab_compare.yaml";
  writeStabilityYaml(path, r);
  const YAML::Node list = YamlReader::fromFile(path).node()["modes_compared"];
  ASSERT_TRUE(list.IsSequence());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1]["formulation"].as<std::string>(), "consistent");
  EXPECT_EQ(list[0]["lmi_status"].as<std::string>(), toString(r.modes_compared[0].lmi_status));
  EXPECT_TRUE(list[0]["robustness_gamma"].IsNull());
  // With the γ bisection: each mode's γ is robustnessMargin() of its own model.
  o.robustness = true;
  o.robustness_options.relative_tol = 1e-2;
  o.formulation = Formulation::kDerived;
  const StabilityReport g = analyseStability(s, s.age_chain, "scenario delay section", "", o);
  ASSERT_TRUE(g.modes_compared[0].robustness && g.modes_compared[1].robustness);
  EXPECT_EQ(g.modes_compared[0].robustness->gamma, g.robustness->gamma);
  RobustnessOptions ro = o.robustness_options;
  ro.verdict = o.verdict;
  EXPECT_EQ(
      g.modes_compared[1].robustness->gamma,
      robustnessMargin(s.plant, s.K, s.m, Formulation::kConsistent, s.age_chain, o.sdp, ro).gamma);
  EXPECT_GT(g.modes_compared[1].robustness->gamma, 0.5);
}

// The paper scenario's γ: 0.7144 for the compensated loop, 0.7212 for the consistent one
// (docs/stability.md); between the two, (18) certifies only the consistent loop.
TEST(StabilityAnalysis, PaperScenarioLmiCertifiesTheConsistentLoopFurther) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const auto status = [&](Formulation f, double gamma) {
    const ExtendedModel model(scaleUncertainty(s.plant, gamma), s.K, s.m, f, "paper");
    return solveLmiMargin(makeLmiData(model, s.age_chain), SdpSettings{}).status;
  };
  EXPECT_EQ(status(Formulation::kDerived, 0.718), LmiVerdict::kInfeasible);
  EXPECT_EQ(status(Formulation::kConsistent, 0.718), LmiVerdict::kFeasible);
  EXPECT_EQ(status(Formulation::kConsistent, 0.725), LmiVerdict::kInfeasible);
}

}  // namespace
}  // namespace ncs
