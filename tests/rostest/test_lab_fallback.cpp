// The actuator's fallbacks around the example cart-pole (docs/lab.md "When things fail"), in
// lab_loop.test's run (test_lab_loop's binary): two loops at once, each with a cart-pole of its
// own, the controller killed in both 1 s after the start and the pole pushed (3 N for 0.1 s) 3 s
// after the first command, during the fallback. Checked: local_feedback (u = −K_fb x(k) on the
// plant host) keeps the pole up (|phi| < 0.3 rad for 10 s after the kill), safe_command (u = 0)
// loses it (|phi| beyond pi/2); then the safe loop's plant goes and with it the command topic's
// subscriber: the actuator's diagnostics are ERROR within 1.5 s and the loss is counted; last,
// the local loop's actuator is shut down as `rosnode kill` does it (its XML-RPC `shutdown`): the
// last message on its command topic is the safe command.
#include <cmath>
#include <cstdio>

#include "loop_fixture.h"
#include "status_recorder.h"

namespace ncs {
namespace {

using AppliedMsg = ncs_compensation::AppliedControl;
using ncs_test::LoopNodes;
using ncs_test::LoopRecorder;
using ncs_test::Received;

const std::vector<std::string> kLabOrder = {"proxy_measurement", "proxy_control", "controller",
                                            "actuator",          "cartpole",      "sensor"};
constexpr int64_t kKillK = 16;        // the controller is killed at this instant (1 s after k = -4)
constexpr double kWatchS = 10.0;      // the pole is watched this long after the kill
constexpr double kMaxAngleRad = 0.3;  // "stays up"

/// One lab loop of the case: its recorder first (nothing missed), then its nodes.
struct Loop {
  Loop(const std::string& ns, const std::string& overlay)
      : rec(ns), nodes(ns, overlay, ncs_test::logDir()) {}
  LoopRecorder rec;
  LoopNodes nodes;
};

bool waitForK(const LoopRecorder& rec, int64_t k, double timeout_s) {
  return LoopRecorder::waitFor(
      [&] {
        const auto m = rec.measurements();
        return !m.empty() && m.back().msg.k >= k;
      },
      timeout_s);
}

/// The first applied value of a fallback received after @p after (null when none).
std::optional<Received<AppliedMsg>> firstFallback(const LoopRecorder& rec,
                                                  const ros::WallTime& after) {
  for (const auto& a : rec.applied())
    if (a.at > after && a.msg.fallback != AppliedMsg::FALLBACK_NONE) return a;
  return std::nullopt;
}

/// max |phi| of the measurements received in [from, to], and how many there were.
std::pair<double, int> maxAngle(const LoopRecorder& rec, const ros::WallTime& from,
                                const ros::WallTime& to) {
  double max_angle = 0;
  int samples = 0;
  for (const auto& m : rec.measurements()) {
    if (m.at < from || m.at > to) continue;
    max_angle = std::max(max_angle, std::abs(m.msg.x[1]));
    ++samples;
  }
  return {max_angle, samples};
}

/// What `rosnode kill` does: the node's XML-RPC `shutdown` with a reason; false when unreachable.
bool requestShutdown(const std::string& node) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = node;
  if (!ros::master::execute("lookupNode", request, response, payload, false)) return false;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return false;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue args, result;
  args[0] = ros::this_node::getName();
  args[1] = std::string("test_lab_fallback: rosnode kill");
  return client.execute("shutdown", args, result) && !client.isFault();
}

class LabFallback : public ncs_test::LoopFixture {};

TEST_F(LabFallback, ControllerKilledLocalFeedbackHoldsThePoleSafeCommandLosesIt) {
  Loop local("/lab_fb_local", "fallback_local"), safe("/lab_fb_safe", "fallback_safe");
  ncs_test::CommandRecorder local_commands("/lab_fb_local");
  ncs_test::StatusRecorder safe_status("lab_fb_safe/actuator: loop");
  for (Loop* loop : {&local, &safe})
    for (const auto& node : kLabOrder) loop->nodes.start(node);
  std::map<const Loop*, ros::WallTime> killed;
  for (Loop* loop : {&local, &safe}) {
    ASSERT_TRUE(waitForK(loop->rec, kKillK, 30.0))
        << loop->nodes.ns() << ": no measurements; logs in " << ncs_test::logDir();
    loop->nodes.signal("controller", SIGKILL);
    killed[loop] = ros::WallTime::now();
  }
  // Both fallbacks engage after hold_timeout_s plus the H predictions the buffer plays out.
  std::map<const Loop*, Received<AppliedMsg>> engaged;
  for (Loop* loop : {&local, &safe}) {
    std::optional<Received<AppliedMsg>> first;
    ASSERT_TRUE(LoopRecorder::waitFor(
        [&] { return (first = firstFallback(loop->rec, killed[loop])).has_value(); }, 5.0))
        << loop->nodes.ns() << ": no fallback after the controller was killed";
    engaged[loop] = *first;
  }
  // (hold_last when x(k) of that very instant came late; the local feedback instants are counted
  // below)
  EXPECT_TRUE(engaged[&local].msg.fallback == AppliedMsg::FALLBACK_LOCAL_FEEDBACK ||
              engaged[&local].msg.fallback == AppliedMsg::FALLBACK_HOLD_LAST)
      << static_cast<int>(engaged[&local].msg.fallback);
  EXPECT_EQ(engaged[&safe].msg.fallback, AppliedMsg::FALLBACK_SAFE_COMMAND);
  EXPECT_TRUE(engaged[&safe].msg.safe_state);
  ros::WallDuration((killed[&local] + ros::WallDuration(kWatchS)) - ros::WallTime::now()).sleep();

  // local_feedback: the pole stays up through the push, every instant computed from x(k).
  const auto [local_max, local_samples] =
      maxAngle(local.rec, killed[&local], killed[&local] + ros::WallDuration(kWatchS));
  EXPECT_GE(local_samples, static_cast<int>(0.95 * kWatchS / period_s_)) << "samples missing";
  EXPECT_LT(local_max, kMaxAngleRad) << "local_feedback keeps the pole up";
  EXPECT_GT(local_max, 0.01) << "the push came during the fallback";
  int local_instants = 0, not_local = 0;
  std::map<int64_t, ros::Time> t_k;  // the sample instants, from the sensor's stamps
  for (const auto& m : local.rec.measurements()) t_k[m.msg.k] = m.msg.sample_stamp;
  double lag_sum_s = 0, lag_max_s = 0;  // output of u = -K_fb x(k) after t_k
  int lags = 0;
  for (const auto& a : local.rec.applied()) {
    if (a.msg.k <= engaged[&local].msg.k || a.msg.deadline_miss) continue;
    ++local_instants;
    not_local += a.msg.fallback != AppliedMsg::FALLBACK_LOCAL_FEEDBACK;
    if (a.msg.fallback != AppliedMsg::FALLBACK_LOCAL_FEEDBACK || !t_k.count(a.msg.k)) continue;
    const double lag_s = (a.msg.header.stamp - t_k[a.msg.k]).toSec();
    lag_sum_s += lag_s;
    lag_max_s = std::max(lag_max_s, lag_s);
    ++lags;
  }
  EXPECT_GE(local_instants, static_cast<int>(0.9 * (kWatchS - 1.0) / period_s_));
  EXPECT_LE(not_local, local_instants / 20) << "instants without x(k) in time (at most 5 %)";

  // safe_command: the pole falls.
  double fell_after_kill_s = -1, fell_after_push_s = -1;
  for (const auto& m : safe.rec.measurements()) {
    if (m.at > killed[&safe] && std::abs(m.msg.x[1]) > M_PI / 2) {
      fell_after_kill_s = (m.at - killed[&safe]).toSec();
      // The cart-pole pushes disturbance_after_s (3 s) after its first command, the actuator's
      // first output (received here at about the same time).
      const ros::WallTime push = safe.rec.applied().front().at + ros::WallDuration(3.0);
      fell_after_push_s = (m.at - push).toSec();
      break;
    }
  }
  EXPECT_GT(fell_after_kill_s, 0) << "safe_command (u = 0) loses the unstable pole";

  // The safe loop's plant goes, and with it the command topic's only subscriber.
  safe.nodes.signal("cartpole", SIGKILL);
  const ros::WallTime gone = ros::WallTime::now();
  std::optional<Received<diagnostic_msgs::DiagnosticStatus>> error;
  LoopRecorder::waitFor(
      [&] {
        for (const auto& s : safe_status.statuses())
          if (s.at > gone && s.msg.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
              s.msg.message.find("command topic") != std::string::npos) {
            error = s;
            return true;
          }
        return false;
      },
      5.0);
  ASSERT_TRUE(error.has_value()) << "no ERROR after the command topic lost its subscriber";
  const double error_after_s = (error->at - gone).toSec();
  EXPECT_LE(error_after_s, 1.5);
  const auto safe_counters = safe.rec.countersAfter("actuator", error->at, 3.0);
  ASSERT_TRUE(safe_counters.count("command_subscriber_lost"));
  EXPECT_EQ(safe_counters.at("command_subscriber_lost"), 1u);

  // `rosnode kill` of the local loop's actuator while it outputs local feedback: its stop path
  // runs (exit code 0), and the last command is the safe command.
  const auto before = local_commands.commands();
  ASSERT_FALSE(before.empty());
  const double last_feedback = before.back().msg.data.at(0);
  ASSERT_TRUE(requestShutdown(local.nodes.name("actuator")));
  EXPECT_EQ(local.nodes.waitExit("actuator", 5.0), 0)
      << "the actuator's stop on its XML-RPC shutdown (-1: still running)";
  ros::WallDuration(0.3).sleep();  // the last message's way to this process
  const auto after = local_commands.commands();
  ASSERT_GT(after.size(), before.size()) << "no command after the shutdown request";
  EXPECT_EQ(after.back().msg.data, std::vector<double>{0.0}) << "the safe command comes last";
  EXPECT_NE(last_feedback, 0.0) << "the local feedback before it was not the safe command";

  const auto local_counters = local.rec.countersAfter("sensor", ros::WallTime::now(), 3.0);
  std::printf(
      "fallback: controller kill to first fallback value %.3f s (local_feedback), %.3f s "
      "(safe_command); local_feedback max |phi| %.3f rad over %.0f s (%d samples, %d of %d "
      "instants without x(k) in time), output %.2f ms (mean) / %.2f ms (max) after t_k; "
      "safe_command: the pole fell %.2f s after the kill, %.2f s after the push; command "
      "subscriber gone to ERROR %.2f s; sensor stale_input %lu\n",
      (engaged[&local].at - killed[&local]).toSec(), (engaged[&safe].at - killed[&safe]).toSec(),
      local_max, kWatchS, local_samples, not_local, local_instants,
      lags ? 1e3 * lag_sum_s / lags : -1.0, 1e3 * lag_max_s, fell_after_kill_s, fell_after_push_s,
      error_after_s,
      static_cast<unsigned long>(
          local_counters.count("stale_input") ? local_counters.at("stale_input") : 0));
  RecordProperty("local_feedback_max_angle_rad", std::to_string(local_max));
  RecordProperty("command_subscriber_error_s", std::to_string(error_after_s));
}

}  // namespace
}  // namespace ncs
