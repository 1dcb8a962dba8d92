// Hostile input to a running loop (docs/testing.md "Reliability"): NaN/Inf and wrong lengths in
// states and control values, wrong q/H, zero, far-past and far-future stamps, foreign sessions and
// future indices, published next to the real senders; and crafted raw bytes whose array length
// prefixes claim up to 2^32 elements (finding F1). Every node refuses and counts each by reason,
// stays up, keeps its memory (VmRSS grows < 50 MiB), and the loop's run is the one it would have
// been.
#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpc.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>

#include "late_instants.h"
#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/evaluation/replay.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/convert/param_yaml.h"
#include "ncs_compensation/ros/transport/loop_subscribe.h"
#include "raw_message.h"
#include "results_csv.h"
#include "wait_for_logger.h"

namespace ncs {
namespace {

using ncs_compensation::AppliedControl;
using ncs_compensation::ControlPacket;
using ncs_compensation::Measurement;

const std::string kNs = "/compensated/";
constexpr uint64_t kFakeSession = 0x5eed5eedULL;  // a plant session nobody runs
constexpr uint64_t kFakeController = 77;          // a controller session nobody runs
constexpr uint64_t kMeasurementSeq = 1000000, kControlSeq = 2000000;
constexpr int kRawRounds = 5;  // each crafted message is sent this often
const std::vector<std::string> kNodes = {
    "plant", "controller", "actuator", "proxy_measurement", "proxy_control", "run_logger"};

std::string g_dir;
Scenario g_scenario;
std::map<std::string, int> g_pid_before, g_pid_after;
std::map<std::string, long> g_rss_before_kib, g_rss_after_kib;
std::map<uint64_t, std::string> g_expected_measurement, g_expected_control;  // sequence -> verdict
uint64_t g_plant_session = 0;
bool g_injected = false;

/// The node's pid through its XML-RPC getPid (-1 when it does not answer).
int pidOf(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue a, r;
  a[0] = ros::this_node::getName();
  if (!client.execute("getPid", a, r) || r.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      r.size() < 3)
    return -1;
  return static_cast<int>(r[2]);
}

/// VmRSS of @p pid in KiB (-1 when unreadable).
long rssKib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

void snapshot(std::map<std::string, int>* pids, std::map<std::string, long>* rss) {
  for (const auto& n : kNodes) {
    const int pid = pidOf(n == "run_logger" ? "/run_logger" : kNs + n);
    (*pids)[n] = pid;
    (*rss)[n] = pid > 0 ? rssKib(pid) : -1;
  }
}

template <class Pub>
bool waitForSubscribers(const Pub& pub, uint32_t n, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (pub.getNumSubscribers() < n && ros::WallTime::now() < end) ros::WallDuration(0.02).sleep();
  return pub.getNumSubscribers() >= n;
}

class Injector {
 public:
  explicit Injector(ros::NodeHandle& nh) {
    plant_measurement_ = ncs_test::advertiseRaw<Measurement>(nh, kNs + "plant/measurement");
    controller_measurement_ =
        ncs_test::advertiseRaw<Measurement>(nh, kNs + "controller/measurement");
    actuator_control_ = ncs_test::advertiseRaw<ControlPacket>(nh, kNs + "actuator/control");
    actuator_applied_ = ncs_test::advertiseRaw<AppliedControl>(nh, kNs + "actuator/applied");
    // Bounded like the nodes' subscriptions: our own crafted messages reach it too (intraprocess).
    watch_ = subscribeBounded<Measurement>(
        nh, kNs + "plant/measurement", 100,
        [this](const Measurement::ConstPtr& m) { onMeasurement(*m); }, nullptr,
        ros::TransportHints().tcpNoDelay());
  }
  bool connected() {
    // plant/measurement: actuator, proxy_measurement, run logger and our own watcher.
    return waitForSubscribers(plant_measurement_, 4, 30) &&
           waitForSubscribers(controller_measurement_, 1, 30) &&
           waitForSubscribers(actuator_control_, 1, 30) &&
           waitForSubscribers(actuator_applied_, 2, 30);
  }
  /// Arms the value injection for the first measurement with k >= @p k.
  void armAt(int64_t k) { trigger_k_ = k; }
  bool done() const { return done_; }
  int64_t latestK() const { return latest_k_; }

  void sendRaw() {
    const int n = g_scenario.plant.stateSize();
    for (int round = 0; round < kRawRounds; ++round) {
      for (uint32_t claim :
           {0xFFFFFFFFu, 0x80000000u, 0x20000001u}) {  // 2^29+1 doubles: 32-bit size wraps
        Measurement m;
        m.plant_session = kFakeSession;
        m.sample_stamp = ros::Time::now();
        std::vector<uint8_t> b = ncs_test::bytesOf(m);
        ncs_test::patchU32(&b, b.size() - 17,
                           claim);  // x's prefix: then u_prev (4), bool (1), uint64 (8)
        publish(plant_measurement_, ncs_test::rawAs<Measurement>(b));
        publish(controller_measurement_, ncs_test::rawAs<Measurement>(b));
        ControlPacket c;
        c.plant_session = g_plant_session;
        std::vector<uint8_t> cb = ncs_test::bytesOf(c);
        ncs_test::patchU32(&cb, cb.size() - 4, claim);  // u is the last field
        publish(actuator_control_, ncs_test::rawAs<ControlPacket>(cb));
        AppliedControl a;
        a.plant_session = g_plant_session;
        std::vector<uint8_t> ab = ncs_test::bytesOf(a);
        // u's prefix: then age, source_k (int64), held, deadline_miss, clipped, safe_state
        // (bool) and fallback (uint8)
        ncs_test::patchU32(&ab, ab.size() - 25, claim);
        publish(actuator_applied_, ncs_test::rawAs<AppliedControl>(ab));
      }
      // Truncated: a well-formed measurement without its last 8 bytes.
      Measurement m;
      m.plant_session = kFakeSession;
      m.x.assign(n, 1.0);
      std::vector<uint8_t> b = ncs_test::bytesOf(m);
      b.resize(b.size() - 8);
      publish(plant_measurement_, ncs_test::rawAs<Measurement>(b));
      publish(controller_measurement_, ncs_test::rawAs<Measurement>(b));
      ControlPacket c;
      c.u.assign(4, 0.0);
      std::vector<uint8_t> cb = ncs_test::bytesOf(c);
      cb.resize(cb.size() - 8);
      publish(actuator_control_, ncs_test::rawAs<ControlPacket>(cb));
      AppliedControl a;
      a.u.assign(1, 0.0);
      std::vector<uint8_t> ab = ncs_test::bytesOf(a);
      ab.resize(ab.size() - 3);
      publish(actuator_applied_, ncs_test::rawAs<AppliedControl>(ab));
      ros::WallDuration(0.05).sleep();
    }
  }

 private:
  void publish(const ros::Publisher& pub, const ncs_test::RawBytes& raw) { pub.publish(raw); }

  void onMeasurement(const Measurement& m) {
    if (m.plant_session == kFakeSession) return;  // our own
    std::lock_guard<std::mutex> lock(mutex_);
    latest_k_ = m.k;
    g_plant_session = m.plant_session;
    if (done_ || m.k < trigger_k_) return;
    // Right after sample k was published: the plant has stepped k-1 and waits for the
    // actuator's value for k (about θT from now).
    injectValues(m.k);
    done_ = true;
  }

  void injectValues(int64_t k) {
    const int n = g_scenario.plant.stateSize(), q = g_scenario.plant.inputSize(),
              H = g_scenario.horizon;
    const double nan = std::numeric_limits<double>::quiet_NaN(),
                 inf = std::numeric_limits<double>::infinity();
    const ros::Time now = ros::Time::now();
    const ros::Time past = now - ros::Duration(3600.0), future = now + ros::Duration(3600.0);
    // Measurements of a foreign session on the plant's topic: the actuator and, through the
    // measurement proxy, the controller must refuse them before the session logic.
    uint64_t seq = kMeasurementSeq;
    auto measurement = [&](const std::string& verdict, auto edit) {
      Measurement m;
      m.plant_session = kFakeSession;
      m.sequence = seq;
      m.k = k;
      m.sample_stamp = now;
      m.send_stamp = now;
      m.header.stamp = now;
      m.x.assign(n, 0.5);
      m.u_prev.assign(q, 0.25);
      edit(m);
      g_expected_measurement[seq++] = verdict;
      plant_measurement_.publish(ncs_test::rawAs<Measurement>(ncs_test::bytesOf(m)));
    };
    measurement("malformed", [&](Measurement& m) { m.x[0] = nan; });
    measurement("malformed", [&](Measurement& m) { m.x[n - 1] = -inf; });
    measurement("malformed", [&](Measurement& m) { m.x.push_back(0.0); });
    measurement("malformed", [&](Measurement& m) { m.u_prev[0] = nan; });
    measurement("malformed", [&](Measurement& m) { m.u_prev.push_back(0.0); });
    measurement("zero_stamp", [&](Measurement& m) { m.sample_stamp = ros::Time(); });
    measurement("past_stamp", [&](Measurement& m) { m.sample_stamp = past; });
    measurement("future_stamp", [&](Measurement& m) { m.sample_stamp = future; });
    // Control packets straight to the actuator, for the running plant session.
    seq = kControlSeq;
    auto control = [&](const std::string& verdict, auto edit) {
      ControlPacket c;
      c.plant_session = g_plant_session;
      c.controller_session = kFakeController;
      c.sequence = seq;
      c.source_k = k;
      c.sample_stamp = now;
      c.send_stamp = now;
      c.inputs = static_cast<uint32_t>(q);
      c.horizon = static_cast<uint32_t>(H);
      c.u.assign(static_cast<size_t>(q * (H + 1)), 0.0);
      edit(c);
      g_expected_control[seq++] = verdict;
      actuator_control_.publish(ncs_test::rawAs<ControlPacket>(ncs_test::bytesOf(c)));
    };
    control("malformed", [&](ControlPacket& c) { c.u[0] = nan; });
    control("malformed", [&](ControlPacket& c) { c.u.back() = inf; });
    control("malformed", [&](ControlPacket& c) {
      c.inputs = static_cast<uint32_t>(q + 1);
      c.u.assign(static_cast<size_t>((q + 1) * (H + 1)), 0.0);
    });
    control("malformed", [&](ControlPacket& c) {
      c.horizon = static_cast<uint32_t>(H + 1);
      c.u.assign(static_cast<size_t>(q * (H + 2)), 0.0);
    });
    control("malformed", [&](ControlPacket& c) { c.u.push_back(0.0); });
    control("zero_stamp", [&](ControlPacket& c) { c.sample_stamp = ros::Time(); });
    control("past_stamp", [&](ControlPacket& c) { c.sample_stamp = past; });
    control("future_stamp", [&](ControlPacket& c) { c.sample_stamp = future; });
    control("future", [&](ControlPacket& c) { c.source_k = k + 1000; });
    control("stale_session", [&](ControlPacket& c) { c.plant_session = g_plant_session + 1; });
    // Applied values for the plant: instant k + 1 with bad values, and a future one. The plant
    // steps k + 1 at t_(k+1) and the actuator sends its value at t_(k+1) + θT: a margin of
    // (1 + θ)T for this callback, which a slow (sanitized) run needs; k + 1 is not "future"
    // for the plant, whose clock is past t_k.
    auto applied = [&](int64_t at, std::vector<double> u) {
      AppliedControl a;
      a.header.stamp = now;
      a.plant_session = g_plant_session;
      a.k = at;
      a.u = std::move(u);
      actuator_applied_.publish(ncs_test::rawAs<AppliedControl>(ncs_test::bytesOf(a)));
    };
    std::vector<double> bad(q, 0.0);
    bad[0] = nan;
    applied(k + 1, bad);
    applied(k + 1, std::vector<double>(q + 1, 0.0));
    applied(k + 100000,
            std::vector<double>(q, 0.0));  // beyond the run, so the logger never logs it
  }

  ros::Publisher plant_measurement_, controller_measurement_, actuator_control_, actuator_applied_;
  ros::Subscriber watch_;
  std::mutex mutex_;
  std::atomic<int64_t> latest_k_{std::numeric_limits<int64_t>::min()};
  int64_t trigger_k_ = std::numeric_limits<int64_t>::max();
  std::atomic<bool> done_{false};
};

class HostileInput : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(g_injected) << "the injection did not run";
    counters_ = ncs_test::readCounters(g_dir + "/compensated");
    receipts_ = ncs_test::readReceipts(g_dir + "/compensated");
  }
  uint64_t c(const std::string& name) {
    EXPECT_EQ(counters_.count(name), 1u) << "no counter " << name;
    return counters_[name];
  }
  std::map<std::string, uint64_t> counters_;
  std::vector<ncs_test::Receipt> receipts_;
};

TEST_F(HostileInput, BadMeasurementsAreRefusedByReasonAndStartNoSession) {
  EXPECT_EQ(c("controller.measurement_malformed"), 5u);
  EXPECT_EQ(c("controller.measurement_zero_stamp"), 1u);
  EXPECT_EQ(c("controller.measurement_past_stamp"), 1u);
  EXPECT_EQ(c("controller.measurement_future_stamp"), 1u);
  EXPECT_EQ(c("controller.measurement_new_session"), 1u) << "only the real plant started a session";
  EXPECT_EQ(c("controller.measurement_stale_session"), 0u);
  EXPECT_EQ(c("actuator.measurement_rejected_malformed"), 5u);
  EXPECT_EQ(c("actuator.measurement_rejected_zero_stamp"), 1u);
  EXPECT_EQ(c("actuator.measurement_rejected_past_stamp"), 1u);
  EXPECT_EQ(c("actuator.measurement_rejected_future_stamp"), 1u);
  EXPECT_EQ(c("actuator.plant_sessions"), 1u) << "the grid was never re-anchored";
  EXPECT_EQ(c("run_logger.other_session_messages"), g_expected_measurement.size());
  size_t seen = 0;
  for (const auto& r : receipts_) {
    if (r.stream != "measurement" || r.session != kFakeSession) continue;
    ++seen;
    ASSERT_EQ(g_expected_measurement.count(r.sequence), 1u) << r.sequence;
    EXPECT_EQ(r.verdict, g_expected_measurement[r.sequence]) << "measurement " << r.sequence;
  }
  EXPECT_EQ(seen, g_expected_measurement.size()) << "one receipt per hostile measurement";
}

TEST_F(HostileInput, BadControlPacketsAreRefusedByReason) {
  EXPECT_EQ(c("actuator.dropped_malformed"), 5u);
  EXPECT_EQ(c("actuator.dropped_zero_stamp"), 1u);
  EXPECT_EQ(c("actuator.dropped_past_stamp"), 1u);
  EXPECT_EQ(c("actuator.dropped_future_stamp"), 1u);
  EXPECT_EQ(c("actuator.dropped_future"), 1u);
  EXPECT_EQ(c("actuator.dropped_stale_session"), 1u);
  size_t seen = 0, real = 0;
  for (const auto& r : receipts_) {
    if (r.stream != "control") continue;
    if (r.session == kFakeController) {
      ++seen;
      ASSERT_EQ(g_expected_control.count(r.sequence), 1u) << r.sequence;
      EXPECT_EQ(r.verdict, g_expected_control[r.sequence]) << "control " << r.sequence;
    } else {
      ++real;
      EXPECT_EQ(r.verdict, "accepted")
          << "real packet " << r.sequence << " (pass-through channels)";
    }
  }
  EXPECT_EQ(seen, g_expected_control.size());
  EXPECT_EQ(real, c("controller.packets_published"));
}

TEST_F(HostileInput, BadAppliedValuesAreRefused) {
  EXPECT_EQ(c("plant.applied_malformed"), 2u);
  EXPECT_EQ(c("plant.applied_future"), 1u);
  EXPECT_EQ(c("plant.applied_duplicate"), 0u) << "a refused value must not take the instant's slot";
  EXPECT_EQ(c("plant.rejected_inputs"), 0u) << "no bad value reached a plant step";
  // The run logger hears them too: they must not replace the actuator's record of instant k,
  // whether they arrive before or after it (under ASan the actuator's may come first).
  EXPECT_EQ(c("run_logger.applied_malformed"), 2u);
  EXPECT_EQ(c("run_logger.applied_duplicate"), 0u);
  EXPECT_EQ(c("run_logger.measurement_malformed"), 0u) << "the hostile ones are another session's";
  EXPECT_EQ(c("run_logger.measurement_duplicate"), 0u);
}

TEST_F(HostileInput, CraftedLengthPrefixesAreRejectedAndMemoryStaysBounded) {
  const uint64_t per_topic = kRawRounds * 4;  // 3 oversized + 1 truncated per round
  EXPECT_EQ(c("plant.rejected_bad_layout"), per_topic);
  EXPECT_EQ(c("controller.rejected_bad_layout"), per_topic);
  EXPECT_EQ(c("actuator.rejected_bad_layout"), 2 * per_topic) << "control + measurement";
  EXPECT_EQ(c("proxy_measurement.rejected_bad_layout"), per_topic);
  EXPECT_EQ(c("proxy_control.rejected_bad_layout"), 0u);
  for (const auto& n : kNodes) {
    EXPECT_GT(g_pid_before[n], 0) << n;
    EXPECT_EQ(g_pid_after[n], g_pid_before[n]) << n << " stayed up (same process)";
    ASSERT_GT(g_rss_before_kib[n], 0) << n;
    EXPECT_LT(g_rss_after_kib[n] - g_rss_before_kib[n], 50 * 1024)
        << n << ": VmRSS " << g_rss_before_kib[n] << " -> " << g_rss_after_kib[n] << " KiB";
  }
}

TEST_F(HostileInput, TheLoopRanAsIfNothingHappened) {
  // Real time at T = 20 ms, like paper_loop, beside the flood: up to 5 % of the instants may be
  // late (late_instants.h); the run up to the first miss replays exactly.
  const uint64_t allowed = ncs_test::lateAllowance(g_scenario.steps);
  EXPECT_LE(c("plant.deadline_misses"), allowed);
  EXPECT_LE(c("actuator.ticks_late"), allowed);
  std::printf("deadline misses %lu, late actuator ticks %lu (allowed %lu)\n",
              static_cast<unsigned long>(c("plant.deadline_misses")),
              static_cast<unsigned long>(c("actuator.ticks_late")),
              static_cast<unsigned long>(allowed));
  try {
    ncs_test::expectReplayExact(replayVariant(g_scenario, g_dir, Variant::kCompensated),
                                g_scenario.steps, "compensated");
  } catch (const std::exception& e) {
    FAIL() << "replay refused the logged run: " << e.what();
  }
  EXPECT_EQ(c("controller.packets_published"), c("plant.samples"))
      << "every real sample predicted from";
  EXPECT_EQ(c("actuator.accepted"), c("controller.packets_published"));
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_hostile_input");
  ros::NodeHandle nh, pnh("~");
  pnh.param<std::string>("results_dir", ncs::g_dir, "/tmp/ncs_rostest_hostile_input");
  ncs::g_scenario = ncs::parseScenario(ncs::paramsAsYaml(nh, "scenario", true));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  {
    ncs::Injector injector(nh);
    if (!injector.connected()) ADD_FAILURE() << "the loop's nodes did not subscribe within 30 s";
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(60);
    while (injector.latestK() < 10 && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
    ncs::snapshot(&ncs::g_pid_before, &ncs::g_rss_before_kib);
    injector.armAt(injector.latestK() + 2);
    while (!injector.done() && ros::WallTime::now() < end) ros::WallDuration(0.01).sleep();
    injector.sendRaw();
    ros::WallDuration(1.0).sleep();  // let the nodes take them all
    ncs::snapshot(&ncs::g_pid_after, &ncs::g_rss_after_kib);
    for (const auto& n : ncs::kNodes) {
      std::cout << "hostile_input: " << n << " pid " << ncs::g_pid_after[n] << " VmRSS "
                << ncs::g_rss_before_kib[n] << " -> " << ncs::g_rss_after_kib[n] << " KiB\n";
    }
    ncs::g_injected = injector.done();
    if (!ncs_test::waitForRunLogger(120.0))
      ADD_FAILURE() << "the run logger did not finish within 120 s";
  }
  return RUN_ALL_TESTS();
}
