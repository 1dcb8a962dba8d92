// Each proxy model, end to end: chi-square on the realized Markov transitions and on the i.i.d.
// table from the ground-truth log; loss rates; and the receivers' counters (actuator, controller)
// equal exactly what the proxies' release order implies: every packet accounted for.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "ncs_compensation/chi_square.h"
#include "ncs_compensation/network_emulator.h"
#include "ncs_compensation/ros/param_yaml.h"
#include "ncs_compensation/scenario.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

std::string g_dir;

struct Event {
  std::string stream, decision;
  uint64_t session = 0, sequence = 0;
  int64_t source_k = 0;
  int state = -1;
  double t_out = 0.0;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

std::vector<Event> readEvents() {
  std::ifstream in(g_dir + "/compensated/proxy_events.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Event> events;
  while (std::getline(in, line)) {
    const auto c = split(line);
    Event e;
    e.stream = c.at(0);
    e.session = std::stoull(c.at(1));
    e.sequence = std::stoull(c.at(2));
    e.source_k = std::stoll(c.at(3));
    e.state = std::stoi(c.at(5));
    e.decision = c.at(6);
    e.t_out = std::stod(c.at(8));
    events.push_back(e);
  }
  return events;
}

std::map<std::string, uint64_t> readCounters() {
  std::ifstream in(g_dir + "/compensated/counters.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, uint64_t> out;
  while (std::getline(in, line)) {
    const auto c = split(line);
    out[c.at(0) + "." + c.at(1)] = std::stoull(c.at(2));
  }
  return out;
}

bool isLost(const Event& e) { return e.decision.rfind("lost", 0) == 0; }

/// One event per arrival (originals and losses), in the sender's order.
std::vector<Event> arrivals(const std::vector<Event>& events, const std::string& stream) {
  std::vector<Event> out;
  for (const auto& e : events)
    if (e.stream == stream && e.decision != "duplicate") out.push_back(e);
  std::sort(out.begin(), out.end(), [](const Event& a, const Event& b) { return a.sequence < b.sequence; });
  return out;
}

/// Released copies in release order (the order the receiver gets them on one TCP connection).
std::vector<Event> releases(const std::vector<Event>& events, const std::string& stream) {
  std::vector<Event> out;
  for (const auto& e : events)
    if (e.stream == stream && !isLost(e)) out.push_back(e);
  return out;  // the logger stored them in publication order, which is release order
}

class ProxyModels : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh;
    scenario_ = parseScenario(paramsAsYaml(nh, "scenario", true));
    control_ = proxyOptions(nh, "/compensated/proxy_control");
    measurement_ = proxyOptions(nh, "/compensated/proxy_measurement");
    events_ = readEvents();
    counters_ = readCounters();
  }
  EmulatorOptions proxyOptions(ros::NodeHandle& nh, const std::string& ns) {
    YamlReader r = paramsAsYaml(nh, ns, true);
    YAML::Node node = YAML::Clone(r.node());
    node.remove("transport");  // the loop channel's keys (loop_channel.h), not the emulator's
    node.remove("dds");
    node["sampling_period_s"] = std::to_string(scenario_.sampling_period_s);
    return parseEmulatorOptions(YamlReader(node, r.location()));
  }
  Scenario scenario_;
  EmulatorOptions control_, measurement_;
  std::vector<Event> events_;
  std::map<std::string, uint64_t> counters_;
};

// Significance 0.001 per test: a correct proxy fails one run in a thousand; the seeds are fixed.
constexpr double kAlpha = 1e-3;

TEST_F(ProxyModels, MarkovDelayTransitionsMatchTheMatrix) {
  const auto a = arrivals(events_, "control");
  ASSERT_GT(a.size(), 500u);
  std::vector<int> path;
  for (const auto& e : a) path.push_back(e.state);
  const ChiSquareResult r = chiSquareTransitions(transitionCounts(path, 3), control_.delay.chain.transitionMatrix());
  EXPECT_EQ(r.impossible, 0u);
  EXPECT_GT(r.p_value, kAlpha) << "chi2 = " << r.statistic << " dof " << r.dof;
}

TEST_F(ProxyModels, IidDelayTableFrequenciesMatch) {
  const auto a = arrivals(events_, "measurement");
  Eigen::VectorXd observed = Eigen::VectorXd::Zero(3);
  for (const auto& e : a) observed(e.state) += 1;
  const ChiSquareResult r = chiSquareGoodnessOfFit(observed, measurement_.delay.probabilities);
  EXPECT_GT(r.p_value, kAlpha) << "chi2 = " << r.statistic;
}

TEST_F(ProxyModels, LossRatesMatchTheModels) {
  const auto control = arrivals(events_, "control");
  double lost = 0;
  for (const auto& e : control) lost += isLost(e);
  const double n = static_cast<double>(control.size()), p = control_.loss.probability;
  EXPECT_NEAR(lost / n, p, 4 * std::sqrt(p * (1 - p) / n));
  // Gilbert-Elliott: stationary loss = pi_bad * loss_in_bad (loss_in_good = 0 here).
  const auto& ge = measurement_.loss;
  const double pi_bad = ge.p_good_to_bad / (ge.p_good_to_bad + ge.p_bad_to_good);
  const auto m = arrivals(events_, "measurement");
  double m_lost = 0;
  for (const auto& e : m) m_lost += isLost(e);
  // Bursty losses are correlated: allow 6 binomial sigmas.
  const double q = pi_bad * ge.loss_in_bad, nm = static_cast<double>(m.size());
  EXPECT_NEAR(m_lost / nm, q, 6 * std::sqrt(q * (1 - q) / nm));
}

TEST_F(ProxyModels, ProxyCountersConserveEveryPacket) {
  for (const char* proxy : {"proxy_control", "proxy_measurement"}) {
    const std::string p = std::string(proxy) + ".";
    const uint64_t lost = counters_[p + "lost_bernoulli"] + counters_[p + "lost_burst"] +
                          counters_[p + "lost_trace"] + counters_[p + "lost_trace_end"] + counters_[p + "rejected"];
    EXPECT_EQ(counters_[p + "arrived"] + counters_[p + "duplicated"],
              counters_[p + "released"] + lost + counters_[p + "in_flight"]) << proxy;
    EXPECT_EQ(counters_[p + "in_flight"], 0u) << proxy << ": the run is over";
  }
  EXPECT_GT(counters_["proxy_control.duplicated"], 20u);
  EXPECT_GT(counters_["proxy_control.reordered"], 20u);
}

TEST_F(ProxyModels, ActuatorCountersFollowFromTheReleaseOrder) {
  // The buffer keeps the newest source index: replaying the release order predicts exactly how
  // many packets it accepted and why it refused the others (older: overtaken; duplicate: copies).
  uint64_t accepted = 0, older = 0, duplicate = 0;
  bool have = false;
  int64_t newest = 0;
  for (const auto& e : releases(events_, "control")) {
    if (have && e.source_k < newest) {
      ++older;
    } else if (have && e.source_k == newest) {
      ++duplicate;
    } else {
      ++accepted;
      newest = e.source_k;
      have = true;
    }
  }
  EXPECT_EQ(counters_["actuator.accepted"], accepted);
  EXPECT_EQ(counters_["actuator.dropped_older"], older);
  EXPECT_EQ(counters_["actuator.dropped_duplicate"], duplicate);
  EXPECT_EQ(counters_["actuator.dropped_malformed"], 0u);
  EXPECT_GT(older, 0u) << "reordering must show up as overtaken packets";
  EXPECT_GT(duplicate, 0u) << "duplication must show up as duplicate drops";
}

TEST_F(ProxyModels, ControllerCountersFollowFromTheMeasurementReleases) {
  uint64_t fresh = 0, stale = 0;
  bool have = false;
  int64_t newest = 0;
  for (const auto& e : releases(events_, "measurement")) {
    if (have && e.source_k <= newest) {
      ++stale;
    } else {
      ++fresh;
      newest = e.source_k;
      have = true;
    }
  }
  EXPECT_EQ(counters_["controller.measurement_accepted"] + counters_["controller.measurement_new_session"], fresh);
  EXPECT_EQ(counters_["controller.measurement_older"] + counters_["controller.measurement_duplicate"], stale);
  EXPECT_EQ(counters_["controller.packets_published"], fresh);
  EXPECT_EQ(counters_["proxy_control.arrived"], fresh);
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_proxy_models");
  ros::NodeHandle pnh("~");
  pnh.param<std::string>("results_dir", ncs::g_dir, "/tmp/ncs_rostest_proxy_models");
  if (!ncs_test::waitForRunLogger(120.0)) {
    ADD_FAILURE() << "the run logger did not finish within 120 s";
  }
  return RUN_ALL_TESTS();
}
