// Loops by name: the run logger given two loop namespaces of depth 3 and their roles writes each
// loop's files under its namespace (lab/robot1/compensated/...), names the loops in summary.csv
// and loops.csv, and each logged trajectory equals the core simulator replayed with its ages.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <fstream>
#include <sstream>

#include "late_instants.h"
#include "ncs_compensation/evaluation/replay.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

std::string g_results_dir;

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string firstCell(const std::string& line) {
  return line.substr(0, line.find(','));
}

class NamedLoops : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh;
    scenario_ = parseScenario(paramsAsYaml(nh, "scenario", true));
  }
  Scenario scenario_;
};

TEST_F(NamedLoops, LoopsCsvListsEachNamespaceWithItsRole) {
  EXPECT_EQ(lines(g_results_dir + "/loops.csv"),
            (std::vector<std::string>{"loop,role", "lab/robot1/compensated,compensated",
                                      "lab/robot2/uncompensated,uncompensated"}));
}

TEST_F(NamedLoops, SummaryHasOneRowPerLoopByName) {
  const auto summary = lines(g_results_dir + "/summary.csv");
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(firstCell(summary[1]), "lab/robot1/compensated");
  EXPECT_EQ(firstCell(summary[2]), "lab/robot2/uncompensated");
}

TEST_F(NamedLoops, EachLoopEqualsTheSimulatorReplayedWithItsAges) {
  const std::vector<std::pair<std::string, Variant>> loops = {
      {"lab/robot1/compensated", Variant::kCompensated},
      {"lab/robot2/uncompensated", Variant::kUncompensated}};
  for (const auto& loop : loops) {
    ncs_test::expectReplayExact(replayVariant(scenario_, g_results_dir, loop.second, loop.first),
                                scenario_.steps, loop.first);
    // The per-loop files of the contract, under the loop's namespace.
    for (const char* file : {"steps.csv", "counters.csv", "proxy_events.csv", "receipts.csv"}) {
      EXPECT_GT(lines(g_results_dir + "/" + loop.first + "/" + file).size(), 1u)
          << loop.first << "/" << file;
    }
  }
}

TEST_F(NamedLoops, TheAgeModelRealizesTheOfflineAgeSequenceInBothLoops) {
  const std::vector<int64_t> drawn = scenario_.sampleAges(scenario_.seed);
  for (const char* loop : {"lab/robot1/compensated", "lab/robot2/uncompensated"}) {
    size_t compared = 0;
    for (const AgeRecord& a : readAges(g_results_dir + "/" + loop + "/ages.csv")) {
      if (a.k < 0 || a.k >= scenario_.steps) continue;  // warm-up ages are clipped at start-up
      EXPECT_EQ(a.age, drawn.at(static_cast<size_t>(a.k + scenario_.warmup_steps)))
          << loop << " k=" << a.k;
      ++compared;
    }
    EXPECT_EQ(compared, static_cast<size_t>(scenario_.steps)) << loop;
  }
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_named_loops");
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("results_dir", ncs::g_results_dir, "/tmp/ncs_rostest_named_loops");
  if (!ncs_test::waitForRunLogger(90.0))
    ADD_FAILURE() << "the run logger did not finish within 90 s";
  return RUN_ALL_TESTS();
}
