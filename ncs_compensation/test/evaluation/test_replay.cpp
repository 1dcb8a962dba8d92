#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/evaluation/metrics.h"
#include "ncs_compensation/evaluation/replay.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {
namespace {

std::string scratchDir() {
  char pattern[] = "/tmp/ncs_test_replay_XXXXXX";
  const char* dir = mkdtemp(pattern);
  EXPECT_NE(dir, nullptr);
  return dir ? dir : "/tmp";
}

// The offline run written as a ROS run would be (trajectory.csv + ages.csv).
std::vector<AgeRecord> writeRun(const Scenario& s, const std::string& dir,
                                const std::vector<int64_t>& ages,
                                Variant variant = Variant::kCompensated) {
  const LoopResult run =
      simulateLoop(variant, s.plantModel(), s.predictor(), s.setpoint, ages, s.loopOptions());
  writeTrajectory(dir, run, computeMetrics(run));
  std::vector<AgeRecord> records;
  for (int64_t k = -s.warmup_steps; k < s.steps; ++k) {
    AgeRecord r;
    r.k = k;
    r.age = ages[static_cast<size_t>(k + s.warmup_steps)];
    r.source_k = k - r.age;
    r.held = r.age > s.horizon;
    records.push_back(r);
  }
  writeAges(dir, variant, records);
  return records;
}

TEST(Replay, OfflineRunReplaysExactly) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const std::string dir = scratchDir();
  writeRun(s, dir, s.sampleAges(3));
  const ReplayReport report = replayVariant(s, dir, Variant::kCompensated);
  EXPECT_TRUE(report.ages_equal) << report.first_difference;
  EXPECT_EQ(report.rows, static_cast<size_t>(s.steps));
  EXPECT_EQ(report.max_rel_error_x, 0.0);
  EXPECT_EQ(report.max_rel_error_u, 0.0);
  std::filesystem::remove_all(dir);
}

TEST(Replay, ConsistentRunReplaysExactlyThroughItsOwnMode) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const std::string dir = scratchDir();
  writeRun(s, dir, s.sampleAges(3), Variant::kConsistent);
  const ReplayReport report = replayVariant(s, dir, Variant::kConsistent);
  EXPECT_TRUE(report.ages_equal) << report.first_difference;
  EXPECT_EQ(report.rows, static_cast<size_t>(s.steps));
  EXPECT_EQ(report.max_rel_error_x, 0.0);
  EXPECT_EQ(report.max_rel_error_u, 0.0);
  // The same files replayed as the paper's compensation differ (F(k) = sin k): the replay tells
  // the two modes apart, so a ROS actuator in the wrong mode would not pass.
  std::filesystem::rename(dir + "/consistent", dir + "/compensated");
  const ReplayReport as_compensated = replayVariant(s, dir, Variant::kCompensated);
  EXPECT_TRUE(as_compensated.ages_equal);
  EXPECT_GT(as_compensated.max_rel_error_u, 1e-6);
  std::filesystem::remove_all(dir);
}

TEST(Replay, DisturbancesAreReplayedAtTheirInstants) {
  // The plant node applies the scenario's disturbances as the simulator does; a run with them
  // replays exactly, and the same files replayed without them do not.
  Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  s.disturbances = {Disturbance{10, Eigen::VectorXd::Ones(2)}};
  const std::string dir = scratchDir();
  writeRun(s, dir, s.sampleAges(3), Variant::kConsistent);
  const ReplayReport with = replayVariant(s, dir, Variant::kConsistent);
  EXPECT_EQ(with.max_rel_error_x, 0.0);
  EXPECT_EQ(with.max_rel_error_u, 0.0);
  s.disturbances.clear();
  EXPECT_GT(replayVariant(s, dir, Variant::kConsistent).max_rel_error_x, 1e-3);
  std::filesystem::remove_all(dir);
}

TEST(Replay, AgesKeepTheActuatorsFlagsAndOlderFilesStillRead) {
  const std::string dir = scratchDir();
  std::vector<AgeRecord> in(3);
  in[0] = {-1, -1, 0, true, false, false, false};
  in[1] = {0, 1, -1, false, false, true, false};
  in[2] = {1, 5, -4, true, true, false, true};
  writeAges(dir, "lab/robot1", in);
  const std::vector<AgeRecord> out = readAges(dir + "/lab/robot1/ages.csv");
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].k, in[i].k);
    EXPECT_EQ(out[i].age, in[i].age);
    EXPECT_EQ(out[i].source_k, in[i].source_k);
    EXPECT_EQ(out[i].held, in[i].held);
    EXPECT_EQ(out[i].deadline_miss, in[i].deadline_miss);
    EXPECT_EQ(out[i].clipped, in[i].clipped) << i;
    EXPECT_EQ(out[i].safe_state, in[i].safe_state) << i;
  }
  const std::string legacy = dir + "/legacy_ages.csv";
  std::ofstream(legacy) << "k,age,source_k,held,deadline_miss\n0,1,-1,0,1\n";
  const std::vector<AgeRecord> old = readAges(legacy);
  ASSERT_EQ(old.size(), 1u);
  EXPECT_TRUE(old[0].deadline_miss);
  EXPECT_FALSE(old[0].clipped);
  EXPECT_FALSE(old[0].safe_state);
  for (const char* bad : {"k,age,source_k,held,deadline_miss,clipped,safe_state\n0,1,-1,0,1\n",
                          "k,age,source_k,held,deadline_miss\n0,1,-1,0;1\n"}) {
    std::ofstream(legacy) << bad;
    try {
      readAges(legacy);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(legacy + ":2"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

// What the run logger writes for a late actuator tick at k = 51: the replay compares k = 0..50
// and says it stopped there; a difference before the miss is still found.
TEST(Replay, ComparesUpToTheFirstDeadlineMissAndSaysWhere) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const std::string dir = scratchDir();
  std::vector<AgeRecord> records = writeRun(s, dir, s.sampleAges(3));
  AgeRecord& miss = records[static_cast<size_t>(51 + s.warmup_steps)];
  miss.age = -1;
  miss.source_k = 0;
  miss.held = true;
  miss.deadline_miss = true;
  records[static_cast<size_t>(60 + s.warmup_steps)].deadline_miss = true;
  writeAges(dir, Variant::kCompensated, records);
  ReplayReport report = replayVariant(s, dir, Variant::kCompensated);
  ASSERT_TRUE(report.first_deadline_miss_k.has_value());
  EXPECT_EQ(*report.first_deadline_miss_k, 51);
  EXPECT_EQ(report.rows, static_cast<size_t>(s.steps));
  EXPECT_EQ(report.rows_compared, 51u);
  EXPECT_TRUE(report.ages_equal) << report.first_difference;
  EXPECT_EQ(report.max_rel_error_x, 0.0);

  // The trajectory of other ages with these ages: a difference before the miss is found.
  writeRun(s, dir, s.sampleAges(4));
  writeAges(dir, Variant::kCompensated, records);
  report = replayVariant(s, dir, Variant::kCompensated);
  EXPECT_FALSE(report.ages_equal && report.max_rel_error_x == 0.0)
      << "a trajectory of other ages matched the replay";

  // A miss in the warm-up leaves nothing to compare, and the report says so.
  records[0].deadline_miss = true;
  writeAges(dir, Variant::kCompensated, records);
  report = replayVariant(s, dir, Variant::kCompensated);
  EXPECT_EQ(*report.first_deadline_miss_k, -s.warmup_steps);
  EXPECT_EQ(report.rows_compared, 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ncs
