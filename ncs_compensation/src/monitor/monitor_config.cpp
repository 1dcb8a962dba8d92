#include "ncs_compensation/monitor/monitor_config.h"

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {

namespace {

int64_t samplesOf(double seconds, double period_s, const std::string& where) {
  if (!(seconds > 0.0) || !(seconds / period_s < 1e8)) {
    throw ConfigError(where, std::to_string(seconds),
                      "must be > 0 s and under 1e8 sampling periods");
  }
  return std::max<int64_t>(1, std::llround(seconds / period_s));
}

}  // namespace

MonitorConfig parseMonitorConfig(const YamlReader& r, const MarkovChain& scenario_chain,
                                 double sampling_period_s) {
  r.rejectUnknownKeys({"states", "transition_matrix", "window_s", "test_period_s", "min_fill",
                       "false_alarms_per_hour", "confidence", "hold_target", "publish_period_s",
                       "stability_period_s", "stability_margin_warn", "actuator_mode",
                       "diagnostics"});
  MonitorConfig c;
  DelayMonitorOptions& o = c.monitor;
  if (r.has("states") || r.has("transition_matrix")) {
    std::vector<int> ages;
    for (int64_t age : r.getIntList("states")) {
      if (age < 0 || age > 1000000)
        throw ConfigError(r.where("states"), std::to_string(age), "ages in [0, 1e6]");
      ages.push_back(static_cast<int>(age));
    }
    o.reference = MarkovChain(ages, r.getMatrix("transition_matrix"), r.location());
  } else {
    o.reference = scenario_chain;
  }
  o.sampling_period_s = sampling_period_s;
  c.window_s = r.getDouble("window_s", c.window_s);
  c.test_period_s = r.getDouble("test_period_s", c.test_period_s);
  o.window_samples = samplesOf(c.window_s, sampling_period_s, r.where("window_s"));
  o.test_every_samples = samplesOf(c.test_period_s, sampling_period_s, r.where("test_period_s"));
  const double min_fill = r.getDouble("min_fill", 0.5);
  if (!(min_fill > 0.0 && min_fill < 1.0)) {
    throw ConfigError(r.where("min_fill"), std::to_string(min_fill), "must be in (0, 1)");
  }
  o.min_transitions =
      std::max<int64_t>(1, std::llround(min_fill * static_cast<double>(o.window_samples - 1)));
  o.false_alarms_per_hour = r.getDouble("false_alarms_per_hour", o.false_alarms_per_hour);
  o.confidence = r.getDouble("confidence", o.confidence);
  o.hold_target = r.getDouble("hold_target", o.hold_target);
  c.publish_period_s = r.getDouble("publish_period_s", c.publish_period_s);
  c.stability_period_s = r.getDouble("stability_period_s", c.stability_period_s);
  c.stability_margin_warn = r.getDouble("stability_margin_warn", c.stability_margin_warn);
  for (const char* key : {"publish_period_s", "stability_period_s"}) {
    const double v = key[0] == 'p' ? c.publish_period_s : c.stability_period_s;
    if (!(v > 0.0 && v <= 3600.0))
      throw ConfigError(r.where(key), std::to_string(v), "must be in (0, 3600] s");
  }
  if (!(c.stability_margin_warn >= 0.0 && c.stability_margin_warn < 1.0)) {
    throw ConfigError(r.where("stability_margin_warn"), std::to_string(c.stability_margin_warn),
                      "must be in [0, 1)");
  }
  const std::string mode = r.getString("actuator_mode", "compensated");
  if (mode == "compensated") {
    c.actuator_mode = ActuatorMode::kCompensated;
  } else if (mode == "consistent") {
    c.actuator_mode = ActuatorMode::kConsistent;
  } else {
    // The uncompensated loop has no extended model in this project (docs/stability.md): a verdict
    // on it from another loop's model would be wrong, so none is offered.
    throw ConfigError(r.where("actuator_mode"), "'" + mode + "'",
                      "must be compensated or consistent (the actuator modes whose loop the "
                      "mean-square test models; the actuator's own `mode`)");
  }
  validateDelayMonitorOptions(o, r.where(""));
  return c;
}

}  // namespace ncs
