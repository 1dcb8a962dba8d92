// The ROS loop is the paper's loop: each variant's logged trajectory (the paper's three and the
// consistent one) equals the core simulator replayed with the logged ages (1e-9 relative), with
// no deadline miss at T = 20 ms, and the age model realizes exactly the age sequence the offline
// simulator draws for the scenario's seed.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <fstream>
#include <sstream>

#include "ncs_compensation/evaluation/replay.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

std::string g_results_dir;

std::map<std::string, std::vector<std::string>> readSummary(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::map<std::string, std::vector<std::string>> rows;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows[cells.at(0)] = cells;
  }
  return rows;
}

class PaperLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh;
    scenario_ = parseScenario(paramsAsYaml(nh, "scenario", true));
  }
  Scenario scenario_;
};

TEST_F(PaperLoop, EveryVariantEqualsTheSimulatorReplayedWithItsAges) {
  for (Variant v : allVariants()) {
    const ReplayReport r = replayVariant(scenario_, g_results_dir, v);
    EXPECT_EQ(r.rows, static_cast<size_t>(scenario_.steps)) << toString(v);
    EXPECT_TRUE(r.ages_equal) << toString(v) << ": " << r.first_difference;
    EXPECT_LE(r.max_rel_error_x, 1e-9) << toString(v);
    EXPECT_LE(r.max_rel_error_u, 1e-9) << toString(v);
  }
}

TEST_F(PaperLoop, NoDeadlineMissAtTwentyMilliseconds) {
  const auto summary = readSummary(g_results_dir + "/summary.csv");
  ASSERT_EQ(summary.size(), allVariants().size());
  for (const auto& row : summary) EXPECT_EQ(row.second.at(7), "0") << row.first;
}

TEST_F(PaperLoop, TheAgeModelRealizesTheOfflineAgeSequence) {
  const std::vector<int64_t> drawn = scenario_.sampleAges(scenario_.seed);
  for (Variant v : {Variant::kUncompensated, Variant::kCompensated, Variant::kConsistent}) {
    const auto logged = readAges(g_results_dir + "/" + toString(v) + "/ages.csv");
    size_t compared = 0;
    for (const AgeRecord& a : logged) {
      if (a.k < 0 || a.k >= scenario_.steps) continue;  // warm-up ages are clipped at start-up
      EXPECT_EQ(a.age, drawn.at(static_cast<size_t>(a.k + scenario_.warmup_steps)))
          << toString(v) << " k=" << a.k;
      ++compared;
    }
    EXPECT_EQ(compared, static_cast<size_t>(scenario_.steps)) << toString(v);
  }
  const auto free_ages = readAges(g_results_dir + "/delay_free/ages.csv");
  for (const AgeRecord& a : free_ages) {
    if (a.k >= 0 && a.k < scenario_.steps) EXPECT_EQ(a.age, 0) << "delay_free k=" << a.k;
  }
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_paper_loop");
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("results_dir", ncs::g_results_dir, "/tmp/ncs_rostest_paper_loop");
  if (!ncs_test::waitForRunLogger(90.0)) {
    ADD_FAILURE() << "the run logger did not finish within 90 s";
  }
  return RUN_ALL_TESTS();
}
