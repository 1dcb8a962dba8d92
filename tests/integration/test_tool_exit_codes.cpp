// The exit-code table (docs/testing.md "Exit codes") as each tool ends: 0 (or 1, a negative
// answer), 2 usage, 3 configuration or content, 4 I/O, and the resource bounds (exit 3 before
// anything is allocated). Internal errors (5) and std::bad_alloc (7) cannot be provoked in a tool
// without a hack: test/cli/test_tool_runner.cpp throws them through the same ladder.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tool_runner.h"

namespace {

using ncs_test::Outcome;
using ncs_test::runBinary;
using ncs_test::slurp;

const std::string kPaper = std::string(NCS_CONFIG_DIR) + "/paper_scenario.yaml";

std::string dir() {
  static const std::string d = [] {
    std::string path = ::testing::TempDir() + "/ncs_exit_codes";
    for (size_t at; (at = path.find("//")) != std::string::npos;) path.erase(at, 1);
    std::filesystem::create_directories(path);
    return path;
  }();
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The paper scenario with each line @p from[i] replaced by @p to[i] (each must occur).
std::string scenarioWith(const std::string& name, const std::vector<std::string>& from,
                         const std::vector<std::string>& to) {
  std::string text = slurp(kPaper);
  for (size_t i = 0; i < from.size(); ++i) {
    const size_t at = text.find("\n" + from[i] + "\n");
    EXPECT_NE(at, std::string::npos) << from[i];
    if (at != std::string::npos) text.replace(at + 1, from[i].size(), to[i]);
  }
  return write(name, text);
}
std::string scenarioWith(const std::string& name, const std::string& from, const std::string& to) {
  return scenarioWith(name, std::vector<std::string>{from}, std::vector<std::string>{to});
}

// @p line must be one whole line of the output.
void expectLine(const Outcome& r, const std::string& line) {
  EXPECT_NE(("\n" + r.output).find("\n" + line + "\n"), std::string::npos) << "expected the line\n"
                                                                           << line << "\nin\n"
                                                                           << r.output;
}

// --- simulate_scenario ------------------------------------------------------------------------

Outcome simulate(const std::string& args) {
  return runBinary("simulate_scenario", args);
}

TEST(ExitCodes, SimulateScenario) {
  EXPECT_EQ(simulate("--scenario " + kPaper + " --out " + dir() + "/sim").exit_code, 0);
  Outcome r = simulate("--scenario " + kPaper + " --bogus 1");
  EXPECT_EQ(r.exit_code, 2);
  expectLine(r, "simulate_scenario: unknown option --bogus");
  r = simulate("--scenario " +
               scenarioWith("period.yaml", "sampling_period_s: 0.5", "sampling_period_s: -0.5"));
  EXPECT_EQ(r.exit_code, 3);
  expectLine(r, "simulate_scenario: " + dir() +
                    "/period.yaml: sampling_period_s: value -0.500000 is invalid: "
                    "must be > 0 (seconds)");
  r = simulate("--scenario /nonexistent/scenario.yaml");
  EXPECT_EQ(r.exit_code, 4);
  expectLine(r,
             "simulate_scenario: /nonexistent/scenario.yaml: cannot be opened for reading: No such "
             "file or "
             "directory");
  write("file", "");
  r = simulate("--scenario " + kPaper + " --out " + dir() + "/file/sub");
  EXPECT_EQ(r.exit_code, 4);
  expectLine(r, "simulate_scenario: " + dir() +
                    "/file/sub/: cannot create the directory: Not a directory");
}

TEST(ExitCodes, SimulateScenarioRefusesOversizedRunsBeforeAllocating) {
  Outcome r = simulate("--out " + dir() + "/never --scenario " +
                       scenarioWith("steps.yaml", "steps: 200", "steps: 1000000000000"));
  EXPECT_EQ(r.exit_code, 3);
  expectLine(r, "simulate_scenario: " + dir() +
                    "/steps.yaml: steps + warmup_steps: value 1000000000000 + 4 is "
                    "invalid: needs an estimated 7.6e+05 GiB of memory (4 variants x steps rows of "
                    "the trajectory and "
                    "the age path), above the bound of 2.0 GiB");
  r = simulate("--out " + dir() + "/never --scenario " +
               scenarioWith("horizon.yaml", "  horizon: 3", "  horizon: 10000000000"));
  EXPECT_EQ(r.exit_code, 3);
  expectLine(r, "simulate_scenario: " + dir() +
                    "/horizon.yaml: controller.horizon: value 10000000000 is invalid: "
                    "needs an estimated 1229.3 GiB of memory ((m + 2) packets of H + 1 predicted "
                    "steps and H + 1 "
                    "warm-up ages), above the bound of 2.0 GiB");
}

// --- replay_check ------------------------------------------------------------------------------

TEST(ExitCodes, ReplayCheck) {
  // One delay state (age 1 always): the ages of the run are known, so the log is complete.
  std::string text = slurp(kPaper);
  const size_t from = text.find("delay:"), to = text.find("setpoint:");
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos);
  text.replace(from, to - from, "delay:\n  states: [1]\n  transition_matrix: [[1.0]]\n");
  const std::string scenario = write("one_age.yaml", text);
  const std::string out = dir() + "/replay";
  ASSERT_EQ(simulate("--scenario " + scenario + " --out " + out).exit_code, 0);
  {
    std::ofstream ages(out + "/compensated/ages.csv");
    ages << "k,age,source_k,held,deadline_miss\n";
    for (int k = -4; k < 200; ++k) ages << k << ",1," << k - 1 << ",0,0\n";
  }
  const std::string args =
      "--scenario " + scenario + " --results " + out + " --variants compensated";
  Outcome r = runBinary("replay_check", args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expectLine(r, "replay matches (tolerance 1.0e-09)");
  r = runBinary("replay_check", args + " --tolerance x");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = runBinary("replay_check",
                "--scenario " + scenario + " --results " + out + " --variants uncompensated");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  expectLine(r, "replay_check: " + out + "/uncompensated/ages.csv: cannot be opened for reading");
  write("bad_ages.csv", "");
  std::ofstream(out + "/compensated/ages.csv") << "k,age\n";
  r = runBinary("replay_check", args);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  expectLine(r, "replay_check: " + out +
                    "/compensated/ages.csv:1: value header 'k,age' is invalid: must be "
                    "k,age,source_k,held,deadline_miss,clipped,safe_state (or, from older "
                    "runs, k,age,source_k,held,deadline_miss)");
}

// --- check_stability ---------------------------------------------------------------------------

Outcome stability(const std::string& args) {
  return runBinary("check_stability", args + " --no-robustness --mc-paths 20 --mc-steps 20");
}

TEST(ExitCodes, CheckStability) {
  EXPECT_EQ(stability("--scenario " + kPaper).exit_code, 0);
  Outcome r = stability("--scenario " + kPaper + " --gamma-tol 2");
  EXPECT_EQ(r.exit_code, 2);
  expectLine(r, "check_stability: --gamma-tol: must be in (0, 1)");
  r = stability("--scenario " + kPaper + " --chain " + write("chain.yaml", "states: [1]\n"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  r = stability("--scenario /nonexistent/scenario.yaml");
  EXPECT_EQ(r.exit_code, 4);
  expectLine(
      r,
      "check_stability: /nonexistent/scenario.yaml: cannot be opened for reading: No such file or "
      "directory");
  write("file", "");
  r = stability("--scenario " + kPaper + " --output " + dir() + "/file/stability.yaml");
  EXPECT_EQ(r.exit_code, 4) << r.output;
}

TEST(ExitCodes, CheckStabilityRefusesAnOversizedExtendedModel) {
  // The dense mean-square operator of N = 122 does not fit; the Krylov test and the reduced LMI
  // (three ages of 61) would, so the size that refuses those is larger.
  const std::string path = scenarioWith("big_m.yaml", {"  m: 3", "  horizon: 3", "warmup_steps: 4"},
                                        {"  m: 60", "  horizon: 60", "warmup_steps: 61"});
  Outcome r = stability("--scenario " + path + " --ms-method dense");
  EXPECT_EQ(r.exit_code, 3);
  expectLine(r, "check_stability: " + path +
                    ": controller.m: value 60 is invalid: needs an estimated 29.7 GiB of "
                    "memory (extended size N = n(m+1) = 122 with 3 modes: the mean-square test "
                    "(dense)), above the bound of 2.0 GiB");
  const std::string huge =
      scenarioWith("huge_m.yaml", {"  m: 3", "  horizon: 3", "warmup_steps: 4"},
                   {"  m: 1000", "  horizon: 1000", "warmup_steps: 1001"});
  r = stability("--scenario " + huge);
  EXPECT_EQ(r.exit_code, 3);
  expectLine(r, "check_stability: " + huge +
                    ": controller.m: value 1000 is invalid: needs an estimated 4.0 GiB of "
                    "memory (extended size N = n(m+1) = 2002 with 3 modes: the mean-square test "
                    "(krylov)), above the bound of 2.0 GiB");
}

// --- fit_delay_chain ---------------------------------------------------------------------------

Outcome fit(const std::string& args) {
  return runBinary("fit_delay_chain", args + " --output " + dir() + "/fit.yaml");
}

TEST(ExitCodes, FitDelayChain) {
  std::string ages = "k,age\n";
  for (int k = 0; k < 50; ++k)
    ages += std::to_string(k) + "," + std::to_string(1 + (k * 7 % 3)) + "\n";
  const std::string csv = write("ages.csv", ages);
  EXPECT_EQ(fit("--input " + csv).exit_code, 0);
  Outcome r = fit("--input " + csv + " --prior -1");
  EXPECT_EQ(r.exit_code, 2);
  expectLine(r, "fit_delay_chain: --prior: value '-1' must be >= 0");
  r = fit("--input /nonexistent/ages.csv");
  EXPECT_EQ(r.exit_code, 4);
  r = runBinary("fit_delay_chain", "--input " + csv + " --output /nonexistent/fit.yaml");
  EXPECT_EQ(r.exit_code, 4);
  expectLine(r,
             "fit_delay_chain: /nonexistent/fit.yaml: cannot be opened for writing (check the "
             "directory exists)");
  r = fit("--input " + csv + " --states 0-1000");
  EXPECT_EQ(r.exit_code, 3);
  expectLine(r,
             "fit_delay_chain: --states: value '0-1000' is invalid: needs an estimated 1.5e+04 GiB "
             "of memory "
             "(1001 states: the information of the s(s-1) free probabilities), above the bound of "
             "2.0 GiB");
  r = fit("--input " + write("wide.csv", "k,age\n0,1\n1,1000000\n2,1\n"));
  EXPECT_EQ(r.exit_code, 3);
  expectLine(
      r, "fit_delay_chain: " + dir() +
             "/wide.csv: observed ages: value 1..1000000 is invalid: needs an "
             "estimated 1.5e+16 GiB of memory (1000000 states: the information of the s(s-1) free "
             "probabilities), above the bound of 2.0 GiB");
}

// --- bag_to_results ----------------------------------------------------------------------------

TEST(ExitCodes, BagToResults) {
  const std::string bag_path = dir() + "/other.bag";
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    std_msgs::String text;
    text.data = "not a loop topic";
    bag.write("/chatter", ros::Time(1.0), text);
  }
  // A bag without the loops' topics: written, every logged instant missing (1).
  Outcome r =
      runBinary("bag_to_results", "--quiet --bag " + bag_path + " --output " + dir() + "/b2r");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  r = runBinary("bag_to_results", "--bag " + bag_path);
  EXPECT_EQ(r.exit_code, 2);
  expectLine(r, "bag_to_results: option --output is required");
  r = runBinary("bag_to_results", "--quiet --bag " + bag_path + " --output " + dir() +
                                      "/b2r --scenario " +
                                      scenarioWith("b2r.yaml", "steps: 200", "steps: 0"));
  EXPECT_EQ(r.exit_code, 3);
  r = runBinary("bag_to_results", "--quiet --bag /nonexistent.bag --output " + dir() + "/b2r");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  r = runBinary("bag_to_results", "--quiet --bag " + write("text.bag", "not a bag\n") +
                                      " --output " + dir() + "/b2r");
  EXPECT_EQ(r.exit_code, 4) << r.output;
}

}  // namespace
