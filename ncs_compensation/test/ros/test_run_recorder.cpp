// RunRecorder's loops by name: the specs' parsing and refusals, and the layout it writes
// (the paper's three loops keep <variant>/...; a named loop goes under its namespace).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/bag/run_recorder.h"

namespace ncs {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(LoopSpec, DefaultLoopsAreThePapersThreeAtTheRoot) {
  const std::vector<LoopSpec> loops = defaultLoops();
  ASSERT_EQ(loops.size(), 3u);
  EXPECT_EQ(loops[0].name, "delay_free");
  EXPECT_EQ(loops[0].ns, "/delay_free");
  EXPECT_EQ(loops[2].role, Variant::kCompensated);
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
    ncs_compensation::Measurement m;
    m.plant_session = 7;
    m.k = k;
    m.x.assign(n, 0.0);
    m.u_prev.assign(q, 0.0);
    recorder.addMeasurement(0, m);
    ncs_compensation::AppliedControl a;
    a.plant_session = 7;
    a.k = k;
    a.u.assign(q, 0.0);
    a.source_k = k - 1;
    a.age = 1;
    if (k < scenario.steps) recorder.addApplied(0, a);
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

}  // namespace
}  // namespace ncs
