/**
 * @file loop_checks.h
 * @brief Checks shared by the fault tests on what a LoopRecorder received: the actuator applied
 *        exactly what its buffer holds (paper §3.2, §3.3, eq. (9)) and its counters say so.
 */
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "loop_harness.h"

namespace ncs_test {

/// Packets by (plant session, controller session, s), as delivered to the actuator.
inline std::map<PacketKey, Eigen::MatrixXd> packetsByKey(
    const std::vector<Received<ncs_compensation::ControlPacket>>& delivered) {
  std::map<PacketKey, Eigen::MatrixXd> out;
  for (const auto& d : delivered)
    out[PacketKey{d.msg.plant_session, d.msg.controller_session, d.msg.source_k}] =
        packetInputs(d.msg);
  return out;
}

inline Eigen::VectorXd inputsOf(const ncs_compensation::AppliedControl& a) {
  return Eigen::Map<const Eigen::VectorXd>(a.u.data(), static_cast<Eigen::Index>(a.u.size()));
}

/// A fresh sample applied from a packet the test's recorder never got is allowed when no packet
/// of the 10 samples before it was recorded either: the first packets of a publisher that has just
/// come up (proxy_control started or restarted) can reach the actuator before the recorder's own
/// connection to it is up. One in the middle of a recorded stretch is a failure.
constexpr int64_t kRecorderConnectSamples = 10;

/**
 * @brief Every applied sample is what the buffer must give: not held → U(k|s) of a delivered
 *        packet s with 0 ≤ r_k ≤ H; held → the previous value of the plant session repeated (zero
 *        at its start) with r_k > H or no packet yet (§3.3). Within a plant session k rises by one.
 * @return the packets applied that the recorder missed at a publisher's start (printed)
 */
inline uint64_t expectAppliedFollowsBuffer(
    const std::vector<Received<ncs_compensation::AppliedControl>>& applied,
    const std::vector<Received<ncs_compensation::ControlPacket>>& delivered, int horizon) {
  const auto packets = packetsByKey(delivered);
  std::set<int64_t> recorded;
  for (const auto& d : delivered) recorded.insert(d.msg.source_k);
  std::set<int64_t> unrecorded;
  uint64_t session = 0;
  int64_t last_k = 0;
  Eigen::VectorXd last_u;
  int failures = 0;
  auto fail = [&](const ncs_compensation::AppliedControl& a, const std::string& what) {
    if (++failures <= 5)
      ADD_FAILURE() << "applied k = " << a.k << " (s = " << a.source_k << ", age " << a.age
                    << ", held " << int(a.held) << "): " << what;
  };
  for (const auto& r : applied) {
    const auto& a = r.msg;
    const Eigen::VectorXd u = inputsOf(a);
    if (a.plant_session != session) {
      session = a.plant_session;
      last_u = Eigen::VectorXd::Zero(u.size());
    } else if (a.k != last_k + 1) {
      fail(a, "k does not follow " + std::to_string(last_k));
    }
    last_k = a.k;
    if (a.deadline_miss) {  // reported, not applied: the plant kept its previous input
      if (!a.held || u != last_u) fail(a, "a late tick must report the held previous value");
      continue;
    }
    if (a.held) {
      if (a.age >= 0 && a.age <= horizon) fail(a, "held with an admissible age");
      if (u != last_u) fail(a, "held value differs from the last applied one");
    } else {
      const auto it = packets.find(PacketKey{a.plant_session, a.controller_session, a.source_k});
      if (a.age < 0 || a.age > horizon || a.age != a.k - a.source_k) {
        fail(a, "applied with an inadmissible age");
      } else if (it == packets.end()) {
        const auto before = recorded.lower_bound(a.source_k - kRecorderConnectSamples);
        if (before != recorded.end() && *before < a.source_k)
          fail(a, "its packet was never delivered to the actuator");
        else
          unrecorded.insert(a.source_k);
      } else if (u != it->second.col(a.age)) {
        fail(a, "u differs from U(k|s) of its packet");
      }
    }
    last_u = u;
  }
  EXPECT_EQ(failures, 0);
  EXPECT_LE(unrecorded.size(), static_cast<size_t>(kRecorderConnectSamples))
      << "more packets applied without the recorder's copy than a connection's start explains";
  if (!unrecorded.empty()) {
    std::printf(
        "%zu packet(s) applied before the recorder's connection to their publisher "
        "(s = %ld..%ld)\n",
        unrecorded.size(), static_cast<long>(*unrecorded.begin()),
        static_cast<long>(*unrecorded.rbegin()));
  }
  return unrecorded.size();
}

/**
 * @brief When the packets stop coming (controller or a proxy killed, network collapse) the actuator
 *        plays out the last packet s*: U(k|s*) unheld while r_k = k − s* ≤ H, then holds the last
 *        value applied, U(s*+H|s*) unless that tick was late, flagged (§3.3).
 * @return the number of samples held on s*
 */
inline int expectPlayOutThenHold(
    const std::vector<Received<ncs_compensation::AppliedControl>>& applied,
    const std::vector<Received<ncs_compensation::ControlPacket>>& delivered,
    uint64_t controller_session, int64_t s_last, int horizon) {
  const auto packets = packetsByKey(delivered);
  int held = 0, played = 0;
  Eigen::VectorXd last_played;
  for (const auto& r : applied) {
    const auto& a = r.msg;
    // A late tick applies nothing (the plant held): the hold repeats what was applied before it.
    if (a.controller_session != controller_session || a.source_k != s_last || a.deadline_miss)
      continue;
    EXPECT_EQ(a.age, a.k - s_last);
    if (a.age <= horizon) {
      EXPECT_FALSE(a.held) << "k = " << a.k << ": age " << a.age << " <= H must apply U(k|s)";
      const auto it = packets.find(PacketKey{a.plant_session, a.controller_session, s_last});
      if (it != packets.end())
        EXPECT_EQ(inputsOf(a), Eigen::VectorXd(it->second.col(a.age))) << "k = " << a.k;
      last_played = inputsOf(a);
      ++played;
    } else {
      EXPECT_TRUE(a.held) << "k = " << a.k << ": age " << a.age << " > H must hold";
      if (played > 0)
        EXPECT_EQ(inputsOf(a), last_played)
            << "k = " << a.k << ": the hold must repeat the last value";
      ++held;
    }
  }
  EXPECT_GT(played, 0) << "the buffered packet s = " << s_last << " was not played out";
  return held;
}

/// The actuator's counters equal what the applied stream and the delivery order imply.
/// @param unrecorded packets the actuator applied that the recorder missed
///        (expectAppliedFollowsBuffer's result): the accepted counter may exceed the replay's by
///        that many.
inline void expectActuatorCounters(
    const std::map<std::string, uint64_t>& c,
    const std::vector<Received<ncs_compensation::AppliedControl>>& applied,
    const std::vector<Received<ncs_compensation::ControlPacket>>& delivered,
    uint64_t unrecorded = 0) {
  ASSERT_FALSE(c.empty()) << "no actuator counters";
  uint64_t on_time = 0, held = 0, late = 0;
  for (const auto& r : applied) {
    if (r.msg.deadline_miss) {
      ++late;
    } else {
      ++on_time;
      held += r.msg.held;
    }
  }
  EXPECT_EQ(c.at("applied"), on_time);
  EXPECT_EQ(c.at("held"), held);
  EXPECT_EQ(c.at("ticks_late"), late);
  const BufferReplay b = replayBuffer(delivered);
  EXPECT_GE(c.at("accepted"), b.accepted);
  EXPECT_LE(c.at("accepted"), b.accepted + unrecorded);
  EXPECT_EQ(c.at("dropped_duplicate"), b.duplicate);
  // The actuator retires a plant session when the new one's first measurement arrives, the replay
  // when its first packet does: an old packet in between is stale there, older here.
  EXPECT_EQ(c.at("dropped_older") + c.at("dropped_stale_session"), b.older + b.stale_session);
  EXPECT_GE(c.at("dropped_stale_session"), b.stale_session);
  if (b.stale_session == 0 && c.at("plant_sessions") <= 1)
    EXPECT_EQ(c.at("dropped_older"), b.older);
  EXPECT_EQ(c.at("dropped_malformed"), 0u);
  EXPECT_EQ(c.at("dropped_future"), 0u);
}

/// The proxy's counters conserve every packet: arrived + duplicated = released + dropped + in
/// flight.
inline void expectProxyConserves(const std::map<std::string, uint64_t>& c,
                                 const std::string& proxy) {
  ASSERT_FALSE(c.empty()) << "no counters from " << proxy;
  const uint64_t dropped = c.at("lost_bernoulli") + c.at("lost_burst") + c.at("lost_trace") +
                           c.at("lost_trace_end") + c.at("rejected");
  EXPECT_EQ(c.at("arrived") + c.at("duplicated"), c.at("released") + dropped + c.at("in_flight"))
      << proxy;
}

/**
 * @brief Waits until the last @p n applied samples are all admissible (not held, 0 ≤ r_k ≤ H, not
 *        late) and satisfy @p also; false after @p timeout_s.
 */
inline bool waitSteady(
    const LoopRecorder& rec, size_t n, int horizon, double timeout_s,
    const std::function<bool(const ncs_compensation::AppliedControl&)>& also =
        [](const ncs_compensation::AppliedControl&) { return true; }) {
  return LoopRecorder::waitFor(
      [&] {
        const auto a = rec.applied();
        if (a.size() < n) return false;
        for (size_t i = a.size() - n; i < a.size(); ++i) {
          const auto& m = a[i].msg;
          if (m.held || m.deadline_miss || m.age < 0 || m.age > horizon || !also(m)) return false;
        }
        return true;
      },
      timeout_s);
}

}  // namespace ncs_test
