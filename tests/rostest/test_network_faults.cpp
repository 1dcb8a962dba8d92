// Network faults on the control channel (docs/testing.md "Reliability"): a collapse replayed from a
// delay trace (ages > H for a stretch: hold-last, paper §3.3, then recovery with fresh packets
// only), and loss bursts with duplication and reordering. Predictions come from the proxy's ground
// truth (ProxyEvent) and the order the actuator received the packets in.
#include <cstdio>
#include <cstdlib>
#include <set>

#include "loop_fixture.h"
#include "status_recorder.h"

namespace ncs {
namespace {

using ncs_compensation::ProxyEvent;
using NetworkFaults = ncs_test::LoopFixture;

bool isLost(const ProxyEvent& e) {
  return e.decision.rfind("lost", 0) == 0 || e.decision == "trace_exhausted";
}

TEST_F(NetworkFaults, CollapseHoldsTheLastInputThenRecoversWithFreshPacketsOnly) {
  makeLoop("/nf_collapse", "collapse");
  ncs_test::StatusRecorder diagnostics(
      "nf_collapse/actuator: loop");  // diagnostic_updater: "<node>: <task>"
  start(ncs_test::defaultOrder(), 0.0);
  ASSERT_TRUE(waitRunComplete()) << "the run did not complete; logs in " << ncs_test::logDir();
  EXPECT_TRUE(allUp()) << "every node keeps running";
  const auto counters = finish();
  const auto applied = rec_->applied();
  const auto delivered = rec_->delivered();

  // The collapse, from the ground truth: packets whose delay exceeds (H + 1) T.
  std::set<int64_t> collapsed;
  for (const auto& e : rec_->controlEvents())
    if (!isLost(e.msg) && e.msg.intended_delay_s > (horizon_ + 1) * period_s_)
      collapsed.insert(e.msg.source_k);
  ASSERT_EQ(collapsed.size(), 40u) << "trace_collapse.csv delays packets 100-139";
  const int64_t s1 = *collapsed.begin(), s2 = *collapsed.rbegin() + 1;
  ASSERT_EQ(s2 - s1, 40) << "the collapsed packets are consecutive";

  // Into the collapse: the last fresh packet s1 - 1 is played out up to age H, then held.
  const uint64_t session = applied.back().msg.controller_session;
  const int held_before =
      ncs_test::expectPlayOutThenHold(applied, delivered, session, s1 - 1, horizon_);
  EXPECT_GE(held_before, 1);
  // During it: the late packets are accepted (newer) but too old to apply: the value is held.
  int held_during = 0;
  for (const auto& a : applied) {
    if (a.msg.deadline_miss || !collapsed.count(a.msg.source_k)) continue;
    EXPECT_TRUE(a.msg.held) << "k = " << a.msg.k << " applied a collapsed packet";
    EXPECT_GT(a.msg.age, horizon_) << "k = " << a.msg.k;
    ++held_during;
  }
  EXPECT_GT(held_during, 20);
  // Recovery: the first unheld sample after the collapse applies a fresh packet (s >= s2); the
  // collapsed packets still in flight arrive after it and are dropped as older.
  bool recovered = false;
  for (const auto& a : applied) {
    if (a.msg.k <= s1 + horizon_ || a.msg.held || a.msg.deadline_miss) continue;
    EXPECT_GE(a.msg.source_k, s2) << "k = " << a.msg.k;
    EXPECT_LE(a.msg.age, horizon_);
    recovered = true;
    break;
  }
  EXPECT_TRUE(recovered);
  uint64_t stale_after_recovery = 0;
  bool fresh = false;
  for (const auto& d : delivered) {
    if (d.msg.source_k >= s2) fresh = true;
    if (fresh && collapsed.count(d.msg.source_k)) ++stale_after_recovery;
  }
  EXPECT_GE(stale_after_recovery, 5u)
      << "200 ms vs 25 ms: about 8 collapsed packets arrive after the first fresh one";
  EXPECT_EQ(counters.at("dropped_older"), stale_after_recovery);
  std::printf(
      "collapse: packets %ld..%ld delayed > (H+1)T; held %d samples on s = %ld after its play-out, "
      "%d on "
      "collapsed packets; %lu collapsed packets dropped as older after the first fresh one\n",
      static_cast<long>(s1), static_cast<long>(s2 - 1), held_before, static_cast<long>(s1 - 1),
      held_during, static_cast<unsigned long>(stale_after_recovery));

  // Diagnostics: the actuator turns ERROR when the hold stretch crosses hold_error_s (reported
  // at the crossing, not at the next 1 s update), and OK again after the recovery.
  double hold_error_s = 0;
  ASSERT_TRUE(ros::param::get("/nf_collapse/actuator/diagnostics/hold_error_s", hold_error_s));
  const int64_t crossing =
      static_cast<int64_t>(std::floor(hold_error_s / period_s_ + 1e-9)) + 1;  // instants
  int64_t stretch_start = -1, error_k = -1;
  ros::WallTime error_applied_at;
  for (const auto& a : applied) {
    if (a.msg.deadline_miss) continue;
    if (!a.msg.held) {
      stretch_start = -1;
      continue;
    }
    if (stretch_start < 0) stretch_start = a.msg.k;
    if (a.msg.k - stretch_start + 1 == crossing) {
      error_k = a.msg.k;
      error_applied_at = a.at;
      break;
    }
  }
  ASSERT_GE(error_k, 0) << "no hold stretch of " << crossing << " instants";
  const auto statuses = diagnostics.statuses();
  const ncs_test::Received<diagnostic_msgs::DiagnosticStatus>* first_error = nullptr;
  const ncs_test::Received<diagnostic_msgs::DiagnosticStatus>* ok_after = nullptr;
  for (const auto& s : statuses) {
    if (!first_error && s.msg.level == diagnostic_msgs::DiagnosticStatus::ERROR) first_error = &s;
    if (first_error && !ok_after && s.msg.level == diagnostic_msgs::DiagnosticStatus::OK)
      ok_after = &s;
  }
  ASSERT_NE(first_error, nullptr) << statuses.size() << " actuator statuses, none ERROR";
  EXPECT_EQ(ncs_test::valueOf(first_error->msg, "hold state"), "holding");
  EXPECT_EQ(std::atoll(ncs_test::valueOf(first_error->msg, "held since k").c_str()), stretch_start);
  // The status is made on the diagnostics thread just after the crossing: the stretch has grown
  // by at most the instants ticked meanwhile.
  const double held_for_s = std::atof(ncs_test::valueOf(first_error->msg, "held for s").c_str());
  EXPECT_GT(held_for_s, hold_error_s);
  const double latency_s = (first_error->at - error_applied_at).toSec();
  EXPECT_LT(latency_s, 0.5) << "ERROR came with the periodic update, not at the crossing";
  ASSERT_NE(ok_after, nullptr) << "no OK status after the ERROR";
  EXPECT_EQ(ncs_test::valueOf(ok_after->msg, "hold state"), "applying");
  std::printf(
      "diagnostics: hold from k = %ld, hold_error_s = %g s crossed at k = %ld; ERROR received %.1f "
      "ms "
      "after that instant's applied message (status: held for %g s); OK again %.2f s after the "
      "ERROR\n",
      static_cast<long>(stretch_start), hold_error_s, static_cast<long>(error_k), 1e3 * latency_s,
      held_for_s, (ok_after->at - first_error->at).toSec());

  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(applied, delivered, horizon_);
  ncs_test::expectActuatorCounters(counters, applied, delivered, unrecorded);
  const auto proxy = rec_->countersAfter("proxy_control", ros::WallTime::now(), 3.0);
  ncs_test::expectProxyConserves(proxy, "proxy_control");
  EXPECT_EQ(proxy.at("in_flight"), 0u);
  EXPECT_EQ(proxy.at("released"), delivered.size());
}

TEST_F(NetworkFaults, LossBurstsDuplicationAndReorderingAreEachCounted) {
  makeLoop("/nf_bursts", "bursts");
  start(ncs_test::defaultOrder(), 0.0);
  ASSERT_TRUE(waitRunComplete()) << "the run did not complete; logs in " << ncs_test::logDir();
  EXPECT_TRUE(allUp()) << "every node keeps running";
  const auto counters = finish();
  const auto applied = rec_->applied();
  const auto delivered = rec_->delivered();
  const auto events = rec_->controlEvents();

  // The proxy's counters are its ground truth, event by event.
  std::map<std::string, uint64_t> decisions;
  std::set<int64_t> lost;
  std::map<int64_t, double> first_release;  // s -> earliest t_out of a released copy
  for (const auto& e : events) {
    ++decisions[e.msg.decision];
    if (isLost(e.msg)) {
      lost.insert(e.msg.source_k);
    } else if (!first_release.count(e.msg.source_k)) {
      first_release[e.msg.source_k] = e.msg.t_out.toSec();
    }
  }
  const auto proxy = rec_->countersAfter("proxy_control", ros::WallTime::now(), 3.0);
  ncs_test::expectProxyConserves(proxy, "proxy_control");
  EXPECT_EQ(proxy.at("lost_burst"), decisions["lost_burst"]);
  EXPECT_EQ(proxy.at("duplicated"), decisions["duplicate"]);
  EXPECT_EQ(proxy.at("reordered"), decisions["reordered"]);
  EXPECT_EQ(proxy.at("released"), delivered.size());
  EXPECT_GT(decisions["lost_burst"], 10u);
  EXPECT_GT(decisions["duplicate"], 10u);
  EXPECT_GT(decisions["reordered"], 10u);

  // The actuator's refusals follow from the delivery order: copies as duplicate, overtaken as
  // older.
  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(applied, delivered, horizon_);
  ncs_test::expectActuatorCounters(counters, applied, delivered, unrecorded);
  EXPECT_GT(counters.at("dropped_duplicate"), 0u);
  EXPECT_GT(counters.at("dropped_older"), 0u);

  // Every hold is explained by the network: no packet newer than the applied one had been
  // released 5 ms before the tick (lost, or released later). Bursts longer than H make holds.
  int held = 0;
  for (const auto& a : applied) {
    if (!a.msg.held || a.msg.deadline_miss || a.msg.age < 0) continue;
    ++held;
    const double tick = a.msg.header.stamp.toSec();
    for (int64_t s = a.msg.source_k + 1; s <= a.msg.k; ++s) {
      const auto it = first_release.find(s);
      EXPECT_TRUE(lost.count(s) || it == first_release.end() || it->second > tick - 0.005)
          << "k = " << a.msg.k << " held on s = " << a.msg.source_k << " although s = " << s
          << " was released " << (tick - it->second) << " s before the tick";
    }
  }
  EXPECT_GT(held, 0) << "no loss burst outlasted the buffer";
  std::printf(
      "bursts: %lu lost in bursts, %lu duplicated, %lu reordered at the proxy; actuator dropped "
      "%lu "
      "duplicate, %lu older; %d samples held, each explained by the losses\n",
      static_cast<unsigned long>(decisions["lost_burst"]),
      static_cast<unsigned long>(decisions["duplicate"]),
      static_cast<unsigned long>(decisions["reordered"]),
      static_cast<unsigned long>(counters.at("dropped_duplicate")),
      static_cast<unsigned long>(counters.at("dropped_older")), held);
  EXPECT_GE(applied.back().msg.k, scenario_.steps) << "the loop ran to the end";
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  return ncs_test::runLoopTests(argc, argv, "test_network_faults");
}
