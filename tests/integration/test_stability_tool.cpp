// check_stability as a user runs it: the report and stability.yaml for the paper scenario, the
// certificate check, --chain, --require-stable, bad input, and the CSDP isolation (a stray
// param.csdp in the working directory, a solver that does not finish) with the documented codes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "tool_runner.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using ncs_test::Outcome;
using ncs_test::slurp;

Outcome runTool(const std::string& args, const std::string& cwd = "") {
  return ncs_test::runBinary("check_stability", args, cwd);
}

std::string lineWith(const std::string& text, const std::string& key) {
  const size_t at = text.find("\n" + key);
  if (at == std::string::npos) return "";
  return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

const std::string kConfig = NCS_CONFIG_DIR;
const std::string kPaper = kConfig + "/paper_scenario.yaml";
const std::string kFast = " --mc-paths 50 --mc-steps 50";

TEST(StabilityTool, PaperScenarioReportAndYaml) {
  const std::string out = ::testing::TempDir() + "/ncs_stab_tool/stability.yaml";
  const Outcome r = runTool("--scenario " + kPaper + " --certificate " + kConfig +
                            "/paper_certificate.yaml --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("-> mean-square stable"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does NOT satisfy (18)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("a simulation cannot prove mean-square stability"), std::string::npos);
  EXPECT_NE(r.output.find("robustness margin"), std::string::npos);
  const std::string yaml = slurp(out);
  for (const char* key :
       {"ms_radius_nominal: 0.84344", "mode_radii: [", "lmi:", "  formulation: derived",
        "  status: infeasible", "  margin: ", "  robustness_gamma: 0.71", "  solver: CSDP 6.2.0",
        "certificate:", "  max_eigenvalues: [0.27", "  satisfied: false",
        "monte_carlo:", "  paths: 50", "  steps: 50", "  final_mean_sq: "}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  // --require-stable: (18) is infeasible for the paper's plant, so the script-facing verdict is 1.
  EXPECT_EQ(runTool("--scenario " + kPaper + " --no-robustness --require-stable" + kFast).exit_code,
            1);
}

TEST(StabilityTool, ChainFromAFitFileAndThePaperFormulation) {
  const std::string fit = ::testing::TempDir() + "/ncs_fit.yaml";
  std::ofstream(fit)
      << "states: [1, 2]\ntransition_matrix: [[0.7, 0.3], [0.6, 0.4]]\nlog_likelihood: -3\n";
  const std::string out = ::testing::TempDir() + "/ncs_stab_chain.yaml";
  const Outcome r = runTool("--scenario " + kPaper + " --chain " + fit +
                            " --formulation paper --no-robustness --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string yaml = slurp(out);
  EXPECT_NE(yaml.find("modes: [1, 2]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  formulation: paper"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("chain: " + fit), std::string::npos) << yaml;
}

TEST(StabilityTool, ConsistentLoopAndBothModesCompared) {
  const std::string out = ::testing::TempDir() + "/ncs_stab_consistent.yaml";
  const Outcome r = runTool("--scenario " + kPaper + " --formulation consistent --compare-modes" +
                            " --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("formulation consistent"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("consistent model, |Z_0| = 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Compensation modes compared"), std::string::npos) << r.output;
  const std::string yaml = slurp(out);
  // The paper scenario's figures (docs/stability.md): same rho(T), gamma 0.7144 against 0.7212.
  for (const char* key : {"  formulation: consistent", "modes_compared:",
                          "  - formulation: derived", "  - formulation: consistent",
                          "    ms_radius_nominal: 0.84344", "    lmi_status: infeasible",
                          "    robustness_gamma: 0.7143", "    robustness_gamma: 0.7211"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
}

TEST(StabilityTool, BadInputGetsClearErrorsAndCodes) {
  EXPECT_EQ(runTool("").exit_code, 2);
  EXPECT_EQ(runTool("--scenario " + kPaper + " --bogus").exit_code, 2);
  EXPECT_EQ(runTool("--scenario " + kPaper + " --formulation printed").exit_code, 3);
  const Outcome form = runTool("--scenario " + kPaper + " --lmi-form dense");
  EXPECT_EQ(form.exit_code, 3) << form.output;
  EXPECT_NE(form.output.find("must be 'reduced', 'compact' or 'reference'"), std::string::npos)
      << form.output;
  EXPECT_EQ(runTool("--scenario " + kPaper + " --ms-method arnoldi").exit_code, 3);
  const std::string bad = ::testing::TempDir() + "/ncs_fit_bad.yaml";
  std::ofstream(bad) << "states: [1, 2]\ntransition_matrix: [[0.7, 0.4], [0.6, 0.4]]\n";
  Outcome r = runTool("--scenario " + kPaper + " --chain " + bad);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(bad + ": transition_matrix[0]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("must sum to 1"), std::string::npos) << r.output;
  const std::string old = ::testing::TempDir() + "/ncs_fit_old.yaml";
  std::ofstream(old) << "states: [3, 4]\ntransition_matrix: [[0.5, 0.5], [0.5, 0.5]]\n";
  r = runTool("--scenario " + kPaper + " --chain " + old);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("0..m = 0..3"), std::string::npos) << r.output;
  const std::string cert = ::testing::TempDir() + "/ncs_cert_small.yaml";
  std::ofstream(cert) << "modes:\n  - {age: 1, epsilon: 0.1, P: [[1, 0], [0, 1]]}\n"
                         "  - {age: 2, epsilon: 0.1, P: [[1, 0], [0, 1]]}\n  - {age: 3, epsilon: "
                         "0.1, P: [[1, 0], [0, 1]]}\n";
  r = runTool("--scenario " + kPaper + " --no-robustness --certificate " + cert + kFast);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("modes[0].P"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("N = n(m+1) = 8"), std::string::npos) << r.output;
}

TEST(StabilityTool, StrayParamFileHasNoEffectAndASolverTimeoutIsAClearError) {
  const std::string dir = ::testing::TempDir() + "/ncs_stray_cwd";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/param.csdp") << "maxiter=1\nprintlevel=5\naxtol=nonsense\n";
  const std::string a = dir + "/a.yaml", b = dir + "/b.yaml";
  const Outcome clean = runTool("--scenario " + kPaper + " --no-robustness --output " + a + kFast);
  const Outcome stray =
      runTool("--scenario " + kPaper + " --no-robustness --output " + b + kFast, dir);
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  ASSERT_EQ(stray.exit_code, 0) << stray.output;
  EXPECT_EQ(lineWith(slurp(a), "  margin:"), lineWith(slurp(b), "  margin:"));
  EXPECT_FALSE(lineWith(slurp(a), "  margin:").empty());
  const Outcome timeout =
      runTool("--scenario " + kPaper + " --no-robustness --solver-timeout 0.001" + kFast);
  EXPECT_EQ(timeout.exit_code, 6) << timeout.output;
  EXPECT_NE(timeout.output.find("solver failure"), std::string::npos) << timeout.output;
  EXPECT_NE(timeout.output.find("time limit"), std::string::npos) << timeout.output;
}

}  // namespace
