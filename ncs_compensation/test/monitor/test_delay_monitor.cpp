#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/chi_square.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/fit/fit_report.h"
#include "ncs_compensation/fit/markov_fit.h"
#include "ncs_compensation/monitor/delay_monitor.h"
#include "ncs_compensation/monitor/monitor_config.h"

namespace ncs {
namespace {

MarkovChain paperChain() {
  Eigen::MatrixXd P(3, 3);
  P << 0.4, 0.6, 0.0, 0.2, 0.3, 0.5, 0.2, 0.3, 0.5;
  return MarkovChain({1, 2, 3}, P, "paper");
}

// A worse network on the same ages: age 3 becomes sticky.
MarkovChain worseChain() {
  Eigen::MatrixXd P(3, 3);
  P << 0.3, 0.7, 0.0, 0.1, 0.3, 0.6, 0.1, 0.2, 0.7;
  return MarkovChain({1, 2, 3}, P, "worse");
}

DelayMonitorOptions paperOptions() {
  DelayMonitorOptions o;
  o.reference = paperChain();
  return o;
}

TEST(AgeWindow, CountsPairsInsideTheWindowAndCountsEveryDropReason) {
  AgeWindow w({1, 2, 3}, 4);
  // k:   0  1  2  3   5  6  7   8
  // age: 1  2 -1  5   1  2  0   3
  for (auto [k, age] : std::vector<std::pair<int64_t, int64_t>>{{0, 1}, {1, 2}, {2, -1}, {3, 5}})
    w.add(k, age);
  EXPECT_EQ(w.counts()(0, 1), 1.0);  // 1 -> 2; the pairs with -1 are none
  EXPECT_EQ(w.counts().sum(), 1.0);
  EXPECT_EQ(w.counters().no_packet, 1);
  EXPECT_EQ(w.counters().censored, 1);
  EXPECT_FALSE(w.add(3, 1));
  EXPECT_EQ(w.counters().out_of_order, 1);
  w.add(5, 1);  // gap of one sample; evicts k = 0, 1 (window (1, 5]) and the pair 1 -> 2
  EXPECT_EQ(w.counters().gaps, 1);
  EXPECT_EQ(w.counters().missing, 1);
  EXPECT_EQ(w.counts().sum(), 0.0);
  w.add(6, 2);
  w.add(7, 0);  // not a state, below the top
  w.add(8, 3);
  EXPECT_EQ(w.counters().not_a_state, 1);
  EXPECT_EQ(w.counts().sum(), 1.0);
  EXPECT_EQ(w.counts()(0, 1), 1.0);  // 1 -> 2 at k = 5, 6
  EXPECT_EQ(w.firstK(), 5);
  EXPECT_EQ(w.censoredInWindow(), 0);
  EXPECT_THROW(AgeWindow({1, 1}, 4), std::invalid_argument);
  EXPECT_THROW(AgeWindow({1, 2}, 1), std::invalid_argument);
}

// The monitor's closed form is the fit's estimate on the same window (issue 16 item 1).
TEST(ChainEstimate, EqualsTheCeresFitOnTheSameWindow) {
  DelayMonitorOptions o = paperOptions();
  o.window_samples = 1500;
  DelayMonitor monitor(o);
  Rng rng(42);
  const std::vector<int> path = paperChain().samplePath(7000, rng);
  for (size_t k = 0; k < path.size(); ++k) monitor.add(static_cast<int64_t>(k), path[k]);
  const ChainEstimate e = monitor.estimate();

  AgeTally tally(RecordLocation{"window", true});
  for (auto [k, age] : monitor.window().observations()) tally.add(k, age, k);
  MarkovFitOptions fit_options;
  fit_options.states = {1, 2, 3};
  fit_options.structure = ChainStructure::kAge;
  const TransitionStatistics stats = summarize(tally, fit_options);
  const MarkovFitResult fit = fitMarkovChain(stats, fit_options);
  ASSERT_EQ(fit.solver.termination, "CONVERGENCE");
  EXPECT_EQ(stats.oneStepCounts(), monitor.window().counts());
  EXPECT_LE((fit.P - e.P).cwiseAbs().maxCoeff(), 1e-9);
  // The fit's intervals come from a numerical Hessian: equal to its difference accuracy.
  EXPECT_LE((fit.ci_lower - e.ci_lower).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE((fit.ci_upper - e.ci_upper).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE((fit.stationary - e.stationary).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(e.transitions, 1499);
  // ncs fit prints the same horizon advice as the monitor publishes.
  const std::string table =
      fitTable(FitSource{"window", "csv", "age", true}, stats, fit_options, fit);
  EXPECT_NE(table.find(horizonAdviceText(monitor.advice(e))), std::string::npos) << table;
  EXPECT_NE(table.find("smallest H with P(held) <= 0.01: 3"), std::string::npos) << table;
}

TEST(ChainEstimate, UnobservedRowsAndNeverSeenEntriesGetTheFitsIntervals) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, 3);
  C(0, 0) = 5, C(0, 1) = 0;  // row 1: 0 of 5 to age 2
  const ChainEstimate e = estimateAgeChain({1, 2, 3}, C, 0.95);
  EXPECT_EQ(e.P(0, 0), 1.0);
  EXPECT_NEAR(e.ci_upper(0, 1), 1.0 - std::pow(0.025, 1.0 / 5.0), 1e-15);
  EXPECT_EQ(e.unobserved_rows, (std::vector<int64_t>{2, 3}));
  EXPECT_NEAR(e.P(1, 0), 1.0 / 3.0, 1e-15);
  C(0, 2) = 1;  // 1 -> 3 breaks the age structure
  EXPECT_THROW(estimateAgeChain({1, 2, 3}, C, 0.95), std::invalid_argument);
}

TEST(ChangeTest, TheThresholdInvertsTheChiSquareTail) {
  for (double dof : {1.0, 2.0, 4.0, 7.0}) {
    EXPECT_NEAR(chiSquareSurvival(chiSquareThreshold(1e-4, dof), dof), 1e-4, 1e-12);
  }
  EXPECT_NEAR(chiSquareThreshold(0.05, 1.0), 3.841458820694124, 1e-9);
}

TEST(ChangeTest, LikelihoodRatioOfCountsAgainstTheChain) {
  const Eigen::MatrixXd P0 = paperChain().transitionMatrix();
  Eigen::MatrixXd C = 100.0 * P0;  // exactly the expected frequencies: G = 0
  ChangeTest t = likelihoodRatioTest(C, P0, 0.01);
  EXPECT_NEAR(t.statistic, 0.0, 1e-9);
  EXPECT_EQ(t.dof, 1 + 2 + 2);
  EXPECT_FALSE(t.alarm);
  Eigen::MatrixXd C1 = Eigen::MatrixXd::Zero(3, 3);
  C1(0, 0) = 60;  // 60 transitions 1 -> 1, expected 24: G = 2·60·log(60/24), one row, ν = 1
  t = likelihoodRatioTest(C1, P0, 0.01);
  EXPECT_EQ(t.dof, 1);
  EXPECT_NEAR(t.statistic, 2.0 * 60.0 * std::log(60.0 / 24.0), 1e-9);
  EXPECT_TRUE(t.alarm);
  Eigen::MatrixXd impossible = Eigen::MatrixXd::Zero(3, 3);
  impossible(0, 0) = 1, impossible(1, 0) = 3;
  Eigen::MatrixXd P1 = P0;
  P1(1, 0) = 0.0, P1(1, 1) = 0.5;
  t = likelihoodRatioTest(impossible, P1, 0.01);
  EXPECT_EQ(t.impossible, 3);
  EXPECT_TRUE(std::isinf(t.statistic));
  EXPECT_TRUE(t.alarm);
}

TEST(HorizonAdvice, HeldFractionIsTheStationaryMassAboveH) {
  const MarkovChain chain = paperChain();
  const Eigen::VectorXd pi = chain.stationary();
  const HorizonAdvice a = horizonAdvice({1, 2, 3}, pi, false, 0.3);
  ASSERT_EQ(a.table.size(), 10u);
  EXPECT_NEAR(a.table[0].p_held, pi(1) + pi(2), 1e-15);
  EXPECT_NEAR(a.table[1].p_held, pi(2), 1e-15);
  EXPECT_EQ(a.table[2].p_held, 0.0);
  EXPECT_EQ(a.smallest_h, pi(2) <= 0.3 ? 2 : 3);
  const HorizonAdvice censored = horizonAdvice({1, 2, 3}, pi, true, 0.0);
  EXPECT_FALSE(censored.table[2].exact);
  EXPECT_NEAR(censored.table[2].p_held, pi(2), 1e-15);
  EXPECT_EQ(censored.smallest_h, -1);
}

// The advice against the held fraction of simulated runs (r_k > H), within a 4-sigma band of the
// mean over independent runs (each run's fraction is one draw, so the runs are independent).
TEST(HorizonAdvice, MatchesTheHeldFractionOfSimulatedRuns) {
  const MarkovChain chain = worseChain();
  const HorizonAdvice a = horizonAdvice({1, 2, 3}, chain.stationary(), false, 0.01);
  for (int h : {1, 2}) {
    const double p = a.table[static_cast<size_t>(h - 1)].p_held;
    std::vector<double> fractions;
    for (uint64_t seed = 1; seed <= 40; ++seed) {
      Rng rng(seed);
      const std::vector<int> path = chain.samplePath(5000, rng);
      int64_t held = 0;
      for (int r : path) held += r > h;
      fractions.push_back(static_cast<double>(held) / static_cast<double>(path.size()));
    }
    double mean = 0.0, var = 0.0;
    for (double f : fractions) mean += f / fractions.size();
    for (double f : fractions) var += (f - mean) * (f - mean) / (fractions.size() - 1);
    EXPECT_NEAR(mean, p, 4.0 * std::sqrt(var / fractions.size())) << "H = " << h;
  }
}

TEST(DelayMonitor, DetectsASwitchAndRarelyAlarmsWithoutOne) {
  DelayMonitorOptions o = paperOptions();
  const MonitorRunResult quiet = simulateMonitor(o, paperChain(), paperChain(), 1 << 30, 72000, 3);
  EXPECT_GT(quiet.tests, 3000);
  EXPECT_LE(quiet.alarms_before_switch, 20);  // expected 1 in these 10 h
  const MonitorRunResult change = simulateMonitor(o, paperChain(), worseChain(), 3000, 9000, 3);
  ASSERT_TRUE(change.first_alarm_after_switch.has_value());
  EXPECT_LT(*change.first_alarm_after_switch - 3000, o.window_samples);
  EXPECT_EQ(change.alarms_before_switch, 0);
}

TEST(DelayMonitor, RefusesOptionsWithTheKeyAndTheRule) {
  DelayMonitorOptions o = paperOptions();
  o.min_transitions = o.window_samples;
  try {
    DelayMonitor monitor(o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_transitions"), std::string::npos) << e.what();
  }
  o = paperOptions();
  o.false_alarms_per_hour = 1e6;
  EXPECT_THROW(DelayMonitor{o}, ConfigError);
}

TEST(MonitorConfig, ActuatorModeChoosesTheModelledLoopAndRefusesUncompensated) {
  const MarkovChain chain = paperChain();
  auto parse = [&](const std::string& text) {
    return parseMonitorConfig(YamlReader::fromString(text, "delay_monitor"), chain, 0.02);
  };
  EXPECT_EQ(parse("{}").actuator_mode, ActuatorMode::kCompensated);
  EXPECT_EQ(parse("actuator_mode: consistent").actuator_mode, ActuatorMode::kConsistent);
  EXPECT_EQ(parse("actuator_mode: compensated").actuator_mode, ActuatorMode::kCompensated);
  for (const char* bad : {"actuator_mode: uncompensated", "actuator_mode: derived"}) {
    try {
      parse(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("actuator_mode"), std::string::npos) << what;
      EXPECT_NE(what.find("compensated or consistent"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace ncs
