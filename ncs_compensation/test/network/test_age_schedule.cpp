// The age model of the delay proxy: an ideal actuator fed by the proxy applies exactly the age
// sequence the offline simulator draws (Scenario::sampleAges).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/network/network_emulator.h"

namespace ncs {
namespace {

constexpr double kT0 = 1000.0;  // t_0 of the sampling grid, seconds
constexpr double kInf = std::numeric_limits<double>::infinity();

Scenario paper() {
  return loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
}

EmulatorOptions ageOptions(const Scenario& s, uint64_t seed, double theta) {
  EmulatorOptions o;
  o.stream = Stream::kControl;
  o.seed = seed;
  o.sampling_period_s = s.sampling_period_s;
  o.actuator_phase = theta;
  o.delay.model = DelayModelKind::kAge;
  o.delay.chain = s.age_chain;
  o.delay.initial_index = s.initial_age_index;
  o.delay.first_k = -s.warmup_steps;
  return o;
}

struct Arrival {
  double t_in_s;
  int64_t s;
};

/// One control packet per s = first_k..last_k, arriving δ_s after t_s: mostly 0.05..0.4 T, with
/// probability @p late_fraction between 0.05 T after the planned release of an age-1 packet and
/// 0.05 T before its tick (late, but still in time). The first packet comes in time for tick
/// first_k.
std::vector<Arrival> arrivals(int64_t first_k, int64_t last_k, double T, double theta,
                              double late_fraction, uint64_t seed) {
  Rng rng(seed + 1000);
  std::vector<Arrival> out;
  for (int64_t s = first_k; s <= last_k; ++s) {
    const double t_s = kT0 + s * T;
    double delay = rng.uniform(0.05, 0.4) * T;
    if (rng.uniform() < late_fraction) delay = rng.uniform(theta + 0.55, theta + 0.95) * T;
    if (s == first_k) delay = 0.5 * theta * T;
    out.push_back({t_s + delay, s});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Arrival& a, const Arrival& b) { return a.t_in_s < b.t_in_s; });
  return out;
}

struct AgeRun {
  std::map<int64_t, int64_t> realized;  ///< k → age the actuator applied (−1: no packet yet)
  std::vector<EmulatorEvent> decided;
  EmulatorCounters counters;
  ActuatorCounters actuator;
  std::vector<int64_t> drawn;
};

/// Discrete-event run: proxy arrivals, proxy releases (by its own nextDue), actuator ticks at
/// t_k + θT for k = first_k..last_k; the actuator buffer gets each released copy at once.
AgeRun runLoop(const EmulatorOptions& options, const std::vector<Arrival>& in, int64_t last_k) {
  const double T = options.sampling_period_s, theta = options.actuator_phase;
  NetworkEmulator emulator(options);
  ActuatorBuffer buffer(1, 3, ActuatorMode::kCompensated);
  AgeRun run;
  size_t next_arrival = 0;
  int64_t k = options.delay.first_k;  // the next tick
  while (k <= last_k) {
    const double t_tick = kT0 + k * T + theta * T;
    const double t_arrival = next_arrival < in.size() ? in[next_arrival].t_in_s : kInf;
    const double t_release = emulator.nextDue().value_or(kInf);
    if (t_release <= t_arrival && t_release < t_tick) {
      for (const EmulatorEvent& e : emulator.popDue(t_release)) {
        ControlPacket packet;
        packet.source_k = e.source_k;
        packet.sequence = e.sequence;
        packet.u = Eigen::MatrixXd::Zero(1, 4);
        const AcceptResult accepted = buffer.accept(packet, k);
        EXPECT_TRUE(accepted.accepted || accepted.reason == DropReason::kOlder ||
                    accepted.reason == DropReason::kDuplicate)
            << toString(accepted.reason);
      }
    } else if (t_arrival < t_tick) {
      const Arrival& a = in[next_arrival++];
      ArrivingPacket p;
      p.session = 5;
      p.sequence = static_cast<uint64_t>(a.s - options.delay.first_k);
      p.source_k = a.s;
      p.t_in_s = a.t_in_s;
      p.sample_stamp_s = kT0 + a.s * T;
      for (auto& e : emulator.onArrival(p)) run.decided.push_back(e);
    } else {
      run.realized[k] = buffer.apply(k).age;
      ++k;
    }
  }
  run.counters = emulator.counters();
  run.actuator = buffer.counters();
  run.drawn = emulator.drawnAges();
  return run;
}

/// r_eff(k) = min(r_k, k − s0) with s0 = first_k.
int64_t expectedAge(const AgeRun& run, int64_t first_k, int64_t k) {
  return std::min(run.drawn.at(static_cast<size_t>(k - first_k)), k - first_k);
}

TEST(AgeModel, DrawsExactlyTheOfflineSimulatorsAgeSequence) {
  Scenario s = paper();
  const int64_t W = s.warmup_steps, N = s.steps;
  for (int initial : {-1, 0, 2}) {
    s.initial_age_index = initial;
    for (uint64_t seed : {1, 2, 3, 17, 123456789}) {
      const AgeRun run =
          runLoop(ageOptions(s, seed, 0.5), arrivals(-W, N - 1, 0.5, 0.5, 0.0, seed), N - 1);
      const std::vector<int64_t> offline = s.sampleAges(seed);
      ASSERT_GE(run.drawn.size(), offline.size());
      EXPECT_TRUE(std::equal(offline.begin(), offline.end(), run.drawn.begin())) << "seed " << seed;
    }
  }
  // Independently of the scenario helper: a long path of the chain itself.
  const MarkovChain& chain = s.age_chain;
  Rng rng(77);
  const std::vector<int> path = chain.samplePath(5000, rng, -1);
  EXPECT_EQ(path.front(), AgeSchedule(chain, -1, 77, 0, 0.5, 0.5).drawnAge(0));
  AgeSchedule schedule(chain, -1, 77, -10, 0.5, 0.5);
  schedule.drawnAge(-10 + 4999);
  EXPECT_EQ(schedule.drawnAges(), std::vector<int64_t>(path.begin(), path.end()));
}

TEST(AgeModel, TheActuatorAppliesTheDrawnAgesExactly) {
  const Scenario s = paper();
  const int64_t first_k = -s.warmup_steps, last_k = s.steps - 1;
  uint64_t late = 0, superseded = 0, ticks = 0;
  for (double theta : {0.2, 0.5, 0.8}) {
    for (uint64_t seed : {1, 2, 3, 4, 5}) {
      const AgeRun run =
          runLoop(ageOptions(s, seed, theta),
                  arrivals(first_k, last_k, s.sampling_period_s, theta, 0.15, seed), last_k);
      const std::vector<int64_t> offline = s.sampleAges(seed);
      for (int64_t k = first_k; k <= last_k; ++k) {
        ASSERT_EQ(run.realized.at(k), expectedAge(run, first_k, k))
            << "theta " << theta << " seed " << seed << " k " << k;
        // After the start-up clip (3 = the largest age), exactly the offline simulator's r_k.
        if (k >= first_k + 3) {
          ASSERT_EQ(run.realized.at(k), offline.at(static_cast<size_t>(k - first_k)));
        }
        ++ticks;
      }
      EXPECT_EQ(run.counters.rejected, 0u);
      EXPECT_EQ(run.counters.forwarded, run.counters.arrived);
      late += run.counters.late;
      superseded += run.counters.superseded;
    }
  }
  // The runs exercised both special paths (late arrivals released at once, superseded packets).
  EXPECT_GT(late, 100u);
  EXPECT_GT(superseded, 100u);
  std::printf(
      "age model: %llu actuator ticks equal to the drawn ages, %llu late and %llu superseded "
      "packets\n",
      static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(late),
      static_cast<unsigned long long>(superseded));
}

TEST(AgeModel, SupersededPacketsLeaveWithThePacketThatReplacesThem) {
  const Scenario s = paper();
  const AgeRun run = runLoop(ageOptions(s, 3, 0.5), arrivals(-4, 199, 0.5, 0.5, 0.0, 3), 199);
  std::map<int64_t, EmulatorEvent> by_source;
  for (const auto& e : run.decided) by_source[e.source_k] = e;
  size_t checked = 0;
  for (const auto& [source, e] : by_source) {
    if (e.decision != decision::kSuperseded || source < 0) continue;
    ASSERT_TRUE(e.target_k.has_value());
    const int64_t replacing = *e.target_k - e.state;  // a(k_s) = k_s − r_eff(k_s)
    EXPECT_GT(replacing, source);
    if (!by_source.count(replacing)) continue;  // beyond the run
    const EmulatorEvent& r = by_source.at(replacing);
    EXPECT_EQ(r.decision, decision::kForward);
    EXPECT_EQ(r.target_k, e.target_k);
    EXPECT_NEAR(r.t_out_s, e.t_out_s, 1e-9);
    // Half a period before the actuator tick t_k + θT.
    EXPECT_NEAR(e.t_out_s, kT0 + *e.target_k * 0.5 + (0.5 - 0.5) * 0.5, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 20u);
  EXPECT_EQ(run.counters.late,
            1u);  // only the first packet: age 0 at first_k is planned at t_s itself
}

TEST(AgeModel, APacketLaterThanItsTickShowsUpAsAWrongAgeAndIsCounted) {
  const Scenario s = paper();
  const double T = s.sampling_period_s;
  std::vector<Arrival> in = arrivals(-4, 199, T, 0.5, 0.0, 1);
  const AgeRun clean = runLoop(ageOptions(s, 1, 0.5), in, 199);
  // A packet applied one period after its sample instant (planned 0.5 T before tick k_s = s + 1).
  const auto it =
      std::find_if(clean.decided.begin(), clean.decided.end(), [](const EmulatorEvent& e) {
        return e.source_k >= 20 && e.decision == decision::kForward &&
               *e.target_k == e.source_k + 1;
      });
  ASSERT_NE(it, clean.decided.end());
  const int64_t s_late = it->source_k;
  for (auto& a : in) {
    if (a.s == s_late) a.t_in_s = kT0 + s_late * T + 1.8 * T;  // after tick s+1 (1.5 T), before s+2
  }
  std::stable_sort(in.begin(), in.end(),
                   [](const Arrival& a, const Arrival& b) { return a.t_in_s < b.t_in_s; });
  const AgeRun broken = runLoop(ageOptions(s, 1, 0.5), in, 199);
  EXPECT_EQ(broken.counters.late, clean.counters.late + 1);
  for (int64_t k = -4; k <= 199; ++k) {
    if (k == s_late + 1) {
      EXPECT_GT(broken.realized.at(k), clean.realized.at(k));
    } else {
      EXPECT_EQ(broken.realized.at(k), clean.realized.at(k)) << k;
    }
  }
}

TEST(AgeModel, DuplicatesDoNotDisturbTheAges) {
  const Scenario s = paper();
  EmulatorOptions o = ageOptions(s, 2, 0.5);
  o.duplication.probability = 0.4;
  o.duplication.extra_delay_s = 0.1;
  const AgeRun run = runLoop(o, arrivals(-4, 199, 0.5, 0.5, 0.15, 2), 199);
  for (int64_t k = -4; k <= 199; ++k) ASSERT_EQ(run.realized.at(k), expectedAge(run, -4, k)) << k;
  EXPECT_GT(run.counters.duplicated, 40u);
  EXPECT_GE(run.actuator.dropped[static_cast<size_t>(DropReason::kDuplicate)] +
                run.actuator.dropped[static_cast<size_t>(DropReason::kOlder)],
            run.counters.duplicated - 4);  // copies of the last packets may still be in flight
}

// A scheduled switch (issue 16): the ages before it are the unswitched draw, after it they
// follow the second matrix (a forbidden-by-P pair shows the matrix in use).
TEST(AgeModel, AScheduledSwitchChangesTheChainFromItsSampleOn) {
  const std::string yaml =
      "stream: control\nsampling_period_s: 0.5\nseed: 5\n"
      "delay: {model: age, states: [1, 2, 3], first_k: -4, "
      "transition_matrix: [[0.4, 0.6, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]], "
      "switch_at_k: 1000, switch_transition_matrix: [[0, 1, 0], [0, 0, 1], [0, 0, 1]]}\n";
  const EmulatorOptions o = parseEmulatorOptions(YamlReader::fromString(yaml, "proxy.yaml"));
  ASSERT_EQ(o.delay.switch_at_k, 1000);
  AgeSchedule plain(o.delay.chain, -1, 5, -4, 0.5, 0.5);
  AgeSchedule switched(o.delay.chain, -1, 5, -4, 0.5, 0.5);
  switched.scheduleSwitch(o.delay.switch_at_k, o.delay.switch_chain);
  EXPECT_EQ(*switched.switchK(), 1000);
  for (int64_t k = -4; k < 1000; ++k) ASSERT_EQ(plain.drawnAge(k), switched.drawnAge(k)) << k;
  // From 1000 on the ages climb to 3 and stay there: only the second matrix does that.
  for (int64_t k = 1002; k < 1100; ++k) EXPECT_EQ(switched.drawnAge(k), 3) << k;

  const std::string mismatched =
      "stream: control\nsampling_period_s: 0.5\n"
      "delay: {model: age, states: [1, 2, 3], first_k: -4, "
      "transition_matrix: [[0.4, 0.6, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]], "
      "switch_at_k: 10, switch_transition_matrix: [[0, 0, 1], [0, 0, 1], [0, 0, 1]]}\n";
  try {
    parseEmulatorOptions(YamlReader::fromString(mismatched, "proxy.yaml"));
    FAIL() << "accepted a switched chain that breaks the age structure";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "proxy.yaml: delay.switch_transition_matrix");
  }
  const std::string alone =
      "stream: control\nsampling_period_s: 0.5\n"
      "delay: {model: age, states: [1, 2], first_k: 0, transition_matrix: [[0.5, 0.5], [0.5, "
      "0.5]], "
      "switch_at_k: 10}\n";
  EXPECT_THROW(parseEmulatorOptions(YamlReader::fromString(alone, "proxy.yaml")), ConfigError);
}

TEST(AgeModel, RefusesAChainThatBreaksTheAgeStructure) {
  const std::string yaml =
      "stream: control\nsampling_period_s: 0.5\n"
      "delay: {model: age, states: [1, 2, 3], first_k: -4, "
      "transition_matrix: [[0.4, 0.5, 0.1], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]}\n";
  try {
    parseEmulatorOptions(YamlReader::fromString(yaml, "proxy.yaml"));
    FAIL() << "accepted P(1 -> 3) > 0";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "proxy.yaml: delay.transition_matrix");
    EXPECT_NE(e.rule().find("r_{k+1} <= r_k + 1"), std::string::npos) << e.what();
    EXPECT_NE(e.rule().find("P(1 -> 3) = 0.1"), std::string::npos) << e.what();
  }
}

TEST(AgeModel, RejectsNonFiniteStampsAndAbsurdIndexJumps) {
  const Scenario s = paper();
  NetworkEmulator emulator(ageOptions(s, 1, 0.5));
  ArrivingPacket p;
  p.source_k = -4;
  p.t_in_s = 1.0;
  p.sample_stamp_s = NAN;
  EXPECT_EQ(emulator.onArrival(p).at(0).decision, decision::kRejected);
  p.sample_stamp_s = 0.9;
  p.source_k = NetworkEmulator::kMaxSourceJump + 10;
  EXPECT_EQ(emulator.onArrival(p).at(0).decision, decision::kRejected);
  p.source_k = -4;
  // Age 0 at first_k is planned at t_s + (θ − 0.5)T = t_s; arriving after that, it is released at
  // once.
  EXPECT_EQ(emulator.onArrival(p).at(0).decision, decision::kLate);
  EXPECT_EQ(emulator.counters().rejected, 2u);
  EXPECT_EQ(emulator.counters().late, 1u);
  EXPECT_EQ(emulator.popDue(1.0).size(), 1u);
}

TEST(AgeModel, RejectsASampleStampFarAheadOfTheArrival) {
  // t_s sets the release: a stamp 1 h ahead would keep the packet in flight for an hour.
  const Scenario s = paper();
  NetworkEmulator emulator(ageOptions(s, 1, 0.5));
  ArrivingPacket p;
  p.source_k = -4;
  p.t_in_s = 100.0;
  p.sample_stamp_s = 100.0 + 3600.0;
  EXPECT_EQ(emulator.onArrival(p).at(0).decision, decision::kRejected);
  p.sample_stamp_s = 100.0 + 1.001;
  EXPECT_EQ(emulator.onArrival(p).at(0).decision, decision::kRejected);
  p.sample_stamp_s = 100.0 + 0.5;  // within the clocks' tolerance: scheduled
  EXPECT_NE(emulator.onArrival(p).at(0).decision, decision::kRejected);
  EXPECT_EQ(emulator.counters().rejected, 2u);
  EXPECT_EQ(emulator.counters().inFlight(), 1u);
}

}  // namespace
}  // namespace ncs
