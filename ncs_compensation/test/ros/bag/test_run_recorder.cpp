// RunRecorder's loops by name: the specs' parsing and refusals, and the layout it writes
// (the paper's three loops keep <variant>/...; a named loop goes under its namespace).
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/evaluation/replay.h"
#include "ncs_compensation/ros/bag/run_recorder.h"

namespace ncs {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A sample of plant session 7 at rest: n zero states, q zero previous inputs.
ncs_compensation::Measurement restMeasurement(int64_t k, int n, int q) {
  ncs_compensation::Measurement m;
  m.plant_session = 7;
  m.k = k;
  m.x.assign(n, 0.0);
  m.u_prev.assign(q, 0.0);
  return m;
}

// The actuator's value @p u for instant k of session 7, from the packet of age @p age.
ncs_compensation::AppliedControl appliedAt(int64_t k, std::vector<double> u, int64_t age) {
  ncs_compensation::AppliedControl a;
  a.plant_session = 7;
  a.k = k;
  a.u = std::move(u);
  a.age = age;
  a.source_k = k - age;
  return a;
}

TEST(LoopSpec, DefaultLoopsAreThePapersThreeAndTheConsistentOneAtTheRoot) {
  const std::vector<LoopSpec> loops = defaultLoops();
  ASSERT_EQ(loops.size(), 4u);
  EXPECT_EQ(loops[0].name, "delay_free");
  EXPECT_EQ(loops[0].ns, "/delay_free");
  EXPECT_EQ(loops[2].role, Variant::kCompensated);
  EXPECT_EQ(loops[3].ns, "/consistent");
  EXPECT_EQ(loops[3].role, Variant::kConsistent);
}

TEST(LoopSpec, ParsesNamespacesOfAnyDepth) {
  const LoopSpec a = parseLoopSpec("lab/robot1:compensated", "--loop");
  EXPECT_EQ(a.name, "lab/robot1");
  EXPECT_EQ(a.ns, "lab/robot1");
  EXPECT_EQ(a.role, Variant::kCompensated);
  const LoopSpec b = makeLoopSpec("/lab/robot2/uncompensated/", "uncompensated", "loops[1]");
  EXPECT_EQ(b.name, "lab/robot2/uncompensated");
  EXPECT_EQ(b.ns, "/lab/robot2/uncompensated");
}

TEST(LoopSpec, RefusesBadNamespacesRolesAndDuplicates) {
  EXPECT_THROW(parseLoopSpec("lab/robot1", "--loop"), ConfigError);           // no role
  EXPECT_THROW(parseLoopSpec("lab/robot1:lab", "--loop"), ConfigError);       // unknown role
  EXPECT_THROW(parseLoopSpec(":compensated", "--loop"), ConfigError);         // empty
  EXPECT_THROW(parseLoopSpec("lab//r1:compensated", "--loop"), ConfigError);  // empty part
  EXPECT_THROW(parseLoopSpec("1lab:compensated", "--loop"), ConfigError);     // digit first
  EXPECT_THROW(parseLoopSpec("la b:compensated", "--loop"), ConfigError);     // space
  EXPECT_THROW(checkLoops({}, "loops"), ConfigError);
  EXPECT_THROW(
      checkLoops({parseLoopSpec("a:compensated", "x"), parseLoopSpec("/a:delay_free", "y")},
                 "loops"),
      ConfigError);
  try {
    parseLoopSpec("lab/robot1:lab", "--loop");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--loop"), std::string::npos) << e.what();
  }
}

TEST(RunRecorder, WritesANamedLoopUnderItsNamespaceWithItsRole) {
  Scenario scenario = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  RunRecorder recorder(scenario, {parseLoopSpec("lab/robot1:uncompensated", "--loop")});
  // A run at rest: every instant k = -W..N measured and applied, with zeros.
  const int n = scenario.plant.stateSize(), q = scenario.plant.inputSize();
  for (int64_t k = -scenario.warmup_steps; k <= scenario.steps; ++k) {
    recorder.addMeasurement(0, restMeasurement(k, n, q));
    if (k < scenario.steps) recorder.addApplied(0, appliedAt(k, std::vector<double>(q, 0.0), 1));
  }
  ASSERT_TRUE(recorder.complete());
  const std::string dir = ::testing::TempDir() + "ncs_named_loop";
  EXPECT_EQ(recorder.writeResults(dir, "test"), 0u);
  EXPECT_EQ(readFile(dir + "/loops.csv"), "loop,role\nlab/robot1,uncompensated\n");
  EXPECT_EQ(readFile(dir + "/summary.csv").find("\nlab/robot1,") != std::string::npos, true);
  for (const char* file :
       {"trajectory.csv", "ages.csv", "counters.csv", "proxy_events.csv", "receipts.csv"}) {
    EXPECT_TRUE(std::ifstream(dir + "/lab/robot1/" + file).good()) << file;
  }
}

// The plant held u(k-1) over [t_k, t_k+1) in two ways, and ages.csv marks both as a deadline
// miss of k (the replay stops there): the actuator's late tick (its flag on the applied value),
// and a value that reached the plant after t_k+1 (the plant's flag in sample k + 1).
TEST(RunRecorder, AgesMarkTheActuatorsLateTickAndThePlantsHeldStepAsDeadlineMisses) {
  Scenario scenario = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  RunRecorder recorder(scenario, {parseLoopSpec("compensated:compensated", "--loop")});
  const int n = scenario.plant.stateSize(), q = scenario.plant.inputSize();
  for (int64_t k = -scenario.warmup_steps; k <= scenario.steps; ++k) {
    ncs_compensation::Measurement m = restMeasurement(k, n, q);
    m.prev_deadline_miss = k == 11;  // the value for k = 10 came late
    recorder.addMeasurement(0, m);
    if (k >= scenario.steps) continue;
    ncs_compensation::AppliedControl a = appliedAt(k, std::vector<double>(q, 0.0), 1);
    a.deadline_miss = k == 20;  // the actuator's tick for k = 20 was late
    recorder.addApplied(0, a);
  }
  ASSERT_TRUE(recorder.complete());
  const std::string dir = ::testing::TempDir() + "ncs_recorder_misses";
  recorder.writeResults(dir, "test");
  std::vector<int64_t> missed;
  for (const AgeRecord& a : readAges(dir + "/compensated/ages.csv"))
    if (a.deadline_miss) missed.push_back(a.k);
  EXPECT_EQ(missed, (std::vector<int64_t>{10, 20}));
}

std::map<std::string, std::string> loggerCounters(const std::string& path) {
  std::map<std::string, std::string> out;
  std::istringstream in(readFile(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("run_logger,", 0) != 0) continue;
    const size_t comma = line.find(',', 11);
    out[line.substr(11, comma - 11)] = line.substr(comma + 1);
  }
  return out;
}

TEST(RunRecorder, RefusesMalformedAndDuplicateMessagesOfTheSessionAndCountsThem) {
  Scenario scenario = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  RunRecorder recorder(scenario, {parseLoopSpec("compensated:compensated", "--loop")});
  const int n = scenario.plant.stateSize(), q = scenario.plant.inputSize();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int64_t k = -scenario.warmup_steps; k <= scenario.steps; ++k) {
    const ncs_compensation::Measurement m = restMeasurement(k, n, q);
    if (k == 3) {  // a malformed one first: the real one that follows still takes the instant
      ncs_compensation::Measurement bad = m;
      bad.x[0] = nan;
      recorder.addMeasurement(0, bad);
    }
    recorder.addMeasurement(0, m);
    if (k == 4) recorder.addMeasurement(0, m);  // the same instant again
    if (k >= scenario.steps) continue;
    if (k == 5) {  // the hostile values arrive before the actuator's own value for k
      std::vector<double> bad(q, 0.0);
      bad[0] = nan;
      recorder.addApplied(0, appliedAt(k, bad, 0));
      recorder.addApplied(0, appliedAt(k, std::vector<double>(q + 1, 0.0), 0));
    }
    recorder.addApplied(0, appliedAt(k, std::vector<double>(q, 0.0), 1));
    if (k == 6) {  // ... and after it: the first valid value stays
      recorder.addApplied(0, appliedAt(k, {nan}, 0));
      recorder.addApplied(0, appliedAt(k, std::vector<double>(q, 0.0), 0));
    }
  }
  ASSERT_TRUE(recorder.complete());
  const std::string dir = ::testing::TempDir() + "ncs_refused_messages";
  EXPECT_EQ(recorder.writeResults(dir, "test"), 0u);
  const std::map<std::string, std::string> c = loggerCounters(dir + "/compensated/counters.csv");
  EXPECT_EQ(c.at("measurement_malformed"), "1");
  EXPECT_EQ(c.at("measurement_duplicate"), "1");
  EXPECT_EQ(c.at("applied_malformed"), "3");
  EXPECT_EQ(c.at("applied_duplicate"), "1");
  EXPECT_EQ(c.at("other_session_messages"), "0");
  const std::vector<AgeRecord> ages = readAges(dir + "/compensated/ages.csv");
  ASSERT_EQ(ages.size(), static_cast<size_t>(scenario.warmup_steps + scenario.steps));
  for (const AgeRecord& a : ages) {
    EXPECT_EQ(a.age, 1) << "k = " << a.k << ": the actuator's own record, not a hostile one";
    EXPECT_EQ(a.source_k, a.k - 1) << "k = " << a.k;
  }
}

}  // namespace
}  // namespace ncs
