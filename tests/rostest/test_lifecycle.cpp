// Lifecycle faults of the loop (docs/testing.md "Reliability"): a node SIGKILLed by pid and started
// again (controller, plant, actuator, each proxy), and several start orders. Each case runs a loop
// of its own in its own namespace; the test starts the nodes itself (loop_harness.h) and checks
// what the loop published against the buffer's rules and the nodes' counters.
#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

#include "late_instants.h"
#include "loop_fixture.h"

namespace ncs {
namespace {

using ncs_compensation::AppliedControl;
using ncs_test::LoopRecorder;

const std::vector<std::string>& kDefaultOrder = ncs_test::defaultOrder();

using Lifecycle = ncs_test::LoopFixture;

TEST_F(Lifecycle, ControllerKilledPlaysOutBufferHoldsThenNewSessionWithinOneSecond) {
  makeLoop("/lc_controller");
  start(kDefaultOrder, 0.0);
  ASSERT_TRUE(steady()) << "no steady operation; logs in " << ncs_test::logDir();
  ASSERT_TRUE(allUp());
  const uint64_t old_session = rec_->sent().back().msg.controller_session;
  killByPid("controller");
  waitSamples(30);  // well past H: the buffer must have run out
  ASSERT_TRUE(loop_->running("actuator") && loop_->running("plant"));
  int64_t s_last = INT64_MIN;
  for (const auto& d : rec_->delivered())
    if (d.msg.controller_session == old_session) s_last = std::max(s_last, d.msg.source_k);
  const int held = expectPlayOutThenHold(old_session, s_last);
  EXPECT_GE(held, 30 - horizon_ - 5) << "the hold after the buffer ran out";

  const ros::WallTime restart = ros::WallTime::now();
  loop_->start("controller");
  ros::WallTime first_new;
  ASSERT_TRUE(LoopRecorder::waitFor(
      [&] {
        for (const auto& a : rec_->applied())
          if (a.msg.controller_session != old_session && a.msg.controller_session != 0 &&
              !a.msg.held) {
            first_new = a.at;
            return true;
          }
        return false;
      },
      5.0))
      << "no packet of the restarted controller applied within 5 s";
  const double latency_s = (first_new - restart).toSec();
  RecordProperty("restart_to_applied_s", std::to_string(latency_s));
  EXPECT_LT(latency_s, 1.0) << "the restarted controller's packets must be applied within 1 s";
  std::printf(
      "controller: s* = %ld played out, then %d samples held; restart to first applied packet %.3f "
      "s\n",
      static_cast<long>(s_last), held, latency_s);
  ASSERT_TRUE(steady(50, 10.0,
                     [&](const AppliedControl& a) { return a.controller_session != old_session; }));
  const auto counters = finish();

  // Once the new session's packet is applied no packet of the old one is (stale ones: older).
  bool seen_new = false;
  for (const auto& a : rec_->applied()) {
    if (a.msg.controller_session != old_session && a.msg.controller_session != 0) seen_new = true;
    if (seen_new) EXPECT_NE(a.msg.controller_session, old_session) << "k = " << a.msg.k;
  }
  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(rec_->applied(), rec_->delivered(), horizon_);
  ncs_test::expectActuatorCounters(counters, rec_->applied(), rec_->delivered(), unrecorded);
  uint64_t session = 0;
  const auto controller = rec_->countersAfter("controller", restart, 3.0, &session);
  EXPECT_NE(session, old_session);
  EXPECT_EQ(controller.at("measurement_new_session"), 1u)
      << "a restarted controller joins the running plant";
  EXPECT_EQ(controller.at("measurement_stale_session"), 0u);
}

TEST_F(Lifecycle, ControllerRestartedAtOnceOldPacketsInFlightAreDroppedAsOlder) {
  // Control channel with 20 % of the packets held back 1 s
  // (config/proxy_control_slow_reorder.yaml): when the controller is killed and started again at
  // once, old packets are still in the proxy when the new session's arrive.
  makeLoop("/lc_inflight", "inflight");
  start(kDefaultOrder, 0.0);
  ASSERT_TRUE(steady()) << "no steady operation; logs in " << ncs_test::logDir();
  const uint64_t old_session = rec_->sent().back().msg.controller_session;
  killByPid("controller");
  const ros::WallTime restart = ros::WallTime::now();
  loop_->start("controller");
  ASSERT_TRUE(steady(50, 10.0,
                     [&](const AppliedControl& a) { return a.controller_session != old_session; }));
  const auto counters = finish(1.1);

  ros::WallTime first_new;
  bool seen_new = false;
  for (const auto& a : rec_->applied()) {
    if (!seen_new && a.msg.controller_session != old_session && a.msg.controller_session != 0) {
      seen_new = true;
      first_new = a.at;
    }
    if (seen_new)
      EXPECT_NE(a.msg.controller_session, old_session)
          << "k = " << a.msg.k << ": an old packet applied";
  }
  EXPECT_LT((first_new - restart).toSec(), 1.0);
  uint64_t stale = 0;
  bool delivered_new = false;
  for (const auto& d : rec_->delivered()) {
    if (d.msg.controller_session != old_session) delivered_new = true;
    if (delivered_new && d.msg.controller_session == old_session) ++stale;
  }
  EXPECT_GT(stale, 0u) << "no old packet was in flight: the case tests nothing";
  std::printf(
      "controller restarted at once: %lu old-session packets arrived after the new session's, all "
      "dropped; "
      "first new packet applied %.3f s after the start\n",
      static_cast<unsigned long>(stale), (first_new - restart).toSec());
  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(rec_->applied(), rec_->delivered(), horizon_);
  ncs_test::expectActuatorCounters(counters, rec_->applied(), rec_->delivered(), unrecorded);
}

TEST_F(Lifecycle, PlantRestartedControllerPredictsOnlyFromTheNewSession) {
  // Both channels hold 10 % of the packets back 3 s (config/proxy_slow_reorder_3s.yaml): when the
  // plant restarts, measurements and packets of the old session are still in the proxies.
  makeLoop("/lc_plant", "inflight_plant");
  start(kDefaultOrder, 0.0);
  ASSERT_TRUE(steady()) << "no steady operation; logs in " << ncs_test::logDir();
  const uint64_t old_plant = rec_->measurements().back().msg.plant_session;
  killByPid("plant");
  loop_->start("plant");
  uint64_t new_plant = 0;
  ASSERT_TRUE(LoopRecorder::waitFor(
      [&] {
        const auto m = rec_->measurements();
        if (m.empty() || m.back().msg.plant_session == old_plant) return false;
        new_plant = m.back().msg.plant_session;
        return true;
      },
      15.0));
  ASSERT_TRUE(
      steady(50, 20.0, [&](const AppliedControl& a) { return a.plant_session == new_plant; }));
  const auto counters = finish(3.1);

  // The new session starts at k = -W, and the controller predicts from its states only: each of its
  // packets is exactly the prediction (7), (8) from the new session's X(s).
  std::map<int64_t, Eigen::VectorXd> x_new;
  for (const auto& m : rec_->measurements())
    if (m.msg.plant_session == new_plant)
      x_new[m.msg.k] = Eigen::Map<const Eigen::VectorXd>(m.msg.x.data(),
                                                         static_cast<Eigen::Index>(m.msg.x.size()));
  ASSERT_FALSE(x_new.empty());
  EXPECT_EQ(x_new.begin()->first, -scenario_.warmup_steps);
  const Predictor predictor = scenario_.predictor();
  bool seen_new = false;
  size_t checked = 0;
  for (const auto& p : rec_->sent()) {
    if (p.msg.plant_session == new_plant) seen_new = true;
    if (!seen_new) continue;
    ASSERT_EQ(p.msg.plant_session, new_plant)
        << "a packet from a pre-restart state after the restart";
    const auto it = x_new.find(p.msg.source_k);
    ASSERT_NE(it, x_new.end()) << "packet s = " << p.msg.source_k
                               << " has no new-session measurement";
    const Eigen::MatrixXd expected =
        predictor.predict(p.msg.source_k, it->second, scenario_.setpoint).u;
    EXPECT_LE((ncs_test::packetInputs(p.msg) - expected).cwiseAbs().maxCoeff(), 1e-12)
        << "s = " << p.msg.source_k;
    ++checked;
  }
  EXPECT_GE(checked, 40u);
  std::printf(
      "plant restart: %zu packets of the new session equal the prediction from its own states\n",
      checked);

  // The actuator re-anchored its grid on the new session: its first instant is -W.
  for (const auto& a : rec_->applied())
    if (a.msg.plant_session == new_plant) {
      EXPECT_EQ(a.msg.k, -scenario_.warmup_steps);
      break;
    }
  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(rec_->applied(), rec_->delivered(), horizon_);
  ncs_test::expectActuatorCounters(counters, rec_->applied(), rec_->delivered(), unrecorded);
  EXPECT_EQ(counters.at("plant_sessions"), 2u);
  const auto controller = rec_->countersAfter("controller", ros::WallTime::now(), 3.0);
  EXPECT_EQ(controller.at("measurement_new_session"), 2u);
  // Old-session measurements released after the first new one reach the controller in release
  // order: each is refused as stale_session; old packets after the first new one likewise.
  uint64_t stale_measurements = 0, stale_packets = 0;
  bool new_seen = false;
  for (const auto& e : rec_->measurementEvents()) {
    if (e.msg.decision.rfind("lost", 0) == 0) continue;
    if (e.msg.session == new_plant) new_seen = true;
    if (new_seen && e.msg.session == old_plant) ++stale_measurements;
  }
  new_seen = false;
  for (const auto& d : rec_->delivered()) {
    if (d.msg.plant_session == new_plant) new_seen = true;
    if (new_seen && d.msg.plant_session == old_plant) ++stale_packets;
  }
  EXPECT_EQ(controller.at("measurement_stale_session"), stale_measurements);
  EXPECT_GT(stale_measurements, 0u) << "no old measurement was in flight: the case tests less";
  EXPECT_GE(counters.at("dropped_stale_session"), stale_packets);
  EXPECT_GT(counters.at("dropped_stale_session"), 0u) << "no old packet was in flight";
  std::printf(
      "plant restart: %lu old measurements refused by the controller, %lu old packets by the "
      "actuator "
      "(stale_session)\n",
      static_cast<unsigned long>(stale_measurements),
      static_cast<unsigned long>(counters.at("dropped_stale_session")));
}

TEST_F(Lifecycle, ActuatorKilledPlantHoldsAndCountsEveryMissedStep) {
  makeLoop("/lc_actuator");
  start(kDefaultOrder, 0.0);
  ASSERT_TRUE(steady()) << "no steady operation; logs in " << ncs_test::logDir();
  killByPid("actuator");
  const ros::WallTime killed = ros::WallTime::now();
  waitSamples(25);
  const int64_t k_restart = rec_->measurements().back().msg.k;
  loop_->start("actuator");
  ASSERT_TRUE(steady(50, 15.0, [&](const AppliedControl& a) { return a.k > k_restart; }));
  const auto applied = rec_->applied();
  const auto measurements = rec_->measurements();
  loop_->signal("plant", SIGINT);

  // The plant flags each step without the actuator's value (prev_deadline_miss, holding u(k-1))
  // and counts them: exactly the instants with no on-time applied sample, but for the new
  // actuator's first values. Those reach the plant only once roscpp has connected the plant to the
  // new publisher (after the master's publisherUpdate), which races with the actuator's own start
  // (it needs only the plant's measurements): the values sent before are lost on the way, and the
  // plant holds and flags those instants too. They must be the new actuator's first instants, in a
  // row, and few (measured 0 in 2 of 3 runs, 4 in the third).
  std::set<int64_t> on_time;
  int64_t first_after = std::numeric_limits<int64_t>::max();
  for (const auto& a : applied) {
    if (!a.msg.deadline_miss) on_time.insert(a.msg.k);
    if (a.at > killed) first_after = std::min(first_after, static_cast<int64_t>(a.msg.k));
  }
  std::set<int64_t> lost;  // sent on time by the new actuator, not received by the plant
  // Outside the gap an instant may be late, the machine's doing (late_instants.h): flagged by the
  // plant though the actuator sent on time, or flagged by the actuator's late tick only.
  std::vector<int64_t> late;
  uint64_t flagged = 0, gap = 0;
  for (size_t i = 1; i < measurements.size(); ++i) {
    const auto& m = measurements[i].msg;
    flagged += m.prev_deadline_miss;
    if (m.prev_deadline_miss && on_time.count(m.k - 1) && m.k - 1 >= first_after) {
      lost.insert(m.k - 1);
      continue;
    }
    const bool in_gap = measurements[i].at > killed && m.k - 1 < first_after;
    if (!in_gap && m.prev_deadline_miss != !on_time.count(m.k - 1)) {
      late.push_back(m.k - 1);
      continue;
    }
    EXPECT_EQ(m.prev_deadline_miss, !on_time.count(m.k - 1)) << "step k = " << m.k - 1;
    if (m.prev_deadline_miss && measurements[i].at > killed) ++gap;
    if (m.prev_deadline_miss) {
      const auto& prev = measurements[i - 1].msg;
      if (!prev.u_prev.empty())
        EXPECT_EQ(m.u_prev, prev.u_prev) << "a missed step holds the previous input";
    }
  }
  if (!lost.empty()) {
    EXPECT_EQ(*lost.begin(), first_after) << "a value lost after the new actuator's first";
    EXPECT_EQ(static_cast<size_t>(*lost.rbegin() - *lost.begin() + 1), lost.size())
        << "the lost values are not in a row";
    EXPECT_LE(lost.size(), 10u) << "the plant took more than 10 periods to connect";
  }
  EXPECT_LE(late.size(), ncs_test::lateAllowance(measurements.size()))
      << "late instants outside the gap, the first at k = " << late.front();
  EXPECT_EQ(measurements.back().msg.deadline_misses, flagged) << "the plant's count";
  EXPECT_GE(gap, 20u) << "the actuator was away for 25 periods";
  // Before the kill and after the restart the actuator applied what its buffer held.
  std::vector<ncs_test::Received<AppliedControl>> before, after;
  for (const auto& a : applied) (a.at < killed ? before : after).push_back(a);
  ncs_test::expectAppliedFollowsBuffer(before, rec_->delivered(), horizon_);
  ncs_test::expectAppliedFollowsBuffer(after, rec_->delivered(), horizon_);
  std::printf(
      "actuator restart: the plant held and flagged %lu steps (%lu in the gap, %zu first values "
      "of the new actuator before the plant's link to it, %zu late instants outside the gap)\n",
      static_cast<unsigned long>(flagged), static_cast<unsigned long>(gap), lost.size(),
      late.size());
}

class ProxyRestart : public Lifecycle, public ::testing::WithParamInterface<std::string> {};

TEST_P(ProxyRestart, LoopResumesWithFreshPacketsAndTheGapIsCounted) {
  const std::string proxy = GetParam();
  makeLoop("/lc_" + proxy);
  start(kDefaultOrder, 0.0);
  ASSERT_TRUE(steady()) << "no steady operation; logs in " << ncs_test::logDir();
  const uint64_t session = rec_->sent().back().msg.controller_session;
  killByPid(proxy);
  waitSamples(25);
  const int64_t k_gap = rec_->applied().back().msg.k;
  int64_t s_last = INT64_MIN;
  for (const auto& d : rec_->delivered()) s_last = std::max(s_last, d.msg.source_k);
  const ros::WallTime restart = ros::WallTime::now();
  loop_->start(proxy);
  ASSERT_TRUE(steady(50, 15.0, [&](const AppliedControl& a) { return a.k > k_gap; }))
      << "the loop did not resume after the restart of " << proxy;
  const auto counters = finish();

  // The gap: the last packet before it played out, then held; fresh packets after the restart.
  const int held = expectPlayOutThenHold(session, s_last);
  EXPECT_GE(held, 25 - horizon_ - 5);
  std::printf("%s restart: s* = %ld played out, then %d samples held until fresh packets came\n",
              proxy.c_str(), static_cast<long>(s_last), held);
  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(rec_->applied(), rec_->delivered(), horizon_);
  ncs_test::expectActuatorCounters(counters, rec_->applied(), rec_->delivered(), unrecorded);
  ncs_test::expectProxyConserves(rec_->countersAfter(proxy, restart, 3.0), proxy);
}

INSTANTIATE_TEST_SUITE_P(Proxies, ProxyRestart,
                         ::testing::Values("proxy_control", "proxy_measurement"));

class StartOrder : public Lifecycle,
                   public ::testing::WithParamInterface<std::vector<std::string>> {};

TEST_P(StartOrder, LoopReachesSteadyOperation) {
  static int run = 0;
  makeLoop("/lc_order" + std::to_string(++run));
  start(GetParam(), 0.7);
  const ros::WallTime all_started = ros::WallTime::now();
  ASSERT_TRUE(steady(50, 25.0)) << "no steady operation; logs in " << ncs_test::logDir();
  std::printf("start order %s..%s: 50 admissible samples %.2f s after the last start\n",
              GetParam().front().c_str(), GetParam().back().c_str(),
              (ros::WallTime::now() - all_started).toSec());
  EXPECT_TRUE(allUp()) << "a node died or is not the one started";
  const auto counters = finish();
  const uint64_t unrecorded =

      ncs_test::expectAppliedFollowsBuffer(rec_->applied(), rec_->delivered(), horizon_);
  ncs_test::expectActuatorCounters(counters, rec_->applied(), rec_->delivered(), unrecorded);
}

INSTANTIATE_TEST_SUITE_P(
    Orders, StartOrder,
    ::testing::Values(
        // the plant first: it waits for its subscribers, then for the rest of the loop
        std::vector<std::string>{"plant", "actuator", "proxy_measurement", "controller",
                                 "proxy_control"},
        // the actuator before the controller, the plant in the middle
        std::vector<std::string>{"actuator", "proxy_control", "plant", "proxy_measurement",
                                 "controller"},
        // the controller before the plant, the actuator last
        std::vector<std::string>{"controller", "proxy_measurement", "proxy_control", "plant",
                                 "actuator"}));

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  return ncs_test::runLoopTests(argc, argv, "test_lifecycle");
}
