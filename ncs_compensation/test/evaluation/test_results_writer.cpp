#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ResultsWriter, WritesTheContractAndReadsItBackExactly) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const auto ages = s.sampleAges(3);
  std::vector<LoopResult> results;
  std::vector<RunMetrics> metrics;
  for (Variant v : allVariants()) {
    results.push_back(
        simulateLoop(v, s.plantModel(), s.predictor(), s.setpoint, ages, s.loopOptions()));
    metrics.push_back(computeMetrics(results.back()));
  }
  const std::string dir = ::testing::TempDir() + "/ncs_evaluation_test";
  for (size_t i = 0; i < results.size(); ++i) writeTrajectory(dir, results[i], metrics[i]);
  writeSummary(dir, results, metrics, RunInfo{s.name, "paper_scenario.yaml", 3, 0.5, "test"});

  const std::string summary = slurp(dir + "/summary.csv");
  EXPECT_EQ(summary.substr(0, summary.find('\n')),
            "variant,iae,ise,overshoot_pct,settling_steps,max_age,held_steps,deadline_misses");
  EXPECT_NE(summary.find("\ndelay_free,"), std::string::npos);
  EXPECT_NE(summary.find("\nuncompensated,"), std::string::npos);
  EXPECT_NE(summary.find("\ncompensated,"), std::string::npos);
  EXPECT_NE(summary.find("\nconsistent,"), std::string::npos);
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 5);  // header + four variants
  EXPECT_NE(slurp(dir + "/summary.md").find("seed: 3"), std::string::npos);

  const std::string traj = dir + "/compensated/trajectory.csv";
  const std::string text = slurp(traj);
  EXPECT_EQ(text.substr(0, text.find('\n')), "k,setpoint,x1,x2,y1,u1,age,source_k,held");
  const LoopResult back = readTrajectory(traj, Variant::kCompensated, 2, 1, 1);
  ASSERT_EQ(back.rows.size(), results[2].rows.size());
  for (size_t i = 0; i < back.rows.size(); ++i) {
    EXPECT_EQ(back.rows[i].x, results[2].rows[i].x);  // shortest round-trip formatting is exact
    EXPECT_EQ(back.rows[i].u, results[2].rows[i].u);
    EXPECT_EQ(back.rows[i].age, results[2].rows[i].age);
    EXPECT_EQ(back.rows[i].source_k, results[2].rows[i].source_k);
  }
  // Rewriting the same run is byte-identical.
  writeTrajectory(dir, results[2], metrics[2]);
  EXPECT_EQ(slurp(traj), text);
}

}  // namespace
}  // namespace ncs

namespace ncs {
namespace {

// A run that logged no instant (bag_to_results on a bag without the loops' topics): a header,
// no rows, instead of an exception from an empty column list.
TEST(ResultsWriter, AnEmptyRunIsAHeaderOnly) {
  EXPECT_EQ(trajectoryHeader(0, 0, 0), "k,setpoint,age,source_k,held");
  const std::string dir = ::testing::TempDir() + "/ncs_evaluation_empty";
  LoopResult empty;
  ASSERT_NO_THROW(writeTrajectory(dir, empty, computeMetrics(empty)));
  std::ifstream in(dir + "/compensated/trajectory.csv");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "k,setpoint,age,source_k,held\n");
}

TEST(MatrixFormat, ShortestRoundTripWithIntegersAsIntegers) {
  EXPECT_EQ(formatDouble(20.0), "20");
  EXPECT_EQ(formatDouble(-0.0), "0");
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(1e20), "1e+20");
  EXPECT_EQ(formatDouble(1.0 / 3.0), "0.3333333333333333");
  for (double v : {1.0013, -3.38, 6.02214076e23, 1e-300, 123456.789}) {
    EXPECT_EQ(std::stod(formatDouble(v)), v) << formatDouble(v);
  }
  EXPECT_EQ(formatDouble(std::nan("")), "nan");
}

TEST(ResultsWriter, SeedSummaryComparesEveryVariantWithTheDelayFreeRunOfItsSeed) {
  // IAE 2 delay-free on both seeds; compensated 2.2 and 2.6 (ratios 1.1, 1.3); consistent 2.0 on
  // seed 1 only: median of an even count is the mean of the middle two, a variant without
  // runs is left out.
  auto run = [](uint64_t seed, Variant v, double iae) {
    SeedMetrics m;
    m.seed = seed;
    m.variant = v;
    m.metrics.iae = iae;
    return m;
  };
  const std::vector<SeedMetrics> runs = {
      run(1, Variant::kDelayFree, 2.0), run(1, Variant::kCompensated, 2.2),
      run(1, Variant::kConsistent, 2.0), run(2, Variant::kDelayFree, 2.0),
      run(2, Variant::kCompensated, 2.6)};
  const std::string dir = ::testing::TempDir() + "/ncs_seed_summary_test";
  writeSeedSummary(dir, runs, RunInfo{"t", "t.yaml", 1, 0.5, "test"});
  const std::string csv = slurp(dir + "/seeds_summary.csv");
  EXPECT_NE(csv.find("compensated,2,iae_over_delay_free,1.2000000000000002,"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("consistent,1,iae_over_delay_free,1,0,1,1,0\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("uncompensated"), std::string::npos) << csv;
  const std::string md = slurp(dir + "/seeds_summary.md");
  EXPECT_NE(md.find("| 1.2000 (1.3000) |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| consistent | 1 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace ncs
