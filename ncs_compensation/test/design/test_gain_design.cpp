// The gain design of design_gain: LQR on the scenario's model, the gamma search's guarantee
// (never below the start), and gain.yaml loading back as controller.K.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "loop/continuous_scenario.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/design/design_gain_tool.h"
#include "ncs_compensation/design/gain_design.h"
#include "ncs_compensation/estimation/riccati.h"
#include "ncs_compensation/model/predictor.h"

namespace ncs {
namespace {

const char* kPaper = NCS_CONFIG_DIR "/paper_scenario.yaml";

TEST(GainDesign, LqrGainIsTheDiscreteLqrOfTheScenarioModel) {
  const Scenario paper = loadScenario(kPaper);
  const Eigen::MatrixXd Q = Eigen::Vector2d(2.0, 0.5).asDiagonal();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, 0.3);
  EXPECT_EQ(lqrGain(paper, Q, R), discreteLqr(paper.plant.A, paper.plant.B, Q, R).K);
  // Empty weights are the identities.
  EXPECT_EQ(lqrGain(paper, Eigen::MatrixXd(), Eigen::MatrixXd()),
            discreteLqr(paper.plant.A, paper.plant.B, Eigen::MatrixXd::Identity(2, 2),
                        Eigen::MatrixXd::Identity(1, 1))
                .K);
  // A continuous plant with θ > 0: the augmented pair on [x; U(k−1)], a 1×3 gain.
  const Scenario c = parseScenario(YamlReader::fromString(continuousScenarioText(), "c.yaml"));
  ASSERT_TRUE(c.isAugmented());
  const Eigen::MatrixXd K = lqrGain(c, Eigen::MatrixXd(), Eigen::MatrixXd());
  EXPECT_EQ(K.rows(), 1);
  EXPECT_EQ(K.cols(), 3);
  EXPECT_EQ(K, discreteLqr(c.plant.A, c.plant.B, Eigen::MatrixXd::Identity(3, 3),
                           Eigen::MatrixXd::Identity(1, 1))
                   .K);
  // Wrong-size weights are refused by discreteLqr.
  EXPECT_THROW(lqrGain(paper, Eigen::MatrixXd::Identity(3, 3), R), ConfigError);
}

TEST(GainDesign, WithGainReplacesKAndTheAutoFeedforward) {
  const Scenario paper = loadScenario(kPaper);
  const Eigen::MatrixXd K = (Eigen::MatrixXd(1, 2) << 3.0, 2.0).finished();
  const Scenario s = withGain(paper, K, "test");
  EXPECT_EQ(s.K, K);
  EXPECT_EQ(s.K_given, K);
  EXPECT_LT((s.N - computeFeedforward(s.plant.A, s.plant.B, s.plant.C, K, "t")).norm(), 1e-12);
  EXPECT_GT((s.N - paper.N).norm(), 1e-6);
  EXPECT_THROW(withGain(paper, Eigen::MatrixXd::Ones(1, 3), "test"), ConfigError);
  // Continuous: a gain on x alone acts as [K 0] on the augmented state.
  const Scenario c = parseScenario(YamlReader::fromString(continuousScenarioText(), "c.yaml"));
  const Scenario cs = withGain(c, K, "test");
  EXPECT_EQ(cs.K, (Eigen::MatrixXd(1, 3) << 3.0, 2.0, 0.0).finished());
}

TEST(GainDesign, UnstableGainScoresZeroWithoutASolve) {
  const Scenario paper = loadScenario(kPaper);
  const GainEvaluation e =
      evaluateGain(paper, paper.age_chain, Eigen::MatrixXd::Zero(1, 2), GainSearchOptions{});
  EXPECT_GE(e.ms_radius, 1.0);  // the open loop: eigenvalue 1.0513
  EXPECT_EQ(e.gamma, 0.0);
  EXPECT_EQ(e.solves, 0);
}

TEST(GainDesign, SearchNeverReturnsLessThanTheStartAndCountsEvaluations) {
  Scenario paper = loadScenario(kPaper);
  GainSearchOptions options;
  options.max_evaluations = 5;
  options.robustness.relative_tol = 5e-2;
  // The paper's K and a weak gain close to the stability boundary.
  for (const Eigen::MatrixXd& K0 : {paper.K, (Eigen::MatrixXd(1, 2) << 1.2, 1.5).finished()}) {
    const GainSearchResult r = searchGain(paper, paper.age_chain, K0, options);
    EXPECT_EQ(r.start.K, K0);
    EXPECT_GE(r.best.gamma, r.start.gamma);
    EXPECT_LE(r.evaluations, options.max_evaluations);
    EXPECT_EQ(r.best.K == K0, r.improvements == 0);
    // best's figures are those of its own K.
    const GainEvaluation again = evaluateGain(paper, paper.age_chain, r.best.K, options);
    EXPECT_NEAR(again.gamma, r.best.gamma, 1e-12);
    EXPECT_NEAR(again.ms_radius, r.best.ms_radius, 1e-12);
  }
  // An unstable start (γ = 0) is improved only by a gain with γ > 0.
  options.max_evaluations = 3;
  const GainSearchResult u =
      searchGain(paper, paper.age_chain, Eigen::MatrixXd::Zero(1, 2), options);
  EXPECT_GE(u.best.gamma, 0.0);
  EXPECT_EQ(u.evaluations, 3);
}

int runTool(const std::vector<std::string>& words, std::string* out_text, std::string* err_text) {
  std::vector<std::string> args = words;
  args.insert(args.begin(), "design_gain");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  const int code = runDesignGain(static_cast<int>(argv.size()), argv.data(), out, err);
  if (out_text) *out_text = out.str();
  if (err_text) *err_text = err.str();
  return code;
}

TEST(GainDesign, GainYamlLoadsAsTheScenariosK) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ncs_design_gain_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string gain = (dir / "gain.yaml").string();
  std::string out, err;
  ASSERT_EQ(runTool({"--scenario", kPaper, "--Q", "[[2, 0], [0, 1]]", "--R", "[[0.5]]", "--seeds",
                     "1-2", "--gamma-tol", "0.05", "--output", gain},
                    &out, &err),
            0)
      << err;
  const YamlReader written = YamlReader::fromFile(gain);
  const Scenario paper = loadScenario(kPaper);
  const Eigen::MatrixXd K = written.getMatrix("K");
  EXPECT_LT((K - lqrGain(paper, Eigen::Vector2d(2.0, 1.0).asDiagonal(),
                         Eigen::MatrixXd::Constant(1, 1, 0.5)))
                .norm(),
            1e-12);
  EXPECT_GT(written.getDouble("gamma"), 0.0);
  EXPECT_LT(written.getDouble("ms_radius"), 1.0);
  EXPECT_EQ(written.getString("formulation"), "derived");
  // The scenario loads it as controller.K (path relative to the scenario file).
  std::ifstream in(kPaper);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s.replace(s.find("K: [[10.3, 3.38]]"), 17, "K: {file: gain.yaml}");
  std::ofstream(dir / "scenario.yaml") << s;
  const Scenario loaded = loadScenario((dir / "scenario.yaml").string());
  EXPECT_LT((loaded.K - K).norm(), 1e-12);
  // Bad --Q is a usage error.
  EXPECT_EQ(runTool({"--scenario", kPaper, "--Q", "[[1, 0]", "--output", gain}, nullptr, &err), 2);
  EXPECT_NE(err.find("--Q"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ncs
