#include "ncs_compensation/monitor/monitor_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/monitor/monitor_config.h"

namespace ncs {

namespace {

const char* kUsage =
    "usage: evaluate_delay_monitor --scenario S.yaml --config delay_monitor.yaml\n"
    "         [--switch-to CHAIN.yaml] [--hours H] [--seeds N] [--switch-after-s S] [--after-s S]\n"
    "  Simulates the scenario's age chain and runs the delay monitor on it, as the node would on\n"
    "  the actuator's ages.\n"
    "  stationary: N seeds x H hours of the configured chain: alarming tests per hour (false\n"
    "              alarms) against the target false_alarms_per_hour.\n"
    "  switch:     with --switch-to (YAML with transition_matrix over the same states): N runs\n"
    "              that switch after S s (default: one window) and last S + after-s s (default\n"
    "              two windows): the delay from the switch to the first alarm.\n";

std::string fixed(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1,
                            static_cast<size_t>(std::floor(q * static_cast<double>(v.size() - 1))));
  return v[i];
}

}  // namespace

int runEvaluateDelayMonitor(int argc, char** argv, std::ostream& out, std::ostream& err) {
  try {
    const CliArgs args(
        argc, argv,
        {"scenario", "config", "switch-to", "hours", "seeds", "switch-after-s", "after-s"},
        {"help"});
    if (args.has("help")) {
      out << kUsage;
      return kExitOk;
    }
    const Scenario scenario = loadScenario(args.require("scenario"));
    const MonitorConfig config = parseMonitorConfig(YamlReader::fromFile(args.require("config")),
                                                    scenario.age_chain, scenario.sampling_period_s);
    const DelayMonitorOptions& o = config.monitor;
    const double T = o.sampling_period_s;
    const double hours = args.getDouble("hours", 10.0);
    const int64_t seeds = args.getInt("seeds", 10);
    if (!(hours > 0.0 && hours * 3600.0 / T * static_cast<double>(seeds) <= 1e10) || seeds < 1) {
      throw UsageError(
          "--hours and --seeds: need hours > 0, seeds >= 1 and at most 1e10 samples in all");
    }
    out << "monitor     window " << o.window_samples << " samples (" << fixed(config.window_s, 1)
        << " s), test every " << o.test_every_samples << " samples, min " << o.min_transitions
        << " transitions, alpha per test " << o.false_alarms_per_hour << "/h -> " << alphaPerTest(o)
        << "\n";
    const auto samples = static_cast<int64_t>(std::llround(hours * 3600.0 / T));
    int64_t tests = 0, alarms = 0, episodes = 0;
    for (int64_t seed = 1; seed <= seeds; ++seed) {
      const MonitorRunResult r = simulateMonitor(o, o.reference, o.reference, samples, samples,
                                                 static_cast<uint64_t>(seed));
      tests += r.tests_before_switch;
      alarms += r.alarms_before_switch;
      episodes += r.episodes_before_switch;
    }
    const double total_hours = hours * static_cast<double>(seeds);
    // Episodes are nearly independent rare events: Poisson 95 % band ±1.96 sqrt(n), 3 for n = 0.
    const auto band = [&](int64_t n) {
      const double d = static_cast<double>(n);
      return "[" + fixed(std::max(0.0, d - 1.96 * std::sqrt(d)) / total_hours, 4) + ", " +
             fixed((n == 0 ? 3.0 : d + 1.96 * std::sqrt(d)) / total_hours, 4) + "]";
    };
    out << "stationary  " << fixed(total_hours, 1) << " h (" << seeds << " seeds x " << hours
        << " h), " << tests << " tests: " << fixed(static_cast<double>(alarms) / total_hours, 4)
        << " alarming tests/h (target " << o.false_alarms_per_hour << "/h), "
        << fixed(static_cast<double>(episodes) / total_hours, 4) << " alarm episodes/h ("
        << episodes << ", 95 % ~" << band(episodes) << ")\n";
    if (args.has("switch-to")) {
      const YamlReader chain_file = YamlReader::fromFile(args.get("switch-to", ""));
      const MarkovChain after(o.reference.states(), chain_file.getMatrix("transition_matrix"),
                              chain_file.location());
      const double switch_after_s = args.getDouble("switch-after-s", config.window_s);
      const double after_s = args.getDouble("after-s", 2.0 * config.window_s);
      const auto switch_k = static_cast<int64_t>(std::llround(switch_after_s / T));
      const int64_t total = switch_k + static_cast<int64_t>(std::llround(after_s / T));
      std::vector<double> delays_s;
      int64_t missed = 0, early = 0;
      for (int64_t seed = 1; seed <= seeds; ++seed) {
        const MonitorRunResult r = simulateMonitor(o, o.reference, after, switch_k, total,
                                                   static_cast<uint64_t>(1000000 + seed));
        early += r.alarms_before_switch > 0;
        if (!r.first_alarm_after_switch) {
          ++missed;
          continue;
        }
        delays_s.push_back(static_cast<double>(*r.first_alarm_after_switch - switch_k) * T);
      }
      out << "switch      to " << chain_file.location() << " at " << fixed(switch_after_s, 1)
          << " s, " << seeds << " runs: " << delays_s.size() << " detected within "
          << fixed(after_s, 1) << " s, " << missed << " missed, " << early
          << " with an alarm before the switch\n";
      if (!delays_s.empty()) {
        out << "delay       median " << fixed(quantile(delays_s, 0.5), 1) << " s, p90 "
            << fixed(quantile(delays_s, 0.9), 1) << " s, max " << fixed(quantile(delays_s, 1.0), 1)
            << " s (test period " << fixed(config.test_period_s, 1) << " s)\n";
      }
    }
    return kExitOk;
  } catch (const UsageError& e) {
    err << "evaluate_delay_monitor: " << e.what() << "\n" << kUsage;
    return kExitUsage;
  } catch (const ConfigError& e) {
    err << "evaluate_delay_monitor: " << e.what() << "\n";
    return kExitConfig;
  }
}

}  // namespace ncs
