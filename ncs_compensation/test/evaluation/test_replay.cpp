#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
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
                                const std::vector<int64_t>& ages) {
  const LoopResult run = simulateLoop(Variant::kCompensated, s.plantModel(), s.predictor(),
                                      s.setpoint, ages, s.loopOptions());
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
  writeAges(dir, Variant::kCompensated, records);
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

TEST(Replay, DeadlineMissIsRefusedNamingTheInstant) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const std::string dir = scratchDir();
  std::vector<AgeRecord> records = writeRun(s, dir, s.sampleAges(3));
  // What the run logger writes for a late actuator tick at k = 51.
  AgeRecord& miss = records[static_cast<size_t>(51 + s.warmup_steps)];
  miss.age = -1;
  miss.source_k = 0;
  miss.held = true;
  miss.deadline_miss = true;
  writeAges(dir, Variant::kCompensated, records);
  try {
    replayVariant(s, dir, Variant::kCompensated);
    FAIL() << "a run with a deadline miss was replayed";
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("ages.csv"), std::string::npos) << text;
    EXPECT_NE(text.find("k = 51"), std::string::npos) << text;
    EXPECT_NE(text.find("deadline miss"), std::string::npos) << text;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ncs
