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

TEST(StabilityTool, ExpectedCostOfTheFourLoopsAndItsRefusals) {
  const std::string out = ::testing::TempDir() + "/ncs_stab_cost.yaml";
  const Outcome r =
      runTool("--scenario " + kPaper + " --no-robustness --cost --Q '[[1, 0], [0, 0.5]]'" +
              " --R '[[0.1]]' --W '[[0.02, 0.005], [0.005, 0.01]]' --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Expected cost J = E[x'Qx + u'Ru] per sample"), std::string::npos)
      << r.output;
  const std::string yaml = slurp(out);
  // The figures docs/stability.md shows (test_expected_cost checks them against Monte Carlo).
  for (const char* key :
       {"cost:\n  delay_free: 1.3926", "  uncompensated: 3.1123", "  compensated: 1.5007",
        "  consistent: 1.6346", "cost_weights:", "  W: [[0.02, 0.005], [0.005, 0.01]]"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  // A gain that destabilizes the delayed loops: .inf, not a number.
  const std::string unstable = ::testing::TempDir() + "/ncs_stab_cost_unstable.yaml";
  std::ofstream(unstable) << "controller: {K: [[30.9, 10.14]], m: 3, horizon: 3}\n";
  const std::string merged = ::testing::TempDir() + "/ncs_stab_cost_scenario.yaml";
  {
    std::string paper = slurp(kPaper);
    const size_t at = paper.find("  K: [[10.3, 3.38]]");
    ASSERT_NE(at, std::string::npos);
    paper.replace(at, std::string("  K: [[10.3, 3.38]]").size(), "  K: [[30.9, 10.14]]");
    std::ofstream(merged) << paper;
  }
  const std::string out2 = ::testing::TempDir() + "/ncs_stab_cost2.yaml";
  ASSERT_EQ(runTool("--scenario " + merged + " --no-robustness --cost --output " + out2 + kFast)
                .exit_code,
            0);
  EXPECT_NE(slurp(out2).find(": .inf"), std::string::npos) << slurp(out2);
  // Refusals: W not PSD and wrong sizes (3), a weight without --cost or unreadable (2).
  Outcome bad = runTool("--scenario " + kPaper + " --no-robustness --cost --W '[[1, 0], [0, -1]]'");
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("--W"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("positive semidefinite"), std::string::npos) << bad.output;
  bad = runTool("--scenario " + kPaper + " --no-robustness --cost --Q '[[1]]'");
  EXPECT_EQ(bad.exit_code, 3) << bad.output;
  EXPECT_NE(bad.output.find("must be 2x2"), std::string::npos) << bad.output;
  EXPECT_EQ(
      runTool("--scenario " + kPaper + " --no-robustness --cost --R '[[1, 0], [0, 1]]'").exit_code,
      3);
  EXPECT_EQ(runTool("--scenario " + kPaper + " --no-robustness --W '[[1, 0], [0, 1]]'").exit_code,
            2);
  EXPECT_EQ(runTool("--scenario " + kPaper + " --no-robustness --cost --W 'nonsense'").exit_code,
            2);
}

TEST(StabilityTool, WithoutUncertaintyTheExactTestDecidesAndAgreesWithTheSdp) {
  // D, E1, E2 zero: (18) is the coupled Lyapunov inequality, decided by rho(T) without an SDP;
  // --always-sdp solves it and gives the same verdict and gamma (capped at --gamma-max).
  std::string paper = slurp(kPaper);
  for (const char* key : {"  D: [[0.1, 0.0], [0.0, 0.1]]", "  E1: [[0.02, 0.17], [0.15, 0.12]]",
                          "  E2: [[0.1], [0.09]]"}) {
    const size_t at = paper.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    const std::string k(key);
    paper.replace(at, k.size(),
                  k.substr(0, k.find(':') + 1) + (k[2] == 'D'   ? " [[0, 0], [0, 0]]"
                                                  : k[3] == '1' ? " [[0, 0], [0, 0]]"
                                                                : " [[0], [0]]"));
  }
  const std::string scenario = ::testing::TempDir() + "/ncs_stab_zero_uncertainty.yaml";
  std::ofstream(scenario) << paper;
  const std::string a = ::testing::TempDir() + "/ncs_stab_exact.yaml";
  const std::string b = ::testing::TempDir() + "/ncs_stab_sdp.yaml";
  const Outcome exact = runTool("--scenario " + scenario + " --gamma-max 4 --output " + a + kFast);
  ASSERT_EQ(exact.exit_code, 0) << exact.output;
  EXPECT_NE(exact.output.find("decided by the exact mean-square test (no SDP)"), std::string::npos)
      << exact.output;
  const Outcome sdp =
      runTool("--scenario " + scenario + " --gamma-max 4 --always-sdp --output " + b + kFast);
  ASSERT_EQ(sdp.exit_code, 0) << sdp.output;
  for (const std::string key :
       {"  status:", "  robustness_gamma:", "  robustness_capped:", "stable:"}) {
    EXPECT_EQ(lineWith(slurp(a), key), lineWith(slurp(b), key)) << key;
  }
  EXPECT_EQ(lineWith(slurp(a), "  status:"), "  status: feasible");
  EXPECT_EQ(lineWith(slurp(a), "  decided_by:"), "  decided_by: mean_square_test");
  EXPECT_EQ(lineWith(slurp(b), "  decided_by:"), "  decided_by: sdp");
  EXPECT_EQ(lineWith(slurp(a), "  robustness_solves:"), "  robustness_solves: 0");
}

// The scenario with controller.fallback_K given as @p gain (a YAML matrix), written to a file.
std::string withFallbackGain(const std::string& name, const std::string& gain) {
  std::string text = slurp(kPaper);
  const std::string line = "# fallback_K: [[10.3, 3.38]]";
  text.replace(text.find(line), line.size(), "fallback_K: " + gain);
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(StabilityTool, FallbackLoopRadiusAndAFallbackGainOfTheWrongSize) {
  const std::string out = ::testing::TempDir() + "/ncs_stab_fallback.yaml";
  // K_fb = K by default: rho(A - BK), whose square is the nominal mean-square radius of the
  // compensated loop (docs/stability.md).
  Outcome r = runTool("--scenario " + kPaper + " --no-robustness --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("K_fb = controller.K (no controller.fallback_K)"), std::string::npos)
      << r.output;
  const std::string line = lineWith(r.output, "  rho(A - B K_fb) = ");
  ASSERT_FALSE(line.empty()) << r.output;
  const double rho = std::stod(line.substr(line.find('=') + 1));
  EXPECT_NEAR(rho * rho, 0.843444, 1e-6) << line;
  EXPECT_NE(line.find("-> stable"), std::string::npos) << line;
  std::string yaml = slurp(out);
  for (const char* key :
       {"fallback_loop:", "  gain: controller.K", "  spectral_radius: 0.918", "  stable: true"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  // K_fb = 0 leaves the open loop: rho(A) = 1.0013 + 0.05, not stable, and said so.
  r = runTool("--scenario " + withFallbackGain("zero_fb.yaml", "[[0.0, 0.0]]") +
              " --no-robustness --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("K_fb = controller.fallback_K"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rho(A - B K_fb) = 1.0513"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-> NOT stable"), std::string::npos) << r.output;
  yaml = slurp(out);
  EXPECT_NE(yaml.find("  gain: controller.fallback_K"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  stable: false"), std::string::npos) << yaml;
  // A gain that does not act on the model's state is refused: exit 3, key, value and rule.
  r = runTool("--scenario " + withFallbackGain("wrong_fb.yaml", "[[1.0, 2.0, 3.0]]") + kFast);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("controller.fallback_K"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1x3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("must be 1x2"), std::string::npos) << r.output;
}

// The paper scenario with an estimator block appended, written to a file.
std::string withEstimator(const std::string& name, const std::string& block) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << slurp(kPaper) << "\nestimator:\n" << block;
  return path;
}

TEST(StabilityTool, EstimatorErrorRadiusBesideTheVerdicts) {
  const std::string out = ::testing::TempDir() + "/ncs_stab_estimator.yaml";
  // Without the block: no estimator line, no estimator key.
  Outcome r = runTool("--scenario " + kPaper + " --no-robustness --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("rho((I - L C) A)"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(out).find("estimator:"), std::string::npos);
  // Both states measured almost without noise: L -> I, (I - L C) A -> 0.
  r = runTool("--scenario " +
              withEstimator("est_exact.yaml",
                            "  C: [[1.0, 0.0], [0.0, 1.0]]\n  measurement_std: [1e-6, 1e-6]\n"
                            "  process_std: [1.0, 1.0]\n") +
              " --no-robustness --output " + out + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string line = lineWith(r.output, "  rho((I - L C) A) = ");
  ASSERT_FALSE(line.empty()) << r.output;
  EXPECT_LT(std::stod(line.substr(line.find('=') + 1)), 1e-3) << line;
  EXPECT_NE(line.find("-> the estimate error decays"), std::string::npos) << line;
  std::string yaml = slurp(out);
  EXPECT_NE(yaml.find("estimator:\n  error_spectral_radius: "), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  stable: true"), std::string::npos) << yaml;
  // One noisy entry and a near-exact model: the filter barely corrects, its error keeps the
  // stable eigenvalue 0.9513 of A and mirrors the unstable 1.0513 to 1/1.0513 = 0.9512.
  r = runTool("--scenario " +
              withEstimator("est_slow.yaml",
                            "  C: [[1.0, 0.0]]\n  measurement_std: [100.0]\n"
                            "  process_std: [1e-4, 1e-4]\n") +
              " --no-robustness" + kFast);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  line = lineWith(r.output, "  rho((I - L C) A) = ");
  EXPECT_NEAR(std::stod(line.substr(line.find('=') + 1)), 0.9513, 2e-4) << line;
  // An undetectable measurement is refused as the scenario loads: exit 3 with the rank.
  r = runTool("--scenario " +
              withEstimator("est_bad.yaml",
                            "  C: [[1.0, -1.0]]\n  measurement_std: [0.1]\n"
                            "  process_std: [0.01, 0.01]\n") +
              kFast);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("rank [lambda I - A; C] = 1 < n = 2"), std::string::npos) << r.output;
}

}  // namespace
