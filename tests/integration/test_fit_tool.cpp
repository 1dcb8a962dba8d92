// fit_delay_chain as a user runs it: CSV and bag inputs written here (seeded, rosbag C++ API),
// fit.yaml read back by the chain reader, and every class of bad input refused before the fit
// with its message and its own exit code.
#include <gtest/gtest.h>

#include <ncs_compensation/AppliedControl.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <sys/wait.h>
#include <unistd.h>
#include "tool_runner.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/model/markov_chain.h"

// A message with the AppliedControl name but another definition (an older build's): its md5
// differs.
struct OldAppliedControl {
  int64_t k = 0;
  int64_t age = 0;
};
namespace ros {
namespace message_traits {
template <>
struct MD5Sum<OldAppliedControl> {
  static const char* value() { return "0123456789abcdef0123456789abcdef"; }
  static const char* value(const OldAppliedControl&) { return value(); }
};
template <>
struct DataType<OldAppliedControl> {
  static const char* value() { return "ncs_compensation/AppliedControl"; }
  static const char* value(const OldAppliedControl&) { return value(); }
};
template <>
struct Definition<OldAppliedControl> {
  static const char* value() { return "int64 k\nint64 age\n"; }
  static const char* value(const OldAppliedControl&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<OldAppliedControl> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.k);
    stream.next(m.age);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};
}  // namespace serialization
}  // namespace ros

namespace {

using ncs_test::Outcome;
using ncs_test::slurp;

const std::string kApplied = "/ncs/compensated/actuator/applied";

Outcome runTool(const std::string& args) {
  return ncs_test::runBinary("fit_delay_chain", args);
}

std::string dir() {
  static const std::string d = [] {
    const std::string path = ::testing::TempDir() + "/ncs_fit_tool_" + std::to_string(getpid());
    std::filesystem::create_directories(path);
    return path;
  }();
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::vector<int> paperAges(int64_t n, uint64_t seed) {
  Eigen::MatrixXd P(3, 3);
  P << 0.4, 0.6, 0.0, 0.2, 0.3, 0.5, 0.2, 0.3, 0.5;
  ncs::Rng rng(seed);
  return ncs::MarkovChain({1, 2, 3}, P, "paper").samplePath(n, rng);
}

// k,age lines; every 7th sample missing when with_gaps.
std::string csvOf(const std::vector<int>& ages, bool with_gaps) {
  std::string text = "k,age,held\n";
  for (size_t k = 0; k < ages.size(); ++k) {
    if (with_gaps && k % 7 == 3) continue;
    text += std::to_string(k) + "," + std::to_string(ages[k]) + ",0\n";
  }
  return text;
}

ncs_compensation::AppliedControl applied(int64_t k, int64_t age, uint64_t session = 1) {
  ncs_compensation::AppliedControl m;
  m.header.stamp = ros::Time(1000.0 + 0.5 * static_cast<double>(k + 10));
  m.plant_session = session;
  m.k = k;
  m.age = age;
  m.source_k = k - age;
  m.u = {0.0};
  return m;
}

ros::Time at(int64_t k) {
  return ros::Time(1000.0 + 0.5 * static_cast<double>(k + 10));
}

// A bag of the compensated loop: 3 start-up messages without packet, then ages; a second plant
// session after `split`; a distractor AppliedControl topic and a String topic.
std::string paperBag(const std::string& name, const std::vector<int>& ages, int64_t split = -1) {
  const std::string path = dir() + "/" + name;
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int64_t k = -3; k < 0; ++k) bag.write(kApplied, at(k), applied(k, -1));
  for (size_t i = 0; i < ages.size(); ++i) {
    const auto k = static_cast<int64_t>(i);
    const bool second = split >= 0 && k >= split;
    bag.write(kApplied, at(k), applied(second ? k - split : k, ages[i], second ? 2 : 1));
    if (i % 10 == 0) bag.write("/ncs/uncompensated/actuator/applied", at(k), applied(k, 1));
    if (i % 50 == 0) {
      std_msgs::String s;
      s.data = "note";
      bag.write("/notes", at(k), s);
    }
  }
  bag.close();
  return path;
}

// The bags and CSVs written here are removed when the suite ends.
class RemoveTestFiles : public ::testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(dir()); }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveTestFiles);

TEST(FitTool, FitsATrajectoryCsvWithGapsAndWritesAReadableFitYaml) {
  const std::string csv = write("gaps.csv", csvOf(paperAges(20000, 3), true));
  const std::string out = dir() + "/gaps_fit.yaml";
  const Outcome r = runTool("--input " + csv + " --structure age --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("from \\ to"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("CONVERGENCE"), std::string::npos);
  const ncs::YamlReader yaml = ncs::YamlReader::fromFile(out);
  const auto states = yaml.getIntList("states");
  const ncs::MarkovChain chain(std::vector<int>(states.begin(), states.end()),
                               yaml.getMatrix("transition_matrix"), out);
  EXPECT_EQ(chain.states(), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(chain.transitionMatrix()(0, 2), 0.0);
  EXPECT_NEAR(chain.transitionMatrix()(1, 2), 0.5, 0.03);  // 20000 samples: se about 0.007
  EXPECT_GT(yaml.getInt("n_gaps"), 2500);
  EXPECT_EQ(yaml.getInt("n_samples") + yaml.getInt("n_missing_samples"), 20000);
  for (const char* key :
       {"counts", "ci_lower", "ci_upper", "stationary", "unobserved_rows", "solver"}) {
    EXPECT_TRUE(yaml.has(key) || yaml.node()[key].IsSequence()) << key;
  }
  EXPECT_EQ(yaml.child("solver").getString("termination"), "CONVERGENCE");
}

TEST(FitTool, ReadsTheSimulatorsTrajectoryAsItIs) {
  const std::string out = dir() + "/sim";
  const std::string sim = std::string(NCS_BIN_DIR) + "/simulate_scenario --scenario " +
                          NCS_CONFIG_DIR + "/paper_scenario.yaml --out " + out +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(sim.c_str()), 0);
  const Outcome r =
      runTool("--input " + out + "/compensated/trajectory.csv --output " + out + "/fit.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ncs::YamlReader::fromFile(out + "/fit.yaml").getInt("n_samples"), 200);
}

TEST(FitTool, ReadsTheAppliedTopicOfABag) {
  const auto ages = paperAges(3000, 5);
  const std::string bag = paperBag("loop.bag", ages, 1500);
  const std::string out = dir() + "/bag_fit.yaml";
  const Outcome r = runTool("--input " + bag + " --output " + out + " --progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("topic " + kApplied), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reading ["), std::string::npos) << "progress bar on stderr";
  const ncs::YamlReader yaml = ncs::YamlReader::fromFile(out);
  EXPECT_EQ(yaml.getInt("n_no_packet"), 3);
  EXPECT_EQ(yaml.getInt("n_segments"), 2);
  EXPECT_EQ(yaml.getInt("n_samples"), 3000);
  EXPECT_EQ(yaml.getInt("n_transitions"), 2998);  // none across the session change
  // The same ages as CSV (two segments cannot be written there: compare the closed form instead).
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(3, 3);
  for (size_t i = 1; i < ages.size(); ++i) {
    if (i != 1500) counts(ages[i - 1] - 1, ages[i] - 1) += 1;
  }
  const Eigen::MatrixXd P = yaml.getMatrix("transition_matrix");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(P(i, j), counts(i, j) / counts.row(i).sum(), 1e-9);
  }
  // --topic picks another AppliedControl topic.
  const Outcome other =
      runTool("--input " + bag + " --topic /ncs/uncompensated/actuator/applied --output " + out);
  EXPECT_EQ(other.exit_code, 0) << other.output;
}

TEST(FitTool, KRangeFitsOnlyTheLoggedRowsAndCountsTheRest) {
  const auto ages = paperAges(400, 9);
  const std::string csv = write("range.csv", csvOf(ages, false));
  const std::string out = dir() + "/range.yaml";
  // Rows 100..299 only: the closed form of exactly those 200 samples, 199 transitions.
  const Outcome r = runTool("--input " + csv + " --k-range 100:299 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("200 outside --k-range 100:299"), std::string::npos) << r.output;
  const ncs::YamlReader yaml = ncs::YamlReader::fromFile(out);
  EXPECT_EQ(yaml.getInt("n_samples"), 200);
  EXPECT_EQ(yaml.getInt("n_outside_k_range"), 200);
  EXPECT_EQ(yaml.getInt("n_transitions"), 199);
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(3, 3);
  for (size_t k = 101; k < 300; ++k) counts(ages[k - 1] - 1, ages[k] - 1) += 1;
  const Eigen::MatrixXd P = yaml.getMatrix("transition_matrix");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(P(i, j), counts(i, j) / counts.row(i).sum(), 1e-9);
  }
  // A bag: the start-up messages (k < 0) fall outside 0:MAX and are counted there, not as
  // no_packet.
  const std::string bag = paperBag("range.bag", ages);
  ASSERT_EQ(runTool("--input " + bag + " --k-range 0:399 --output " + out).exit_code, 0);
  const ncs::YamlReader from_bag = ncs::YamlReader::fromFile(out);
  EXPECT_EQ(from_bag.getInt("n_samples"), 400);
  EXPECT_EQ(from_bag.getInt("n_no_packet"), 3);  // age -1 is recognized before the range
  for (const char* bad : {"5", "9:1", "a:3", "1:"}) {
    EXPECT_EQ(runTool("--input " + csv + " --k-range " + bad + " --output " + out).exit_code, 2)
        << bad;
  }
}

// --- every class of bad input: message and exit code -------------------------------------------

void expectRefused(const std::string& args, int code, const std::vector<std::string>& phrases) {
  const Outcome r = runTool(args + " --output " + dir() + "/never.yaml");
  EXPECT_EQ(r.exit_code, code) << args << "\n" << r.output;
  for (const auto& p : phrases)
    EXPECT_NE(r.output.find(p), std::string::npos) << "'" << p << "' in\n" << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir() + "/never.yaml")) << args;
}

TEST(FitTool, MissingFile) {
  expectRefused("--input /nonexistent/ages.csv", 4, {"/nonexistent/ages.csv", "does not exist"});
}

TEST(FitTool, NotABag) {
  const std::string path = write("text.bag", "k,age\n0,1\n");
  expectRefused("--input " + path, 10, {path, "not a ROS bag", "#ROSBAG V2.0"});
}

TEST(FitTool, UnindexedBagSuggestsReindex) {
  // What a recorder leaves while it runs, or when killed: the header's index_pos is still 0.
  const std::string full = paperBag("active_src.bag", paperAges(500, 6));
  std::string bytes = slurp(full);
  const size_t at_field = bytes.find("index_pos=");
  ASSERT_NE(at_field, std::string::npos);
  bytes.replace(at_field + 10, 8, std::string(8, '\0'));
  const std::string path = write("loop.bag.active", bytes);
  expectRefused("--input " + path, 11, {"no index", "rosbag reindex " + path});
}

TEST(FitTool, TruncatedBagSaysHowManyMessagesWereRead) {
  const std::string full = paperBag("cut_src.bag", paperAges(2000, 7));
  const std::string bytes = slurp(full);
  const std::string path = write("cut.bag", bytes.substr(0, bytes.size() * 6 / 10));
  const Outcome r = runTool("--input " + path);
  EXPECT_EQ(r.exit_code, 12) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  const size_t at_count = r.output.find(" complete message(s)");
  ASSERT_NE(at_count, std::string::npos) << r.output;
  const size_t start = r.output.rfind(' ', at_count - 1) + 1;
  const int read = std::stoi(r.output.substr(start, at_count - start));
  EXPECT_GT(read, 500) << r.output;  // about 60 % of the 2000 + extra messages survive the cut
  EXPECT_LT(read, 2300) << r.output;
  EXPECT_NE(r.output.find(kApplied + ": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rosbag reindex"), std::string::npos);
}

TEST(FitTool, WrongMessageTypeOrMd5) {
  const std::string bag = paperBag("typed.bag", paperAges(200, 8));
  expectRefused("--input " + bag + " --topic /notes", 13,
                {"/notes", "std_msgs/String", "ncs_compensation/AppliedControl"});
  const std::string old_path = dir() + "/old.bag";
  {
    rosbag::Bag old(old_path, rosbag::bagmode::Write);
    for (int64_t k = 0; k < 10; ++k) old.write(kApplied, at(k), OldAppliedControl{k, 1});
  }
  expectRefused("--input " + old_path, 13,
                {"md5 0123456789abcdef0123456789abcdef", "another definition"});
}

TEST(FitTool, NoMatchingTopicOrSeveralCandidates) {
  const std::string bag = paperBag("topics.bag", paperAges(200, 9));
  expectRefused("--input " + bag + " --topic /nope", 14, {"/nope", "no such topic", kApplied});
  const std::string many = dir() + "/many.bag";
  {
    rosbag::Bag b(many, rosbag::bagmode::Write);
    b.write("/a/applied", at(0), applied(0, 1));
    b.write("/b/applied", at(0), applied(0, 1));
  }
  expectRefused("--input " + many, 14, {"/a/applied", "/b/applied", "--topic"});
  const std::string none = dir() + "/none.bag";
  {
    rosbag::Bag b(none, rosbag::bagmode::Write);
    std_msgs::String s;
    b.write("/notes", at(0), s);
  }
  expectRefused("--input " + none, 14,
                {"no topic of type ncs_compensation/AppliedControl", "/notes"});
  const std::string csv = write("nocol.csv", "k,delay\n0,1\n1,2\n");
  expectRefused("--input " + csv, 14, {"'age'", "no such column", "k, delay", "--column"});
}

TEST(FitTool, EmptyInput) {
  expectRefused("--input " + write("empty.csv", ""), 15, {"empty file"});
  expectRefused("--input " + write("header.csv", "k,age\n"), 15, {"at least two age samples"});
  expectRefused("--input " + write("single.csv", "k,age\n0,2\n"), 15, {"at least one transition"});
  const std::string bag = dir() + "/startup.bag";
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    for (int64_t k = 0; k < 5; ++k) b.write(kApplied, at(k), applied(k, -1));
  }
  expectRefused("--input " + bag, 15, {"all 5 messages had age -1"});
}

// A ROS run's ages.csv as the run logger writes it (docs/results_contract.md): the warm-up's
// first instants have no packet yet, age -1 with held = 1. They are gaps, counted, not refused.
TEST(FitTool, ReadsARunsAgesCsvAsWrittenWithItsInstantsWithoutAPacket) {
  std::string text = "k,age,source_k,held,deadline_miss,clipped,safe_state\n";
  for (int64_t k = -10; k < -7; ++k) text += std::to_string(k) + ",-1,-1,1,0,0,0\n";
  const std::vector<int> ages = paperAges(3000, 5);
  for (size_t i = 0; i < ages.size(); ++i) {
    const int64_t k = static_cast<int64_t>(i) - 7;
    text += std::to_string(k) + "," + std::to_string(ages[i]) + "," + std::to_string(k - ages[i]) +
            ",0,0,0,0\n";
  }
  const std::string csv = write("run_ages.csv", text);
  const std::string out = dir() + "/run_ages_fit.yaml";
  const Outcome r = runTool("--input " + csv + " --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 no packet (skipped)"), std::string::npos) << r.output;
  const ncs::YamlReader yaml = ncs::YamlReader::fromFile(out);
  EXPECT_EQ(yaml.getInt("n_no_packet"), 3);
  EXPECT_EQ(yaml.getInt("n_samples"), 3000);
  // The same -1 with held = 0 is a bad age, as in a bare CSV: refused with its line.
  const std::string bad = write("run_ages_bad.csv", "k,age,source_k,held\n0,1,-1,0\n1,-1,-1,0\n");
  expectRefused("--input " + bad, 16, {bad + ":3", "-1", ">= 0"});
}

TEST(FitTool, NegativeAges) {
  const std::string csv = write("negative.csv", "k,age\n0,1\n1,-1\n");
  expectRefused("--input " + csv, 16, {csv + ":3", "-1", ">= 0"});
  const std::string bag = dir() + "/negative.bag";
  {
    rosbag::Bag b(bag, rosbag::bagmode::Write);
    b.write(kApplied, at(0), applied(0, 1));
    b.write(kApplied, at(1), applied(1, -3));
  }
  expectRefused("--input " + bag, 16, {"message #2", "age -3", "only -1 (no packet yet)"});
}

TEST(FitTool, NonIntegerOrNanValues) {
  const std::string frac = write("frac.csv", "k,age\n0,1\n1,1.5\n2,1\n");
  expectRefused("--input " + frac, 17, {frac + ":3", "age = '1.5'", "whole number"});
  const std::string nan = write("nan.csv", "k,age\n0,1\n1,2\n2,nan\n");
  expectRefused("--input " + nan, 17, {nan + ":4", "'nan'"});
  const std::string k = write("kfrac.csv", "k,age\n0,1\n0.5,2\n");
  expectRefused("--input " + k, 17, {k + ":3", "k = '0.5'"});
}

TEST(FitTool, MalformedCsvLines) {
  const std::string fields = write("fields.csv", "k,age,held\n0,1,0\n1,2\n2,1,0\n");
  expectRefused("--input " + fields, 18, {fields + ":3", "2 fields", "header's 3 fields"});
  const std::string blank = write("blank.csv", "k,age\n0,1\n\n2,1\n");
  expectRefused("--input " + blank, 18, {blank + ":3", "empty line"});
  const std::string back = write("back.csv", "k,age\n0,1\n5,1\n4,2\n");
  expectRefused("--input " + back, 18, {back + ":4", "k must increase", "previous k = 5"});
  // Allowed: CRLF line ends, no newline at the end, blank lines at the end.
  EXPECT_EQ(runTool("--input " + write("crlf.csv", "k,age\r\n0,1\r\n1,2\r\n2,1\r\n3,2") +
                    " --output " + dir() + "/crlf.yaml")
                .exit_code,
            0);
  EXPECT_EQ(runTool("--input " + write("tail.csv", "k,age\n0,1\n1,2\n2,1\n\n\n") + " --output " +
                    dir() + "/tail.yaml")
                .exit_code,
            0);
}

TEST(FitTool, StatesThatExcludeObservedAges) {
  const std::string csv = write("states.csv", csvOf(paperAges(300, 10), false));
  expectRefused("--input " + csv + " --states 2-3", 19,
                {"--states 2,3", "age 1 (", "first at " + csv + ":"});
  // Ages above the top state are censored, not refused.
  const Outcome r = runTool("--input " + csv + " --states 1-2 --output " + dir() + "/cens.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_GT(ncs::YamlReader::fromFile(dir() + "/cens.yaml").getInt("n_censored"), 50);
}

TEST(FitTool, TransitionsTheStructureForbids) {
  const std::string csv = write("jump.csv", "k,age\n0,1\n1,2\n2,1\n3,3\n");
  expectRefused("--input " + csv + " --structure age", 20,
                {csv + ":5", "age 1 -> 3 over 1 sample", "--structure free"});
  EXPECT_EQ(runTool("--input " + csv + " --output " + dir() + "/jump.yaml").exit_code, 0);
}

TEST(FitTool, SolverOutcomesOtherThanConvergenceAreErrors) {
  // Four samples whose maximum is P = [[0, 1], [0, 1]], where (P^9)(1, 2) = 1 - P(1, 1)^9 is flat
  // to the 9th order: Ceres ends with NO_CONVERGENCE, which it calls "usable"; the tool does not.
  const std::string csv = write("flat.csv", "k,age\n5,1\n14,2\n15,2\n17,3\n");
  expectRefused("--input " + csv + " --states 1-2", 21, {"NO_CONVERGENCE", "--prior"});
  EXPECT_EQ(runTool("--input " + csv + " --states 1-2 --prior 1 --output " + dir() + "/flat.yaml")
                .exit_code,
            0);
}

TEST(FitTool, UsageErrorsAndHelp) {
  const std::string csv = write("usage.csv", csvOf(paperAges(100, 11), false));
  expectRefused("--input " + csv + " --states 3-1", 2, {"--states", "increasing"});
  expectRefused("--input " + csv + " --confidence 1.5", 2, {"--confidence", "(0, 1)"});
  expectRefused("--input " + csv + " --prior -1", 2, {"--prior", ">= 0"});
  expectRefused("--input " + csv + " --structure tree", 2, {"'tree'", "free", "age"});
  expectRefused("--input " + csv + " --topic /x", 2, {"--topic applies to bags"});
  expectRefused("--bogus 1", 2, {"unknown option --bogus"});
  expectRefused("", 2, {"--input is required"});
  const Outcome help = runTool("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("12 truncated bag"), std::string::npos) << help.output;
}

}  // namespace
