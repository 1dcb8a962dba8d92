// The ROS loop is the paper's loop: each variant's logged trajectory (the paper's three and the
// consistent one) equals the core simulator replayed with the logged ages (1e-9 relative), and
// the age model realizes the age sequence the offline simulator draws for the scenario's seed.
// T = 20 ms is real time on a shared machine: up to 5 % of the instants may be late (a deadline
// miss, or an age larger than drawn, never smaller; late_instants.h), every other one is exact.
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
  for (Variant v : allVariants())
    ncs_test::expectReplayExact(replayVariant(scenario_, g_results_dir, v), scenario_.steps,
                                toString(v));
}

TEST_F(PaperLoop, FewDeadlineMissesAtTwentyMilliseconds) {
  const auto summary = readSummary(g_results_dir + "/summary.csv");
  ASSERT_EQ(summary.size(), allVariants().size());
  for (const auto& row : summary) {
    const uint64_t misses = std::stoull(row.second.at(7));
    EXPECT_LE(misses, ncs_test::lateAllowance(scenario_.steps)) << row.first;
    if (misses > 0) std::printf("%s: %lu deadline misses\n", row.first.c_str(), misses);
  }
}

TEST_F(PaperLoop, TheAgeModelRealizesTheOfflineAgeSequence) {
  const std::vector<int64_t> drawn = scenario_.sampleAges(scenario_.seed);
  const uint64_t allowed = ncs_test::lateAllowance(scenario_.steps);
  for (Variant v : allVariants()) {
    const auto logged = readAges(g_results_dir + "/" + toString(v) + "/ages.csv");
    size_t compared = 0;
    uint64_t late = 0;
    for (const AgeRecord& a : logged) {
      if (a.k < 0 || a.k >= scenario_.steps) continue;  // warm-up ages are clipped at start-up
      ++compared;
      if (a.deadline_miss) {  // the actuator's record of a missed instant has no age
        ++late;
        continue;
      }
      const int64_t want = v == Variant::kDelayFree
                               ? 0
                               : drawn.at(static_cast<size_t>(a.k + scenario_.warmup_steps));
      // A packet that came late leaves an older one in the buffer: a larger age, never smaller.
      EXPECT_GE(a.age, want) << toString(v) << " k=" << a.k;
      if (a.age != want) ++late;
    }
    EXPECT_EQ(compared, static_cast<size_t>(scenario_.steps)) << toString(v);
    EXPECT_LE(late, allowed) << toString(v) << ": instants whose age differs from the drawn one";
    if (late > 0) std::printf("%s: %lu late instants\n", toString(v).c_str(), late);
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
