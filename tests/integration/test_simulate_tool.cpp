// The offline `ncs run` path: simulate_scenario writes the results contract, refuses bad input
// with a message naming key, value and rule, and exits with the documented codes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "tool_runner.h"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using ncs_test::Outcome;
using ncs_test::slurp;

Outcome runTool(const std::string& args) {
  return ncs_test::runBinary("simulate_scenario", args);
}

int lineCount(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

const std::string kPaper = std::string(NCS_CONFIG_DIR) + "/paper_scenario.yaml";

TEST(SimulateTool, WritesTheResultsContractForThePaperScenario) {
  const std::string out = ::testing::TempDir() + "/ncs_sim_tool";
  const Outcome r = runTool("--scenario " + kPaper + " --out " + out + " --seeds 1-3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = slurp(out + "/summary.csv");
  EXPECT_EQ(lineCount(summary), 5) << summary;  // header + the four variants
  for (const char* v : {"delay_free", "uncompensated", "compensated", "consistent"}) {
    const std::string traj = slurp(out + "/" + v + "/trajectory.csv");
    EXPECT_EQ(lineCount(traj), 201) << v;  // header + k = 0..199
    EXPECT_EQ(traj.rfind("k,setpoint,x1,x2,y1,u1,age,source_k,held\n0,1,", 0), 0u) << v;
  }
  EXPECT_NE(slurp(out + "/summary.md").find("| compensated |"), std::string::npos);
  EXPECT_NE(slurp(out + "/summary.md").find("| consistent |"), std::string::npos);
  EXPECT_EQ(lineCount(slurp(out + "/seeds.csv")), 1 + 3 * 4);
  EXPECT_NE(r.output.find("over 3 seeds"), std::string::npos) << r.output;
  const std::string seeds_md = slurp(out + "/seeds_summary.md");
  EXPECT_NE(seeds_md.find("IAE / delay-free median (max)"), std::string::npos) << seeds_md;
  EXPECT_NE(seeds_md.find("| delay_free | 3 |"), std::string::npos) << seeds_md;
  EXPECT_NE(slurp(out + "/seeds_summary.csv").find("consistent,3,iae_over_delay_free,"),
            std::string::npos);
  // Same seed, same bytes.
  const std::string before = slurp(out + "/compensated/trajectory.csv");
  ASSERT_EQ(runTool("--scenario " + kPaper + " --out " + out).exit_code, 0);
  EXPECT_EQ(slurp(out + "/compensated/trajectory.csv"), before);
}

TEST(SimulateTool, RefusesABadScenarioNamingKeyValueAndRule) {
  const std::string bad = ::testing::TempDir() + "/bad_scenario.yaml";
  std::string text = slurp(kPaper);
  text.replace(text.find("sampling_period_s: 0.5"), 22, "sampling_period_s: -0.5");
  std::ofstream(bad) << text;
  const Outcome r = runTool("--scenario " + bad + " --out " + ::testing::TempDir() + "/x");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("sampling_period_s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-0.5"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("must be > 0"), std::string::npos) << r.output;
}

TEST(SimulateTool, UsageErrorsExitWithTwo) {
  EXPECT_EQ(runTool("").exit_code, 2);
  EXPECT_EQ(runTool("--scenario " + kPaper + " --bogus 1").exit_code, 2);
  EXPECT_EQ(runTool("--scenario " + kPaper + " --seeds x").exit_code, 2);
  const Outcome missing = runTool("--scenario /nonexistent.yaml");
  EXPECT_EQ(missing.exit_code, 4);  // cannot be read: I/O, not configuration
  EXPECT_NE(missing.output.find("/nonexistent.yaml"), std::string::npos);
}

}  // namespace
