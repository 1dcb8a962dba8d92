// The lab loop (docs/lab.md "Your own plant"): the example cart-pole, a plain ROS node on
// sensor_msgs/std_msgs, closed through sensor_node, the delay proxies, the controller and the
// actuator's `command`. Each case runs a loop of its own in its own namespace, nodes started and
// killed by pid (loop_harness.h). Checked: the sensor's stamps on the grid, stale input refused
// (never a made-up state), u_prev = the actuator's value, the compensated loop regulating after a
// push where the uncompensated one does worse on the same ages, at T = 60 ms with a faster gain the
// compensated loop losing the pole where the consistent one holds it, the safe command after a
// controller kill and the recovery, the safe command as the last command when the actuator stops
// (SIGINT), and bad configurations refused or counted. The fallbacks: test_lab_fallback.cpp.
#include <std_msgs/Float64MultiArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "loop_fixture.h"
#include "ncs_compensation/estimation/nis_monitor.h"

namespace ncs {
namespace {

using ncs_test::LoopRecorder;

const std::vector<std::string> kLabOrder = {"proxy_measurement", "proxy_control", "controller",
                                            "actuator",          "cartpole",      "sensor"};

class LabLoop : public ncs_test::LoopFixture {
 protected:
  /// Waits for a measurement with k >= @p k.
  bool waitForK(int64_t k, double timeout_s) {
    return LoopRecorder::waitFor(
        [&] {
          const auto m = rec_->measurements();
          return !m.empty() && m.back().msg.k >= k;
        },
        timeout_s);
  }
  /// Waits for @p node to exit; its exit code, or -1 when it still runs after @p timeout_s.
  int exitCode(const std::string& node, double timeout_s) {
    return loop_->waitExit(node, timeout_s);
  }
};

struct Regulation {
  double iae = 0;        ///< sum over k = 0..N-1 of |phi(k) - 0|, rad (the set-point is upright)
  double max_angle = 0;  ///< max |phi|, rad
  int samples = 0;
  std::vector<int64_t> ages;  ///< the actuator's applied age per k >= 0
};

Regulation regulation(const LoopRecorder& rec, int64_t steps) {
  Regulation r;
  for (const auto& m : rec.measurements()) {
    if (m.msg.k < 0 || m.msg.k >= steps) continue;
    r.iae += std::abs(m.msg.x[1]);
    r.max_angle = std::max(r.max_angle, std::abs(m.msg.x[1]));
    ++r.samples;
  }
  for (const auto& a : rec.applied())
    if (a.msg.k >= 0 && a.msg.k < steps) r.ages.push_back(a.msg.age);
  return r;
}

TEST_F(LabLoop, SensorStampsOnTheGridReportsUPrevAndRefusesStaleInput) {
  makeLoop("/lab_grid");
  start(kLabOrder, 0.0);
  ASSERT_TRUE(waitForK(10, 20.0)) << "no measurements; logs in " << ncs_test::logDir();
  const auto before = rec_->measurements();
  const auto& first = before.front().msg;
  EXPECT_EQ(first.k, -scenario_.warmup_steps);
  for (size_t i = 0; i < before.size(); ++i) {
    const auto& m = before[i].msg;
    EXPECT_EQ(m.k, first.k + static_cast<int64_t>(i)) << "a sample is missing";
    const double off_grid = (m.sample_stamp - first.sample_stamp).toSec() -
                            static_cast<double>(m.k - first.k) * period_s_;
    EXPECT_LT(std::abs(off_grid), 1e-6) << "k = " << m.k;
    EXPECT_EQ(m.x.size(), 4u);
  }
  // u_prev of k is exactly what the actuator output for k − 1.
  int compared = 0;
  for (const auto& m : before) {
    for (const auto& a : rec_->applied()) {
      if (a.msg.k == m.msg.k - 1 && a.msg.plant_session == m.msg.plant_session &&
          !m.msg.prev_deadline_miss) {
        ASSERT_EQ(m.msg.u_prev.size(), 1u);
        EXPECT_EQ(m.msg.u_prev[0], a.msg.u[0]) << "k = " << m.msg.k;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 5);

  // The plant stops publishing: no measurement at all (never the last state again), counted.
  loop_->signal("cartpole", SIGKILL);
  const ros::WallTime killed = ros::WallTime::now();
  ros::WallDuration(1.0).sleep();
  int after_kill = 0;
  for (const auto& m : rec_->measurements())
    if (m.at > killed + ros::WallDuration(0.1)) ++after_kill;
  EXPECT_EQ(after_kill, 0) << "a measurement without a fresh input";
  const auto stale = rec_->countersAfter("sensor", ros::WallTime::now(), 3.0);
  ASSERT_FALSE(stale.empty());
  EXPECT_GE(stale.at("stale_input"), 10u) << "1 s at T = 50 ms";
  const auto actuator = rec_->countersAfter("actuator", ros::WallTime::now(), 3.0);
  ASSERT_FALSE(actuator.empty());
  EXPECT_EQ(actuator.at("safe_state_plant_silent"), 1u)
      << "the safe command once the plant's samples stop";

  // It comes back: samples resume on the same grid.
  loop_->start("cartpole");
  const int64_t k_gap = rec_->measurements().back().msg.k;
  ASSERT_TRUE(waitForK(k_gap + 5, 10.0)) << "no measurements after the plant's restart";
  const auto last = rec_->measurements().back().msg;  // a copy: measurements() returns by value
  const double off_grid = (last.sample_stamp - first.sample_stamp).toSec() -
                          static_cast<double>(last.k - first.k) * period_s_;
  EXPECT_LT(std::abs(off_grid), 1e-6);
  EXPECT_GT(last.k, k_gap + 10) << "the instants without input were skipped, not filled";
  std::printf(
      "grid: %zu samples before the plant stopped, %lu stale instants, resumed at k = %ld\n",
      before.size(), static_cast<unsigned long>(stale.at("stale_input")),
      static_cast<long>(last.k));
}

TEST_F(LabLoop, CompensatedRegulatesAfterAPushUncompensatedDoesWorseOnTheSameAges) {
  const int64_t steps = scenario_.steps;
  std::map<std::string, Regulation> runs;
  std::map<std::string, uint64_t> free_counters;
  for (const std::string variant : {"delay_free", "compensated", "uncompensated"}) {
    makeLoop("/lab_" + variant, variant == "compensated" ? "params" : variant);
    start(kLabOrder, 0.0);
    ASSERT_TRUE(waitForK(steps, 30.0))
        << variant << ": the run did not complete; logs in " << ncs_test::logDir();
    runs[variant] = regulation(*rec_, steps);
    if (variant == "delay_free")
      free_counters = rec_->countersAfter("actuator", ros::WallTime::now(), 3.0);
    loop_->stopAll();
  }
  const Regulation &free = runs["delay_free"], &comp = runs["compensated"],
                   &unc = runs["uncompensated"];
  for (const auto& r : runs) EXPECT_EQ(r.second.samples, steps) << r.first << ": samples missing";
  EXPECT_EQ(comp.ages, unc.ages) << "the two loops must see the same ages (seeded proxy)";
  EXPECT_LT(comp.max_angle, 0.3) << "the compensated loop keeps the pole up";
  EXPECT_GT(unc.iae, 1.5 * comp.iae) << "the uncompensated loop must do measurably worse";
  const double mean_us =
      free_counters.count("arrival_delay_mean_us") ? free_counters.at("arrival_delay_mean_us") : -1;
  const double max_us =
      free_counters.count("arrival_delay_max_us") ? free_counters.at("arrival_delay_max_us") : -1;
  std::printf(
      "IAE(phi) delay-free %.4f, compensated %.4f (%.2f x), uncompensated %.4f (%.2f x); max |phi| "
      "%.3f, "
      "%.3f, %.3f rad; delay-free loop's computation + transport delay mean %.0f us, max %.0f us\n",
      free.iae, comp.iae, comp.iae / free.iae, unc.iae, unc.iae / free.iae, free.max_angle,
      comp.max_angle, unc.max_angle, mean_us, max_us);
  RecordProperty("iae_compensated_over_delay_free", std::to_string(comp.iae / free.iae));
  RecordProperty("iae_uncompensated_over_delay_free", std::to_string(unc.iae / free.iae));
}

// The faster gain at T = 60 ms (tests/rostest/config/cartpole_t60_scenario.yaml, loaded in each
// case's namespace): after the push the paper's compensation loses the pole (measured: it spins,
// max |phi| 12.2 rad), the consistent actuator on the same ages holds it (measured 0.116 rad);
// the assertions' margins are factors of 7 and 2.5 (docs/lab.md).
TEST_F(LabLoop, AtSixtyMillisecondsCompensatedLosesThePoleConsistentHoldsIt) {
  std::map<std::string, Regulation> runs;
  std::map<std::string, std::map<int64_t, int64_t>> ages;  // by k: a missed sample shifts no age
  std::map<std::string, uint64_t> consistent_counters;
  int64_t steps = 0;
  for (const std::string variant : {"compensated", "consistent"}) {
    const std::string ns = "/lab_t60_" + variant;
    const Scenario t60 = parseScenario(paramsAsYaml(ros::NodeHandle(ns), "scenario", true));
    ASSERT_DOUBLE_EQ(t60.sampling_period_s, 0.06) << ns << "/scenario";
    steps = t60.steps;
    makeLoop(ns, variant == "compensated" ? "params" : "consistent");
    start(kLabOrder, 0.0);
    ASSERT_TRUE(waitForK(steps, 30.0))
        << variant << ": the run did not complete; logs in " << ncs_test::logDir();
    runs[variant] = regulation(*rec_, steps);
    for (const auto& a : rec_->applied())
      if (a.msg.k >= 0 && a.msg.k < steps && !a.msg.deadline_miss)
        ages[variant][a.msg.k] = a.msg.age;
    if (variant == "consistent")
      consistent_counters = rec_->countersAfter("actuator", ros::WallTime::now(), 3.0);
    loop_->stopAll();
  }
  const Regulation &comp = runs["compensated"], &cons = runs["consistent"];
  // A loaded machine can miss a sample or a tick (the sensor and the actuator count them); the
  // verdict needs the run, not every instant of it.
  for (const auto& r : runs)
    EXPECT_GE(r.second.samples, steps - 5) << r.first << ": samples missing";
  int same = 0, compared = 0;
  for (const auto& [k, age] : ages["compensated"]) {
    const auto it = ages["consistent"].find(k);
    if (it == ages["consistent"].end()) continue;
    ++compared;
    same += it->second == age;
  }
  EXPECT_GE(compared, steps - 10);
  EXPECT_EQ(same, compared) << "the two loops must see the same ages (seeded proxy)";
  EXPECT_GT(comp.max_angle, M_PI / 2) << "the paper's compensation loses the pole at T = 60 ms";
  EXPECT_LT(cons.max_angle, 0.3) << "the consistent actuator keeps the pole up";
  ASSERT_TRUE(consistent_counters.count("unknown_inputs")) << "the counter is published";
  std::printf(
      "T = 60 ms: max |phi| compensated %.3f rad, consistent %.3f rad (IAE %.4f, %.4f); "
      "consistent unknown_inputs %lu\n",
      comp.max_angle, cons.max_angle, comp.iae, cons.iae,
      static_cast<unsigned long>(consistent_counters["unknown_inputs"]));
}

TEST_F(LabLoop, ControllerKilledSafeCommandWithinHoldTimeoutThenRecovery) {
  const double hold_timeout_s = 0.5;
  makeLoop("/lab_safe");
  ncs_test::CommandRecorder commands("/lab_safe");
  start(kLabOrder, 0.0);
  ASSERT_TRUE(waitForK(10, 20.0)) << "no measurements; logs in " << ncs_test::logDir();
  loop_->signal("controller", SIGKILL);
  const ros::WallTime killed = ros::WallTime::now();
  ncs_test::Received<ncs_compensation::AppliedControl> safe;
  ASSERT_TRUE(LoopRecorder::waitFor(
      [&] {
        for (const auto& a : rec_->applied())
          if (a.msg.safe_state) {
            safe = a;
            return true;
          }
        return false;
      },
      5.0))
      << "no safe command after the controller was killed";
  ros::Time last_fresh;
  for (const auto& a : rec_->applied())
    if (a.msg.header.stamp < safe.msg.header.stamp && !a.msg.held && a.msg.age >= 0)
      last_fresh = a.msg.header.stamp;
  const double fresh_to_safe_s = (safe.msg.header.stamp - last_fresh).toSec();
  const double kill_to_safe_s = (safe.at - killed).toSec();
  EXPECT_GE(fresh_to_safe_s, hold_timeout_s - 1e-6);
  EXPECT_LE(fresh_to_safe_s, hold_timeout_s + period_s_ + 0.01)
      << "the first tick after the timeout";
  EXPECT_EQ(safe.msg.u[0], 0.0) << "safe_command default zeros";
  // The buffer plays out H instants after the last packet, then holds: the kill-to-safe latency
  // is at most (H + 1) T + hold_timeout_s (+ a period of tick granularity).
  EXPECT_LE(kill_to_safe_s, (horizon_ + 2) * period_s_ + hold_timeout_s + 0.1);

  const ros::WallTime restart = ros::WallTime::now();
  loop_->start("controller");
  ncs_test::Received<ncs_compensation::AppliedControl> recovered;
  ASSERT_TRUE(LoopRecorder::waitFor(
      [&] {
        for (const auto& a : rec_->applied())
          if (a.at > restart && !a.msg.safe_state && !a.msg.held) {
            recovered = a;
            return true;
          }
        return false;
      },
      5.0))
      << "the actuator did not leave the safe state after the controller's restart";
  const auto counters = rec_->countersAfter("actuator", ros::WallTime::now(), 3.0);
  ASSERT_FALSE(counters.empty());
  EXPECT_EQ(counters.at("safe_state_entries"), 1u);
  // SIGINT while it applies fresh packets again: the last command is the safe command
  // (command_on_shutdown, default safe_command zeros).
  const auto running = commands.commands();
  ASSERT_FALSE(running.empty());
  loop_->signal("actuator", SIGINT);
  ros::WallDuration(0.3).sleep();  // the last message's way to this process
  const auto stopped = commands.commands();
  ASSERT_GT(stopped.size(), running.size()) << "no command when the actuator stopped";
  EXPECT_EQ(stopped.back().msg.data, std::vector<double>{0.0}) << "the safe command comes last";
  EXPECT_NE(running.back().msg.data.at(0), 0.0) << "the regulating command before it";
  std::printf(
      "safe stop: last fresh packet to safe command %.3f s (hold_timeout_s %.3f), controller kill "
      "to "
      "safe command %.3f s; restart to first fresh packet applied %.3f s\n",
      fresh_to_safe_s, hold_timeout_s, kill_to_safe_s, (recovered.at - restart).toSec());
  RecordProperty("kill_to_safe_s", std::to_string(kill_to_safe_s));
}

TEST_F(LabLoop, OnlyPositionsMeasuredTheEstimatorHoldsThePole) {
  // The cart-pole publishes no velocities (an empty velocity array); the sensor reads the two
  // positions, runs the scenario's Kalman filter and sends x^(k|k) with all four entries.
  const std::string ns = "/lab_estimator";
  const Scenario s = parseScenario(paramsAsYaml(ros::NodeHandle(ns), "scenario", true));
  ASSERT_TRUE(s.hasEstimator());
  std::mutex mutex;
  std::vector<std::vector<double>> innovations;
  ros::NodeHandle nh;
  const ros::Subscriber sub = nh.subscribe<std_msgs::Float64MultiArray>(
      ns + "/sensor/innovation", 1000, [&](const std_msgs::Float64MultiArray::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        innovations.push_back(m->data);
      });
  makeLoop(ns, "estimator");
  start(kLabOrder, 0.0);
  ASSERT_TRUE(waitForK(s.steps, 30.0))
      << "the run did not complete; logs in " << ncs_test::logDir();
  const Regulation r = regulation(*rec_, s.steps);
  const auto counters = rec_->countersAfter("sensor", ros::WallTime::now(), 3.0);
  loop_->stopAll();
  EXPECT_GE(r.samples, s.steps - 5) << "samples missing";
  for (const auto& m : rec_->measurements()) EXPECT_EQ(m.msg.x.size(), 4u) << "k = " << m.msg.k;
  EXPECT_LT(r.max_angle, 0.3) << "the compensated loop with the estimator keeps the pole up";
  ASSERT_FALSE(counters.empty());
  EXPECT_EQ(counters.at("input_dropped_wrong_count"), 0u) << "empty velocity arrays are fine";
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_GE(innovations.size(), static_cast<size_t>(s.steps)) << "one per measured sample";
  double max_nu = 0.0, nis_sum = 0.0;
  // The sensor's test, by disjoint windows of ~nis_window = 20 updates.
  NisMonitor nis(2, 20, "test");
  int windows = 0, in_band = 0;
  for (const auto& d : innovations) {
    ASSERT_EQ(d.size(), 3u) << "p = 2 innovations, then the NIS";
    EXPECT_TRUE(std::isfinite(d[2]) && d[2] >= 0.0);
    max_nu = std::max({max_nu, std::abs(d[0]), std::abs(d[1])});
    nis_sum += d[2];
    nis.add(d[2]);
    if (nis.full() && ++windows > 0 && nis.inBand()) ++in_band;
  }
  EXPECT_LT(max_nu, 0.05) << "the prediction x^(k|k-1) stays within 5 cm / 0.05 rad of y(k)";
  // With the noise the filter assumes, most windows' NIS mean lies in its band (the push and the
  // nonlinearity are not in the filter's model).
  EXPECT_GE(2 * in_band, windows) << in_band << " of " << windows << " windows in the band";
  std::printf(
      "estimator: max |phi^| %.3f rad, IAE %.4f, max |innovation| %.4f, %zu updates, NIS mean "
      "%.3f (p = 2), %d of %d sliding windows of 20 in the 99 %% band [%.3f, %.3f]\n",
      r.max_angle, r.iae, max_nu, innovations.size(),
      nis_sum / static_cast<double>(innovations.size()), in_band, windows, nis.lower(),
      nis.upper());
}

TEST_F(LabLoop, BadConfigurationsAreRefusedOrCounted) {
  // Wrong entry count: refused at start (exit code 3, ConfigError).
  makeLoop("/lab_bad_count", "bad_count");
  loop_->start("sensor");
  EXPECT_EQ(exitCode("sensor", 15.0), 3) << "state with 3 entries for n = 4";
  // A state topic of another type than input_type's: refused.
  makeLoop("/lab_bad_type", "bad_type");
  loop_->start("cartpole");
  ASSERT_TRUE(LoopRecorder::waitFor(
      [&] { return ncs_test::registeredPid(loop_->name("cartpole")) > 0; }, 10.0));
  loop_->start("sensor");
  EXPECT_EQ(exitCode("sensor", 15.0), 3) << "float64_multi_array on a JointState topic";
  loop_->stopAll();
  // A real plant's command with θ > 0 the model does not contain: refused.
  XmlRpc::XmlRpcValue scenario;
  ASSERT_TRUE(ros::param::get("/scenario", scenario));
  scenario["actuator_phase"] = 0.5;
  ros::param::set("/lab_bad_phase/scenario", scenario);
  makeLoop("/lab_bad_phase");
  loop_->start("actuator");
  EXPECT_EQ(exitCode("actuator", 15.0), 3)
      << "output_type float64_multi_array at actuator_phase 0.5";
  // A joint that is not in the message: every input dropped and counted, no measurement, no crash.
  makeLoop("/lab_bad_name", "bad_name");
  loop_->start("cartpole");
  loop_->start("sensor");
  ros::WallDuration(2.0).sleep();
  const auto counters = rec_->countersAfter("sensor", ros::WallTime::now(), 3.0);
  ASSERT_FALSE(counters.empty());
  EXPECT_GT(counters.at("input_dropped_unknown_joint"), 100u) << "JointState at 500 Hz";
  EXPECT_EQ(counters.at("samples"), 0u);
  EXPECT_GT(counters.at("stale_input"), 0u);
  EXPECT_TRUE(rec_->measurements().empty());
  EXPECT_TRUE(loop_->running("sensor") && loop_->running("cartpole"));
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  return ncs_test::runLoopTests(argc, argv, "test_lab_loop");
}
