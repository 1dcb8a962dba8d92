#include "ncs_compensation/evaluation/replay.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/evaluation/results_writer.h"

namespace ncs {
namespace {

constexpr const char* kAgesHeader = "k,age,source_k,held,deadline_miss,clipped,safe_state";
constexpr const char* kAgesHeaderLegacy = "k,age,source_k,held,deadline_miss";

}  // namespace

void writeAges(const std::string& dir, Variant variant, const std::vector<AgeRecord>& ages) {
  writeAges(dir, toString(variant), ages);
}

void writeAges(const std::string& dir, const std::string& loop,
               const std::vector<AgeRecord>& ages) {
  const std::string variant_dir = dir + "/" + loop;
  makeDirectories(variant_dir);
  std::ofstream out(variant_dir + "/ages.csv", std::ios::trunc);
  if (!out) throw IoError(variant_dir + "/ages.csv", "cannot be opened for writing");
  out << kAgesHeader << "\n";
  for (const auto& a : ages) {
    out << a.k << "," << a.age << "," << a.source_k << "," << (a.held ? 1 : 0) << ","
        << (a.deadline_miss ? 1 : 0) << "," << (a.clipped ? 1 : 0) << "," << (a.safe_state ? 1 : 0)
        << "\n";
  }
}

std::vector<AgeRecord> readAges(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path, "cannot be opened for reading");
  std::string line;
  std::getline(in, line);
  const bool legacy = line == kAgesHeaderLegacy;
  if (line != kAgesHeader && !legacy) {
    throw ConfigError(path + ":1", "header '" + line + "'",
                      std::string("must be ") + kAgesHeader + " (or, from older runs, " +
                          kAgesHeaderLegacy + ")");
  }
  const int fields = legacy ? 5 : 7;
  std::vector<AgeRecord> out;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    int64_t v[7] = {0, 0, 0, 0, 0, 0, 0};
    std::istringstream ss(line);
    bool ok = true;
    for (int i = 0; i < fields && ok; ++i) {
      char comma = ',';
      ok = (i == 0 || (ss >> comma && comma == ',')) && static_cast<bool>(ss >> v[i]);
    }
    if (!ok) {
      throw ConfigError(path + ":" + std::to_string(number), "'" + line + "'",
                        "must be " + std::to_string(fields) + " comma-separated integers " +
                            (legacy ? kAgesHeaderLegacy : kAgesHeader));
    }
    AgeRecord a;
    a.k = v[0];
    a.age = v[1];
    a.source_k = v[2];
    a.held = v[3] != 0;
    a.deadline_miss = v[4] != 0;
    a.clipped = v[5] != 0;
    a.safe_state = v[6] != 0;
    out.push_back(a);
  }
  return out;
}

ReplayAges agesForReplay(const std::vector<AgeRecord>& ages, int64_t warmup_steps, int64_t steps,
                         const std::string& where) {
  std::map<int64_t, const AgeRecord*> by_k;
  for (const auto& a : ages) by_k[a.k] = &a;
  ReplayAges out;
  for (int64_t k = -warmup_steps; k < steps; ++k) {
    const auto it = by_k.find(k);
    if (it == by_k.end())
      throw ConfigError(where, "k = " + std::to_string(k), "instant missing from the log");
    // From a miss on, the plant's input is one the simulator has no packet for.
    if (it->second->deadline_miss) {
      out.first_deadline_miss_k = k;
      break;
    }
    const int64_t age = it->second->age;
    out.ages.push_back(age < 0 ? k + warmup_steps + 1 : age);
  }
  return out;
}

ReplayReport replayVariant(const Scenario& scenario, const std::string& dir, Variant variant,
                           const std::string& loop) {
  const std::string vdir = dir + "/" + (loop.empty() ? toString(variant) : loop);
  const int n = scenario.plant.stateSize(), p = scenario.plant.outputSize(),
            q = scenario.plant.inputSize();
  const LoopResult logged = readTrajectory(vdir + "/trajectory.csv", variant, n, p, q);
  const std::vector<AgeRecord> records = readAges(vdir + "/ages.csv");
  const ReplayAges replay_ages =
      agesForReplay(records, scenario.warmup_steps, scenario.steps, vdir + "/ages.csv");
  ReplayReport report;
  report.variant = variant;
  report.rows = logged.rows.size();
  report.first_deadline_miss_k = replay_ages.first_deadline_miss_k;
  const int64_t compared =
      static_cast<int64_t>(replay_ages.ages.size()) - scenario.warmup_steps;  // rows k = 0..
  if (compared <= 0) return report;  // a miss in the warm-up: nothing to compare
  LoopOptions options = scenario.loopOptions();
  options.steps = compared;
  options.disturbances.erase(
      std::remove_if(options.disturbances.begin(), options.disturbances.end(),
                     [&](const Disturbance& d) { return d.k >= compared; }),
      options.disturbances.end());
  // A ROS "delay-free" loop is the compensated actuator without a proxy: replaying it as such
  // with its logged ages (0 when the network kept up) checks both the physics and the ages. The
  // consistent loop replays through its own actuator mode, with the same ages.
  const Variant simulated = variant == Variant::kDelayFree ? Variant::kCompensated : variant;
  LoopResult sim = simulateLoop(simulated, scenario.plantModel(), scenario.predictor(),
                                scenario.setpoint, replay_ages.ages, options);
  sim.variant = variant;
  // Without a miss the log must hold the whole run; with one, at least its compared part.
  if (logged.rows.size() < sim.rows.size() ||
      (!report.first_deadline_miss_k && logged.rows.size() != sim.rows.size())) {
    report.ages_equal = false;
    report.first_difference = "logged " + std::to_string(logged.rows.size()) + " rows, simulated " +
                              std::to_string(sim.rows.size());
    return report;
  }
  report.rows_compared = sim.rows.size();
  double scale_x = 0.0, scale_u = 0.0, err_x = 0.0, err_u = 0.0;
  for (size_t i = 0; i < sim.rows.size(); ++i) {
    const StepRecord& a = logged.rows[i];
    const StepRecord& b = sim.rows[i];
    scale_x = std::max(scale_x, b.x.cwiseAbs().maxCoeff());
    scale_u = std::max(scale_u, b.u.cwiseAbs().maxCoeff());
    err_x = std::max(err_x, (a.x - b.x).cwiseAbs().maxCoeff());
    err_u = std::max(err_u, (a.u - b.u).cwiseAbs().maxCoeff());
    const bool same = a.k == b.k && a.age == b.age && a.source_k == b.source_k && a.held == b.held;
    if (!same && report.ages_equal) {
      report.ages_equal = false;
      report.first_difference = "k = " + std::to_string(a.k) + ": logged age " +
                                std::to_string(a.age) + " source " + std::to_string(a.source_k) +
                                " held " + std::to_string(a.held) + ", replay age " +
                                std::to_string(b.age) + " source " + std::to_string(b.source_k) +
                                " held " + std::to_string(b.held);
    }
  }
  report.max_rel_error_x = scale_x > 0 ? err_x / scale_x : err_x;
  report.max_rel_error_u = scale_u > 0 ? err_u / scale_u : err_u;
  return report;
}

}  // namespace ncs
