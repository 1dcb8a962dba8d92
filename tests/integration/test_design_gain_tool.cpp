// design_gain as a user runs it: the LQR gain and the searched gain of the paper scenario with
// both verdicts, gain.yaml loading as controller.K in check_stability, and the exit codes
// 0 / 2 / 3 / 4 of bad input (docs/stability.md "Designing a gain (design_gain)").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tool_runner.h"

namespace {

using ncs_test::Outcome;
using ncs_test::slurp;

const std::string kPaper = std::string(NCS_CONFIG_DIR) + "/paper_scenario.yaml";
// Few evaluations, a coarse bracket and two IAE seeds keep the CSDP work small.
const std::string kFast = " --seeds 1-2 --gamma-tol 0.05";

std::string dir() {
  const std::string d = ::testing::TempDir() + "/ncs_design_gain_tool";
  std::filesystem::create_directories(d);
  return d;
}

Outcome designGain(const std::string& args) {
  return ncs_test::runBinary("design_gain", args);
}

double yamlNumber(const std::string& yaml, const std::string& key) {
  const size_t at = yaml.find("\n" + key + ": ");
  if (at == std::string::npos) return -1.0;
  return std::stod(yaml.substr(at + key.size() + 3));
}

TEST(DesignGainTool, LqrAndSearchedGainsWithBothVerdicts) {
  const std::string lqr = dir() + "/lqr.yaml", searched = dir() + "/search.yaml";
  Outcome r = designGain("--scenario " + kPaper + " --output " + lqr + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* text : {"ms_radius", "(18) at g=1", "gamma", "IAE seed",
                           "scenario  [[10.3, 3.38]]", "lqr ", "wrote "}) {
    EXPECT_NE(r.output.find(text), std::string::npos) << text << "\n" << r.output;
  }
  const std::string lqr_yaml = slurp(lqr);
  for (const char* key : {"K: [[", "ms_radius: ", "gamma: ", "formulation: derived",
                          "lmi_status: ", "design: lqr", "Q: [[1, 0], [0, 1]]", "R: [[1]]"}) {
    EXPECT_NE(lqr_yaml.find(key), std::string::npos) << key << "\n" << lqr_yaml;
  }
  r = designGain("--scenario " + kPaper + " --search --max-evaluations 4 --output " + searched +
                 kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("search    [["), std::string::npos) << r.output;
  const std::string s_yaml = slurp(searched);
  EXPECT_NE(s_yaml.find("design: search"), std::string::npos) << s_yaml;
  EXPECT_NE(s_yaml.find("evaluations: 4"), std::string::npos) << s_yaml;
  EXPECT_GE(yamlNumber(s_yaml, "gamma"), yamlNumber(lqr_yaml, "gamma"));
  EXPECT_GT(yamlNumber(lqr_yaml, "gamma"), 0.0);

  // The written gain loads as controller.K: check_stability reports the same radius.
  std::string scenario = slurp(kPaper);
  scenario.replace(scenario.find("K: [[10.3, 3.38]]"), 17, "K: {file: search.yaml}");
  std::ofstream(dir() + "/scenario.yaml") << scenario;
  const std::string stab = dir() + "/stability.yaml";
  r = ncs_test::runBinary("check_stability", "--scenario " + dir() +
                                                 "/scenario.yaml --no-robustness --mc-paths 10 "
                                                 "--mc-steps 10 --output " +
                                                 stab);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(yamlNumber(slurp(stab), "ms_radius_nominal"), yamlNumber(s_yaml, "ms_radius"), 1e-9);
}

TEST(DesignGainTool, ExitCodes) {
  const std::string out = " --output " + dir() + "/gain.yaml";
  EXPECT_EQ(designGain("--help").exit_code, 0);
  Outcome r = designGain("--output " + dir() + "/gain.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(designGain("--scenario " + kPaper).exit_code, 2);  // --output is required
  r = designGain("--scenario " + kPaper + " --max-evaluations 0" + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--max-evaluations"), std::string::npos) << r.output;
  r = designGain("--scenario " + kPaper + " --R '[[1, 2'" + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--R"), std::string::npos) << r.output;
  // Weights of the wrong size or not definite are bad configuration.
  r = designGain("--scenario " + kPaper + " --Q '[[1]]'" + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  r = designGain("--scenario " + kPaper + " --R '[[-1]]'" + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  const std::string chain = dir() + "/chain.yaml";
  std::ofstream(chain) << "states: [1, 7]\ntransition_matrix: [[0.5, 0.5], [0.5, 0.5]]\n";
  r = designGain("--scenario " + kPaper + " --chain " + chain + out);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("0..m = 0..3"), std::string::npos) << r.output;
  r = designGain("--scenario /nonexistent/scenario.yaml" + out);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  std::ofstream(dir() + "/file") << "";
  r = designGain("--scenario " + kPaper + kFast + " --output " + dir() + "/file/gain.yaml");
  EXPECT_EQ(r.exit_code, 4) << r.output;
}

TEST(DesignGainTool, CostObjectiveSearchesTheSmallestExpectedCost) {
  const std::string out = ::testing::TempDir() + "/ncs_gain_cost.yaml";
  const Outcome r =
      designGain("--scenario " + kPaper + " --objective cost --search" +
                 " --Q '[[1, 0], [0, 0.5]]' --R '[[0.1]]'" +
                 " --W '[[0.02, 0.005], [0.005, 0.01]]'" + kFast + " --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("evaluations of cost from the LQR gain"), std::string::npos) << r.output;
  const std::string yaml = slurp(out);
  for (const char* key : {"objective: cost", "cost: 0.83", "design: search", "W: [[0.02"})
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  // The searched J is below the LQR gain's (0.83671, check_stability --cost gives the same).
  const size_t at = yaml.find("\ncost: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_LT(std::stod(yaml.substr(at + 7)), 0.83671);
  EXPECT_EQ(designGain("--scenario " + kPaper + " --objective size --output " + out).exit_code, 3);
  EXPECT_EQ(
      designGain("--scenario " + kPaper + " --W '[[1, 0], [0, 1]]' --output " + out).exit_code, 2);
  const Outcome bad = designGain("--scenario " + kPaper +
                                 " --objective cost --W '[[1, 2], [2, 1]]'" + " --output " + out);
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("--W"), std::string::npos) << bad.output;
}

}  // namespace
