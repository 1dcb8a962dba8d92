// Each proxy model, end to end: chi-square on the realized Markov transitions and on the i.i.d.
// table from the ground-truth log; loss rates; the receivers' counters (actuator, controller)
// equal exactly what the proxies' release order implies; and the conservation join: per stream,
// every packet the sender numbered is delivered (each copy received once), dropped by the proxy
// by reason, or in flight, joined by (session, sequence) over the sender's count, the proxy's
// ground truth and the receiver's receipts.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "ncs_compensation/common/chi_square.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/loop/measurement_filter.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/network/network_emulator.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "results_csv.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

std::string g_dir;

using ncs_test::Event;
using ncs_test::Receipt;
using ncs_test::split;

bool isLost(const Event& e) {
  return e.decision.rfind("lost", 0) == 0;
}
/// Every decision of the ground truth that drops the packet (network_emulator.h).
bool isDropped(const Event& e) {
  return isLost(e) || e.decision == "rejected" || e.decision == "trace_exhausted";
}

/// One event per arrival (originals and losses), in the sender's order.
std::vector<Event> arrivals(const std::vector<Event>& events, const std::string& stream) {
  std::vector<Event> out;
  for (const auto& e : events)
    if (e.stream == stream && e.decision != "duplicate") out.push_back(e);
  std::sort(out.begin(), out.end(),
            [](const Event& a, const Event& b) { return a.sequence < b.sequence; });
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
    events_ = ncs_test::readProxyEvents(g_dir + "/compensated");
    counters_ = ncs_test::readCounters(g_dir + "/compensated");
    receipts_ = ncs_test::readReceipts(g_dir + "/compensated");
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
  std::vector<Receipt> receipts_;
};

// Significance 0.001 per test: a correct proxy fails one run in a thousand; the seeds are fixed.
constexpr double kAlpha = 1e-3;

TEST_F(ProxyModels, MarkovDelayTransitionsMatchTheMatrix) {
  const auto a = arrivals(events_, "control");
  ASSERT_GT(a.size(), 500u);
  std::vector<int> path;
  for (const auto& e : a) path.push_back(e.state);
  const ChiSquareResult r =
      chiSquareTransitions(transitionCounts(path, 3), control_.delay.chain.transitionMatrix());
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
                          counters_[p + "lost_trace"] + counters_[p + "lost_trace_end"] +
                          counters_[p + "rejected"];
    EXPECT_EQ(counters_[p + "arrived"] + counters_[p + "duplicated"],
              counters_[p + "released"] + lost + counters_[p + "in_flight"])
        << proxy;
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
  EXPECT_EQ(counters_["controller.measurement_accepted"] +
                counters_["controller.measurement_new_session"],
            fresh);
  EXPECT_EQ(
      counters_["controller.measurement_older"] + counters_["controller.measurement_duplicate"],
      stale);
  EXPECT_EQ(counters_["controller.packets_published"], fresh);
  EXPECT_EQ(counters_["proxy_control.arrived"], fresh);
}

/// The conservation join of one stream (docs/testing.md "Reliability"): sender -> proxy ->
/// receiver.
void checkConservation(const std::vector<Event>& events, const std::vector<Receipt>& receipts,
                       std::map<std::string, uint64_t>& counters, const std::string& stream,
                       const std::string& proxy, const std::string& receiver,
                       const std::string& prefix, uint64_t sent,
                       const std::vector<std::string>& verdict_counters) {
  using Key = std::pair<uint64_t, uint64_t>;  // (session, sequence)
  std::set<uint64_t> sessions;
  std::map<Key, const Event*> arrival;         // the one non-duplicate event per packet
  std::map<Key, uint64_t> released, received;  // copies released by the proxy / received
  for (const auto& e : events) {
    if (e.stream != stream) continue;
    sessions.insert(e.session);
    const Key key{e.session, e.sequence};
    if (e.decision != "duplicate") {
      EXPECT_EQ(arrival.count(key), 0u) << stream << ": two arrivals of sequence " << e.sequence;
      arrival[key] = &e;
    }
    if (!isDropped(e)) {
      EXPECT_NE(e.t_out, 0.0) << stream << ": released copy without release time";
      ++released[key];
    }
  }
  ASSERT_EQ(sessions.size(), 1u) << stream << ": one sender session in this run";
  const uint64_t session = *sessions.begin();
  std::map<std::string, uint64_t> verdicts;
  for (const auto& r : receipts) {
    if (r.stream != stream) continue;
    ++received[{r.session, r.sequence}];
    ++verdicts[r.verdict];
  }
  // Every sent packet is exactly one of: delivered (all its copies received), dropped by the
  // proxy (by reason), in flight.
  uint64_t delivered = 0, copies = 0, in_flight = 0;
  std::map<std::string, uint64_t> dropped;
  for (uint64_t seq = 0; seq < sent; ++seq) {
    const Key key{session, seq};
    const auto a = arrival.find(key);
    if (a == arrival.end()) {
      ++in_flight;
      EXPECT_EQ(received.count(key), 0u) << stream << " " << seq << ": received but never released";
      continue;
    }
    if (isDropped(*a->second)) {
      ++dropped[a->second->decision];
      EXPECT_EQ(released.count(key), 0u) << stream << " " << seq << ": dropped and released";
      EXPECT_EQ(received.count(key), 0u)
          << stream << " " << seq << ": dropped by the proxy but received";
      continue;
    }
    ++delivered;
    copies += released[key];
    EXPECT_EQ(received[key], released[key])
        << stream << " " << seq << ": copies released vs received";
  }
  uint64_t dropped_total = 0;
  for (const auto& d : dropped) dropped_total += d.second;
  EXPECT_EQ(sent, delivered + dropped_total + in_flight) << stream;
  EXPECT_GT(delivered, 0u) << stream;
  EXPECT_GT(dropped_total, 0u) << stream << ": the scenario loses packets";
  // Nothing outside the sender's numbering, and every receipt matches a proxy release.
  for (const auto& a : arrival) EXPECT_LT(a.first.second, sent) << stream << ": unknown sequence";
  for (const auto& r : received) {
    EXPECT_EQ(released.count(r.first), 1u)
        << stream << " " << r.first.second << ": receipt without release";
  }
  // Counts per reason equal the nodes' counters.
  const std::string p = proxy + ".";
  EXPECT_EQ(in_flight, counters[p + "in_flight"]) << stream;
  EXPECT_EQ(sent, counters[p + "arrived"]) << stream;
  EXPECT_EQ(copies, counters[p + "released"]) << stream;
  for (const char* reason : {"lost_bernoulli", "lost_burst", "lost_trace", "rejected"}) {
    EXPECT_EQ(dropped[reason], counters[p + reason]) << stream << " " << reason;
  }
  EXPECT_EQ(dropped_total, counters[p + "lost_bernoulli"] + counters[p + "lost_burst"] +
                               counters[p + "lost_trace"] + counters[p + "lost_trace_end"] +
                               counters[p + "rejected"])
      << stream << ": every drop of the proxy has its ground-truth event";
  uint64_t receipts_total = 0;
  for (const auto& v : verdicts) {
    receipts_total += v.second;
    const std::string name = receiver + "." + prefix + v.first;
    EXPECT_EQ(counters.count(name), 1u) << "receipt verdict without counter: " << name;
    EXPECT_EQ(v.second, counters[name]) << name;
  }
  EXPECT_EQ(receipts_total, copies) << stream << ": one receipt per released copy";
  uint64_t counted = 0;  // and the receiver counted nothing it has no receipt for
  for (const auto& name : verdict_counters) counted += counters[receiver + "." + name];
  EXPECT_EQ(counted, receipts_total) << receiver;
}

TEST_F(ProxyModels, ControlStreamConservationJoin) {
  // The actuator's counters name its verdicts accepted and dropped_<reason>.
  std::vector<Receipt> renamed = receipts_;
  for (auto& r : renamed)
    if (r.stream == "control" && r.verdict != "accepted") r.verdict = "dropped_" + r.verdict;
  std::vector<std::string> names = {"accepted"};
  for (int r = 0; r < static_cast<int>(DropReason::kCount); ++r) {
    names.push_back(std::string("dropped_") + toString(static_cast<DropReason>(r)));
  }
  checkConservation(events_, renamed, counters_, "control", "proxy_control", "actuator", "",
                    counters_["controller.packets_published"], names);
}

TEST_F(ProxyModels, MeasurementStreamConservationJoin) {
  std::vector<std::string> names;
  for (int v = 0; v < static_cast<int>(MeasurementVerdict::kCount); ++v) {
    names.push_back(std::string("measurement_") + toString(static_cast<MeasurementVerdict>(v)));
  }
  checkConservation(events_, receipts_, counters_, "measurement", "proxy_measurement", "controller",
                    "measurement_", counters_["plant.samples"], names);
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
