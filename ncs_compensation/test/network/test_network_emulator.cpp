// Delay, loss, duplication and reordering mechanisms of the network emulator, its release
// semantics and trace replay. Options validation: test_emulator_options.cpp; age model:
// test_age_schedule.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "ncs_compensation/common/chi_square.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/network/network_emulator.h"

namespace ncs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

EmulatorOptions parse(const std::string& yaml) {
  return parseEmulatorOptions(YamlReader::fromString(
      "stream: measurement\nsampling_period_s: 0.05\n" + yaml, "proxy.yaml"));
}

/// Every event of a run: those returned at arrival and those returned by popDue.
struct EmulatorRun {
  std::vector<EmulatorEvent> decided;   ///< one per scheduled copy or dropped packet
  std::vector<EmulatorEvent> released;  ///< in release order
};

/// Packets with source_k = sequence = i arrive every @p dt seconds; releases are popped at each
/// arrival instant and after the last one.
EmulatorRun feed(NetworkEmulator& emulator, int packets, double dt) {
  EmulatorRun run;
  for (int i = 0; i < packets; ++i) {
    const double t = i * dt;
    for (auto& e : emulator.popDue(t)) run.released.push_back(e);
    ArrivingPacket p;
    p.session = 7;
    p.sequence = static_cast<uint64_t>(i);
    p.source_k = i;
    p.t_in_s = t;
    p.sample_stamp_s = t;
    for (auto& e : emulator.onArrival(p)) run.decided.push_back(e);
  }
  for (auto& e : emulator.popDue(kInf)) run.released.push_back(e);
  return run;
}

/// The event of each arrival (duplicate copies left out), in arrival order.
std::vector<EmulatorEvent> originals(const std::vector<EmulatorEvent>& events) {
  std::vector<EmulatorEvent> out;
  for (const auto& e : events) {
    if (e.decision != decision::kDuplicate) out.push_back(e);
  }
  return out;
}

size_t countDecision(const std::vector<EmulatorEvent>& events, const std::string& d) {
  return static_cast<size_t>(std::count_if(
      events.begin(), events.end(), [&](const EmulatorEvent& e) { return e.decision == d; }));
}

/// Binomial tolerance: 4.5 standard deviations of a rate estimated from n draws.
double rateTolerance(double p, double n) {
  return 4.5 * std::sqrt(p * (1.0 - p) / n);
}

TEST(NetworkEmulator, ConstantDelayIsExactAndReleasedByTime) {
  NetworkEmulator emulator(parse("delay: {model: constant, delay_s: 0.123}"));
  ArrivingPacket p;
  p.t_in_s = 10.0;
  const auto events = emulator.onArrival(p);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].decision, decision::kForward);
  EXPECT_EQ(events[0].handle, 1u);
  EXPECT_EQ(events[0].state, -1);
  EXPECT_DOUBLE_EQ(events[0].t_out_s, 10.123);
  EXPECT_EQ(events[0].intended_delay_s, 0.123);  // as drawn, not t_out − t_in
  ASSERT_TRUE(emulator.nextDue().has_value());
  EXPECT_DOUBLE_EQ(*emulator.nextDue(), 10.123);
  EXPECT_TRUE(emulator.popDue(10.12).empty());  // never early
  const auto due = emulator.popDue(10.123);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].handle, 1u);
  EXPECT_TRUE(emulator.popDue(100.0).empty());  // exactly once
  EXPECT_FALSE(emulator.nextDue().has_value());

  const EmulatorRun run = feed(emulator, 200, 0.05);
  ASSERT_EQ(run.released.size(), 200u);
  for (size_t i = 0; i < run.released.size(); ++i) {
    EXPECT_EQ(run.released[i].source_k, static_cast<int64_t>(i));
    EXPECT_DOUBLE_EQ(run.released[i].t_out_s, run.released[i].t_in_s + 0.123);
  }
}

TEST(NetworkEmulator, NoDelayModelReleasesAtArrival) {
  NetworkEmulator emulator(parse(""));
  ArrivingPacket p;
  p.t_in_s = 3.5;
  emulator.onArrival(p);
  EXPECT_EQ(emulator.popDue(3.5).size(), 1u);
}

TEST(NetworkEmulator, IidTableFrequenciesPassChiSquare) {
  NetworkEmulator emulator(
      parse("seed: 11\ndelay: {model: iid, delays_s: [0.01, 0.05, 0.2], "
            "probabilities: [0.5, 0.3, 0.2]}"));
  const EmulatorRun run = feed(emulator, 20000, 0.01);
  const std::vector<double> table = {0.01, 0.05, 0.2};
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(3);
  for (const auto& e : run.decided) {
    ASSERT_GE(e.state, 0);
    ASSERT_LT(e.state, 3);
    EXPECT_NEAR(e.intended_delay_s, table[static_cast<size_t>(e.state)], 1e-9);
    counts(e.state) += 1;
  }
  Eigen::VectorXd p(3), wrong(3);
  p << 0.5, 0.3, 0.2;
  wrong << 0.48, 0.32, 0.2;
  EXPECT_GT(chiSquareGoodnessOfFit(counts, p).p_value, 1e-3) << counts.transpose();
  // The test has power: a 2-point shift of the table is detected.
  EXPECT_LT(chiSquareGoodnessOfFit(counts, wrong).p_value, 1e-3) << counts.transpose();
}

const char* kMarkovYaml =
    "seed: 5\n"
    "delay:\n"
    "  model: markov\n"
    "  states_periods: [0.2, 1.0, 2.5]\n"
    "  transition_matrix: [[0.7, 0.2, 0.1], [0.3, 0.5, 0.2], [0.1, 0.4, 0.5]]\n"
    "  jitter_s: 0.01\n";

TEST(NetworkEmulator, MarkovTransitionsPassChiSquareAndJitterStaysInBounds) {
  const EmulatorOptions options = parse(kMarkovYaml);
  NetworkEmulator emulator(options);
  const EmulatorRun run = feed(emulator, 30000, 0.01);
  std::vector<int> states;
  double max_jitter = 0.0;
  for (const auto& e : run.decided) {
    states.push_back(e.state);
    const double jitter =
        e.intended_delay_s - options.delay.states_periods[static_cast<size_t>(e.state)] * 0.05;
    EXPECT_GE(jitter, -1e-12);
    EXPECT_LT(jitter, 0.01);
    max_jitter = std::max(max_jitter, jitter);
  }
  EXPECT_GT(max_jitter, 0.0099);  // the jitter is really drawn over [0, jitter_s)
  const Eigen::MatrixXd counts = transitionCounts(states, 3);
  const Eigen::MatrixXd& P = options.delay.chain.transitionMatrix();
  const ChiSquareResult fit = chiSquareTransitions(counts, P);
  EXPECT_EQ(fit.dof, 6);
  EXPECT_GT(fit.min_expected, 5.0);
  EXPECT_GT(fit.p_value, 1e-3) << counts;
  Eigen::MatrixXd wrong = P;
  wrong.row(1) << 0.33, 0.47, 0.2;
  EXPECT_LT(chiSquareTransitions(counts, wrong).p_value, 1e-3) << counts;
}

TEST(NetworkEmulator, MarkovStartsInTheInitialStateOrTheStationaryDistribution) {
  NetworkEmulator fixed(parse(std::string(kMarkovYaml) + "  initial_state: 2.5\n"));
  EXPECT_EQ(feed(fixed, 1, 0.01).decided[0].state, 2);
  // First states of many seeds follow the stationary distribution.
  EmulatorOptions options = parse(kMarkovYaml);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(3);
  for (uint64_t seed = 0; seed < 3000; ++seed) {
    options.seed = seed;
    NetworkEmulator e(options);
    counts(feed(e, 1, 0.01).decided[0].state) += 1;
  }
  EXPECT_GT(chiSquareGoodnessOfFit(counts, options.delay.chain.stationary()).p_value, 1e-3)
      << counts.transpose();
}

TEST(NetworkEmulator, BernoulliLossRate) {
  NetworkEmulator emulator(
      parse("seed: 3\ndelay: {model: constant, delay_s: 0.02}\n"
            "loss: {model: bernoulli, probability: 0.2}"));
  const EmulatorRun run = feed(emulator, 20000, 0.01);
  const size_t lost = countDecision(run.decided, decision::kLostBernoulli);
  EXPECT_EQ(emulator.counters().lost_bernoulli, lost);
  EXPECT_NEAR(lost / 20000.0, 0.2, rateTolerance(0.2, 20000));
  EXPECT_EQ(run.released.size(), 20000u - lost);
  for (const auto& e : run.decided) {
    if (e.decision != decision::kLostBernoulli) continue;
    EXPECT_EQ(e.handle, 0u);
    EXPECT_TRUE(std::isnan(e.t_out_s));
    EXPECT_TRUE(std::isnan(e.intended_delay_s));
  }
}

TEST(NetworkEmulator, GilbertElliottBurstsLastOneOverPBadToGood) {
  NetworkEmulator emulator(
      parse("seed: 9\ndelay: {model: constant, delay_s: 0.02}\n"
            "loss: {model: gilbert_elliott, p_good_to_bad: 0.05, p_bad_to_good: 0.25}"));
  const int n = 200000;
  const EmulatorRun run = feed(emulator, n, 0.001);
  std::vector<int> bursts;
  int current = 0;
  for (const auto& e : run.decided) {
    ASSERT_GE(e.loss_state, 0);
    EXPECT_EQ(e.state, e.loss_state);  // constant delay: the state is the loss state
    const bool lost = e.decision == decision::kLostBurst;
    EXPECT_EQ(lost, e.loss_state == 1);  // loss_in_good 0, loss_in_bad 1
    if (lost) {
      ++current;
    } else if (current > 0) {
      bursts.push_back(current);
      current = 0;
    }
  }
  EXPECT_EQ(run.decided.front().loss_state, 0);  // starts good
  double mean = 0.0;
  for (int b : bursts) mean += b;
  mean /= static_cast<double>(bursts.size());
  // Geometric sojourn: mean 1/0.25 = 4, variance (1 − p)/p² = 12.
  EXPECT_NEAR(mean, 4.0, 4.5 * std::sqrt(12.0 / bursts.size())) << bursts.size() << " bursts";
  const double rate = static_cast<double>(emulator.counters().lost_burst) / n;
  EXPECT_NEAR(rate, 0.05 / 0.3, 0.01);  // stationary Pr{bad}
}

TEST(NetworkEmulator, GilbertElliottLosesInTheGoodStateToo) {
  NetworkEmulator emulator(
      parse("seed: 2\nloss: {model: gilbert_elliott, p_good_to_bad: 0.0, "
            "p_bad_to_good: 1.0, loss_in_good: 0.1}"));
  const EmulatorRun run = feed(emulator, 20000, 0.001);
  for (const auto& e : run.decided) EXPECT_EQ(e.loss_state, 0);
  EXPECT_NEAR(emulator.counters().lost_burst / 20000.0, 0.1, rateTolerance(0.1, 20000));
}

/// Offers the released control packets to an actuator buffer in release order.
ActuatorCounters actuatorCounters(const std::vector<EmulatorEvent>& released) {
  ActuatorBuffer buffer(1, 0, ActuatorMode::kCompensated);
  for (const auto& e : released) {
    ControlPacket packet;
    packet.source_k = e.source_k;
    packet.sequence = e.sequence;
    packet.u = Eigen::MatrixXd::Zero(1, 1);
    buffer.accept(packet, std::numeric_limits<int64_t>::max());
  }
  return buffer.counters();
}

TEST(NetworkEmulator, DuplicatesAreExtraCopiesTheActuatorDrops) {
  NetworkEmulator emulator(
      parse("seed: 4\ndelay: {model: constant, delay_s: 0.1}\n"
            "duplication: {probability: 0.3, extra_delay_s: 0.02}"));
  const EmulatorRun run = feed(emulator, 10000, 0.05);
  const auto& c = emulator.counters();
  EXPECT_EQ(countDecision(run.decided, decision::kDuplicate), c.duplicated);
  EXPECT_NEAR(c.duplicated / 10000.0, 0.3, rateTolerance(0.3, 10000));
  EXPECT_EQ(run.released.size(), 10000u + c.duplicated);
  std::map<uint64_t, EmulatorEvent> original;
  std::set<uint64_t> handles;
  for (const auto& e : run.decided) {
    EXPECT_TRUE(handles.insert(e.handle).second) << "handle reused";
    if (e.decision == decision::kForward) {
      original[e.sequence] = e;
      continue;
    }
    ASSERT_EQ(e.decision, decision::kDuplicate);
    const EmulatorEvent& o = original.at(e.sequence);  // the copy follows its original
    EXPECT_EQ(e.session, o.session);
    EXPECT_EQ(e.source_k, o.source_k);
    EXPECT_DOUBLE_EQ(e.t_out_s, o.t_out_s + 0.02);
  }
  const ActuatorCounters a = actuatorCounters(run.released);
  EXPECT_EQ(a.accepted, 10000u);
  EXPECT_EQ(a.dropped[static_cast<size_t>(DropReason::kDuplicate)], c.duplicated);
  EXPECT_EQ(a.droppedTotal(), c.duplicated);
}

TEST(NetworkEmulator, ReorderedPacketsAreOvertaken) {
  NetworkEmulator emulator(
      parse("seed: 6\ndelay: {model: constant, delay_s: 0.1}\n"
            "reordering: {probability: 0.1, extra_delay_s: 0.12}"));
  const EmulatorRun run = feed(emulator, 10000, 0.05);
  const auto& c = emulator.counters();
  EXPECT_EQ(countDecision(run.decided, decision::kReordered), c.reordered);
  EXPECT_NEAR(c.reordered / 10000.0, 0.1, rateTolerance(0.1, 10000));
  std::set<int64_t> reordered;
  for (const auto& e : run.decided) {
    if (e.decision == decision::kReordered) {
      reordered.insert(e.source_k);
      EXPECT_DOUBLE_EQ(e.t_out_s, e.t_in_s + 0.1 + 0.12);
    }
  }
  // Released after a newer packet ⇔ reordered and not followed by two reordered ones (a hold of
  // 0.12 s lets the next two packets, 0.05 s apart, overtake).
  int64_t newest = -1;
  uint64_t overtaken = 0;
  for (const auto& e : run.released) {
    const bool is_overtaken = e.source_k < newest;
    auto overtakes = [&](int64_t s) { return s < 10000 && !reordered.count(s); };
    const bool expected =
        reordered.count(e.source_k) && (overtakes(e.source_k + 1) || overtakes(e.source_k + 2));
    EXPECT_EQ(is_overtaken, expected) << "s = " << e.source_k;
    overtaken += is_overtaken;
    newest = std::max(newest, e.source_k);
  }
  EXPECT_GT(overtaken, 0.95 * c.reordered);
  EXPECT_EQ(actuatorCounters(run.released).dropped[static_cast<size_t>(DropReason::kOlder)],
            overtaken);
}

TEST(NetworkEmulator, ReleasesEveryCopyOnceInTimeOrderAndConservesPackets) {
  NetworkEmulator emulator(
      parse("seed: 8\ndelay: {model: iid, delays_s: [0.0, 0.03, 0.4], "
            "probabilities: [0.3, 0.5, 0.2]}\n"
            "loss: {model: bernoulli, probability: 0.1}\n"
            "duplication: {probability: 0.2, extra_delay_s: 0.0}\n"
            "reordering: {probability: 0.15, extra_delay_s: 0.2}"));
  Rng clock(99);
  std::map<uint64_t, double> scheduled;  // handle → t_out
  std::map<uint64_t, double> in_flight;  // scheduled, not yet released
  std::set<uint64_t> released;
  double t = 0.0, last_release = -kInf;
  auto checkConservation = [&] {
    const EmulatorCounters& c = emulator.counters();
    ASSERT_EQ(c.arrived + c.duplicated, c.released + c.lost() + c.inFlight());
    ASSERT_EQ(c.inFlight(), emulator.pendingCount());
    ASSERT_EQ(c.inFlight(), in_flight.size());
    ASSERT_EQ(c.arrived, c.forwarded + c.lost());
  };
  for (int i = 0; i < 20000; ++i) {
    ArrivingPacket p;
    p.sequence = static_cast<uint64_t>(i);
    p.t_in_s = t;
    for (const auto& e : emulator.onArrival(p)) {
      if (e.handle == 0) continue;
      EXPECT_TRUE(scheduled.emplace(e.handle, e.t_out_s).second) << "handle reused";
      in_flight[e.handle] = e.t_out_s;
    }
    checkConservation();
    const double t_next = t + clock.uniform(0.0, 0.02);
    if (clock.uniform() < 0.3) {  // the node's timer fires between two arrivals
      const double now = clock.uniform(t, t_next);
      const std::optional<double> next = emulator.nextDue();
      const auto due = emulator.popDue(now);
      if (next && *next <= now) {
        ASSERT_FALSE(due.empty());
        EXPECT_EQ(due.front().t_out_s, *next);
      }
      for (const auto& e : due) {
        ASSERT_TRUE(in_flight.count(e.handle)) << "released twice or never scheduled";
        EXPECT_EQ(e.t_out_s, scheduled.at(e.handle));
        EXPECT_LE(e.t_out_s, now);
        EXPECT_GE(e.t_out_s, last_release);
        last_release = e.t_out_s;
        in_flight.erase(e.handle);
        released.insert(e.handle);
      }
      for (const auto& [handle, t_out] : in_flight)
        ASSERT_GT(t_out, now) << "copy " << handle << " held back";
      checkConservation();
    }
    t = t_next;
  }
  for (const auto& e : emulator.popDue(kInf)) {
    EXPECT_TRUE(released.insert(e.handle).second);
    in_flight.erase(e.handle);
  }
  checkConservation();
  EXPECT_EQ(released.size(), scheduled.size());
  EXPECT_EQ(emulator.counters().inFlight(), 0u);
  EXPECT_GT(emulator.counters().duplicated, 0u);
  EXPECT_GT(emulator.counters().lost_bernoulli, 0u);
}

TEST(NetworkEmulator, MechanismsDrawFromSeparateStreams) {
  NetworkEmulator plain(parse(kMarkovYaml));
  NetworkEmulator busy(parse(std::string(kMarkovYaml) +
                             "loss: {model: bernoulli, probability: 0.3}\n"
                             "duplication: {probability: 0.5, extra_delay_s: 0.01}\n"
                             "reordering: {probability: 0.2, extra_delay_s: 0.3}"));
  const auto a = originals(feed(plain, 5000, 0.01).decided);
  const auto b = originals(feed(busy, 5000, 0.01).decided);
  ASSERT_EQ(a.size(), b.size());
  size_t compared = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].state, b[i].state) << i;  // delay states do not depend on the other mechanisms
    if (b[i].decision == decision::kForward) {
      EXPECT_DOUBLE_EQ(a[i].intended_delay_s, b[i].intended_delay_s) << i;
      ++compared;
    } else if (b[i].decision == decision::kReordered) {
      EXPECT_NEAR(b[i].intended_delay_s, a[i].intended_delay_s + 0.3, 1e-12) << i;
    }
  }
  EXPECT_GT(compared, 2000u);
}

TEST(NetworkEmulator, SeedMakesRunsReproducible) {
  const std::string yaml =
      std::string(kMarkovYaml) + "loss: {model: bernoulli, probability: 0.1}\n";
  NetworkEmulator a(parse(yaml)), b(parse(yaml));
  EmulatorOptions other_seed = parse(yaml);
  other_seed.seed = 6;
  NetworkEmulator c(other_seed);
  const auto ra = feed(a, 1000, 0.01).decided, rb = feed(b, 1000, 0.01).decided,
             rc = feed(c, 1000, 0.01).decided;
  bool differs = false;
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].decision, rb[i].decision);
    EXPECT_EQ(ra[i].state, rb[i].state);
    EXPECT_EQ(ra[i].handle, rb[i].handle);
    if (ra[i].handle != 0) {
      EXPECT_EQ(ra[i].t_out_s, rb[i].t_out_s);
    }
    differs = differs || ra[i].state != rc[i].state;
  }
  EXPECT_TRUE(differs);
}

TEST(NetworkEmulator, RejectsANonFiniteArrivalTimeAndCountsIt) {
  NetworkEmulator emulator(parse("delay: {model: constant, delay_s: 0.1}"));
  ArrivingPacket p;
  p.t_in_s = NAN;
  const auto events = emulator.onArrival(p);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].decision, decision::kRejected);
  EXPECT_EQ(emulator.counters().rejected, 1u);
  EXPECT_EQ(emulator.counters().lost(), 1u);
  EXPECT_EQ(emulator.pendingCount(), 0u);
}

// ---- trace replay ----

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

EmulatorOptions traceOptions(const std::string& path, const std::string& at_end) {
  return parse("delay: {model: trace, file: '" + path + "', at_end: " + at_end + "}");
}

TEST(NetworkEmulator, ReplaysACsvTraceUntilItEnds) {
  const std::string path = writeFile("trace_ok.csv",
                                     "# recorded by hand\n"
                                     "k, delay_s, lost\n"
                                     "0, 0.10, 0\n"
                                     "1, 0.25, 0\n"
                                     "\n"
                                     "2, , 1\r\n"
                                     "3, 0.05, 0\n");
  const auto trace = loadDelayTraceCsv(path);
  ASSERT_EQ(trace.size(), 4u);
  EXPECT_TRUE(trace[2].lost);
  NetworkEmulator emulator(traceOptions(path, "error"), trace);
  const EmulatorRun run = feed(emulator, 6, 1.0);
  ASSERT_EQ(run.decided.size(), 6u);
  EXPECT_DOUBLE_EQ(run.decided[0].intended_delay_s, 0.10);
  EXPECT_DOUBLE_EQ(run.decided[1].intended_delay_s, 0.25);
  EXPECT_EQ(run.decided[2].decision, decision::kLostTrace);
  EXPECT_NEAR(run.decided[3].intended_delay_s, 0.05, 1e-12);
  EXPECT_EQ(run.decided[3].state, 3);  // record index
  EXPECT_EQ(run.decided[4].decision, decision::kTraceExhausted);
  EXPECT_EQ(run.decided[5].decision, decision::kTraceExhausted);
  const auto& c = emulator.counters();
  EXPECT_EQ(c.lost_trace, 1u);
  EXPECT_EQ(c.trace_exhausted, 2u);
  EXPECT_EQ(c.lost_trace_end, 2u);
  EXPECT_EQ(c.released, 3u);
  EXPECT_EQ(c.arrived, c.released + c.lost());
}

TEST(NetworkEmulator, WrapsATraceWhenAsked) {
  const std::string path = writeFile("trace_wrap.csv", "delay_s\n0.1\n0.2\n");
  NetworkEmulator emulator(traceOptions(path, "wrap"), loadDelayTraceCsv(path));
  const EmulatorRun run = feed(emulator, 5, 1.0);
  const std::vector<double> expected = {0.1, 0.2, 0.1, 0.2, 0.1};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(run.decided[i].intended_delay_s, expected[i], 1e-12) << i;
  }
  EXPECT_EQ(emulator.counters().trace_wraps, 2u);
  EXPECT_EQ(emulator.counters().trace_exhausted, 3u);
  EXPECT_EQ(emulator.counters().lost(), 0u);
}

TEST(NetworkEmulator, TraceModelNeedsRecords) {
  try {
    NetworkEmulator emulator(traceOptions("/nonexistent.csv", "error"), {});
    FAIL() << "accepted an empty trace";
  } catch (const ConfigError& e) {
    EXPECT_NE(e.where().find("/nonexistent.csv"), std::string::npos);
    EXPECT_NE(e.rule().find("at least one record"), std::string::npos);
  }
  const std::vector<TraceRecord> negative = {TraceRecord{-0.1, false}};
  EXPECT_THROW(NetworkEmulator emulator(traceOptions("x.csv", "error"), negative), ConfigError);
}

struct BadCsv {
  std::string text;
  std::string where_suffix;  ///< after the path
  std::string value;
  std::string rule;
};

TEST(NetworkEmulator, MalformedTraceLinesNameFileAndLine) {
  const std::vector<BadCsv> cases = {
      {"k,lost\n0,0\n", ":1", "k,lost", "'delay_s' column"},
      {"delay_s,lost\n0.1,0\n0.2\n", ":3", "0.2", "has 1 fields; the header has 2"},
      {"delay_s\n0.1\nfast\n", ":3 delay_s", "fast", "must be a number"},
      {"delay_s\n-0.5\n", ":2 delay_s", "-0.5", "finite and >= 0"},
      {"delay_s\ninf\n", ":2 delay_s", "inf", "finite and >= 0"},
      {"delay_s,lost\n0.1,yes\n", ":2 lost", "yes", "must be 0 or 1"},
      {"delay_s,lost\n,0\n", ":2 delay_s", "''", "must be a number"},
      {"# only a comment\n", "", "(empty file)", "header"},
      {"delay_s\n", "", "(no records)", "at least one record"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = writeFile("bad_" + std::to_string(i) + ".csv", cases[i].text);
    try {
      loadDelayTraceCsv(path);
      ADD_FAILURE() << "accepted case " << i;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.where(), path + cases[i].where_suffix) << i;
      EXPECT_NE(e.value().find(cases[i].value), std::string::npos) << i << ": " << e.what();
      EXPECT_NE(e.rule().find(cases[i].rule), std::string::npos) << i << ": " << e.what();
    }
  }
  EXPECT_THROW(loadDelayTraceCsv("/nonexistent/trace.csv"), IoError);
}

}  // namespace
}  // namespace ncs
