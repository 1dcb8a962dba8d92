#include "ncs_compensation/ros/bag/run_recorder.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <ros/names.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/evaluation/metrics.h"
#include "ncs_compensation/evaluation/replay.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"

namespace ncs {
namespace {

std::string stampString(const ros::Time& t) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%u.%09u", t.sec, t.nsec);
  return buffer;
}

}  // namespace

const std::vector<std::string>& counterNodes() {
  static const std::vector<std::string> nodes = {
      "plant", "sensor", "controller", "actuator", "proxy_measurement", "proxy_control"};
  return nodes;
}

const std::vector<std::string>& proxyNodes() {
  static const std::vector<std::string> nodes = {"proxy_measurement", "proxy_control"};
  return nodes;
}

const std::vector<std::string>& receiptNodes() {
  static const std::vector<std::string> nodes = {"controller", "actuator"};
  return nodes;
}

std::vector<LoopSpec> defaultLoops() {
  std::vector<LoopSpec> loops;
  for (Variant v : allVariants()) loops.push_back({toString(v), v, "/" + toString(v)});
  return loops;
}

LoopSpec makeLoopSpec(const std::string& ns, const std::string& role, const std::string& where) {
  std::string name = ns;
  while (!name.empty() && name.front() == '/') name.erase(0, 1);
  while (!name.empty() && name.back() == '/') name.pop_back();
  std::string error;
  if (name.empty() || !ros::names::validate(name, error) || name.find("//") != std::string::npos ||
      name.find('~') != std::string::npos) {
    throw ConfigError(where, "'" + ns + "'",
                      "must be a ROS namespace, e.g. compensated or lab/robot1 (letters, digits, "
                      "'_', '/'-separated, each part starting with a letter)");
  }
  std::string given = ns;
  while (given.size() > 1 && given.back() == '/') given.pop_back();
  return LoopSpec{name, parseVariant(role, where + " role"), given};
}

LoopSpec parseLoopSpec(const std::string& text, const std::string& where) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos) {
    throw ConfigError(where, "'" + text + "'", "must be NS:ROLE, e.g. lab/robot1:compensated");
  }
  return makeLoopSpec(text.substr(0, colon), text.substr(colon + 1), where + " '" + text + "'");
}

void checkLoops(const std::vector<LoopSpec>& loops, const std::string& where) {
  if (loops.empty()) throw ConfigError(where, "(none)", "must list at least one loop");
  for (size_t i = 0; i < loops.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (loops[i].name == loops[j].name) {
        throw ConfigError(where, "'" + loops[i].name + "'", "each loop namespace once");
      }
    }
  }
}

RunRecorder::RunRecorder(Scenario scenario, std::vector<LoopSpec> loops)
    : scenario_(std::move(scenario)), loops_(std::move(loops)), logs_(loops_.size()) {
  checkLoops(loops_, "loops");
}

bool RunRecorder::sameSession(VariantLog* log, uint64_t session) {
  if (log->plant_session == 0) log->plant_session = session;
  if (session == log->plant_session) return true;
  ++log->other_session_messages;
  return false;
}

void RunRecorder::addMeasurement(size_t v, const ncs_compensation::Measurement& msg) {
  VariantLog& log = logs_.at(v);
  if (!sameSession(&log, msg.plant_session)) return;
  // Judged as the controller judges it: a state that is not n finite numbers is not the plant's.
  if (measurementState(msg, scenario_.measuredStates(), scenario_.plant.inputSize()).size() == 0) {
    ++log.measurement_malformed;
    return;
  }
  // The plant publishes each instant once: a second message for k is someone else's.
  if (!log.measurements.emplace(msg.k, msg).second) ++log.measurement_duplicate;
}

void RunRecorder::addApplied(size_t v, const ncs_compensation::AppliedControl& msg) {
  VariantLog& log = logs_.at(v);
  if (!sameSession(&log, msg.plant_session)) return;
  // Refused as the plant refuses it (plant_node): a value that is not q finite numbers was never
  // applied, so it must not take the instant's row from the actuator's own value, whichever
  // of the two arrives first.
  if (appliedInput(msg, scenario_.plant.inputSize()).size() == 0) {
    ++log.applied_malformed;
    return;
  }
  // The plant applies the first value per instant; so does the log.
  if (!log.applied.emplace(msg.k, msg).second) ++log.applied_duplicate;
}

void RunRecorder::addCounters(size_t v, const std::string& node,
                              const ncs_compensation::Counters& msg) {
  logs_.at(v).counters[node] = msg;
}

void RunRecorder::addEvent(size_t v, const ncs_compensation::ProxyEvent& msg) {
  logs_.at(v).events.push_back(msg);
}

void RunRecorder::addReceipt(size_t v, const ncs_compensation::PacketReceipt& msg) {
  logs_.at(v).receipts.push_back(msg);
}

void RunRecorder::addSetpointChange(size_t v, const ncs_compensation::SetpointChange& msg) {
  logs_.at(v).setpoint_changes[msg.from_k] = msg.value;
}

bool RunRecorder::complete() const {
  const int64_t W = scenario_.warmup_steps, N = scenario_.steps;
  for (const VariantLog& log : logs_) {
    for (int64_t k = -W; k <= N; ++k) {
      if (!log.measurements.count(k)) return false;
      if (k < N && !log.applied.count(k)) return false;
    }
  }
  return true;
}

size_t RunRecorder::writeResults(const std::string& dir, const std::string& source) const {
  const int64_t W = scenario_.warmup_steps, N = scenario_.steps;
  makeDirectories(dir);
  std::vector<LoopResult> results;
  std::vector<RunMetrics> metrics;
  size_t missing_total = 0;
  std::ofstream loops_csv(dir + "/loops.csv", std::ios::trunc);
  loops_csv << "loop,role\n";
  for (size_t i = 0; i < loops_.size(); ++i) {
    const VariantLog& log = logs_[i];
    loops_csv << loops_[i].name << "," << toString(loops_[i].role) << "\n";
    LoopResult result;
    result.variant = loops_[i].role;
    if (loops_[i].name != toString(loops_[i].role)) result.name = loops_[i].name;
    SetpointSchedule h = scenario_.setpoint;
    for (const auto& change : log.setpoint_changes) {
      const Eigen::VectorXd value = toVector(change.second, h.outputs());
      // The controller only sends values it checked; anything else is not of this project.
      if (h.check(value) == SetpointSchedule::ValueCheck::kOk)
        h.holdFrom(change.first, value, "setpoint_used");
    }
    std::vector<AgeRecord> ages;
    for (int64_t k = -W; k < N; ++k) {
      const auto m = log.measurements.find(k), next = log.measurements.find(k + 1);
      const auto a = log.applied.find(k);
      if (a != log.applied.end()) {
        // The plant held u(k-1) when the actuator's tick was late (its flag) or when the value
        // reached the plant after t_(k+1) (the plant's flag in sample k+1).
        const bool plant_held = next != log.measurements.end() && next->second.prev_deadline_miss;
        ages.push_back({k, a->second.age, a->second.source_k, static_cast<bool>(a->second.held),
                        static_cast<bool>(a->second.deadline_miss) || plant_held,
                        static_cast<bool>(a->second.clipped),
                        static_cast<bool>(a->second.safe_state)});
      }
      if (k < 0) continue;
      if (m == log.measurements.end() || next == log.measurements.end() || a == log.applied.end()) {
        ++missing_total;
        continue;
      }
      StepRecord row;
      row.k = k;
      row.setpoint = h.at(k);
      row.x = scenario_.modelState(toVector(m->second.x, scenario_.measuredStates()),
                                   toVector(m->second.u_prev, scenario_.plant.inputSize()));
      row.y = scenario_.plant.C * row.x;
      // What the plant actually used over [t_k, t_k+1): the actuator's value unless it missed.
      row.u = toVector(next->second.u_prev, scenario_.plant.inputSize());
      row.age = a->second.age;
      row.source_k = a->second.source_k;
      row.held = a->second.held;
      result.rows.push_back(row);
    }
    const auto last = log.measurements.find(N);
    if (last != log.measurements.end()) result.deadline_misses = last->second.deadline_misses;
    result.rest_setpoint = scenario_.setpoint.restValue();
    metrics.push_back(computeMetrics(result));
    writeTrajectory(dir, result, metrics.back());
    writeAges(dir, loopName(result), ages);
    const std::string vdir = dir + "/" + loopName(result);
    std::ofstream counters(vdir + "/counters.csv", std::ios::trunc);
    counters << "node,name,value\n";
    for (const auto& c : log.counters) {
      for (size_t i = 0; i < c.second.names.size() && i < c.second.values.size(); ++i) {
        counters << c.first << "," << c.second.names[i] << "," << c.second.values[i] << "\n";
      }
    }
    counters << "run_logger,other_session_messages," << log.other_session_messages << "\n"
             << "run_logger,measurement_malformed," << log.measurement_malformed << "\n"
             << "run_logger,measurement_duplicate," << log.measurement_duplicate << "\n"
             << "run_logger,applied_malformed," << log.applied_malformed << "\n"
             << "run_logger,applied_duplicate," << log.applied_duplicate << "\n";
    std::ofstream events(vdir + "/proxy_events.csv", std::ios::trunc);
    events << "stream,session,sequence,source_k,t_in,state,decision,intended_delay_s,t_out\n";
    // Each stream has one publisher, whose order the live topic and the bag both keep; how the two
    // streams interleave depends on who received them, so the file lists them stream by stream.
    std::vector<ncs_compensation::ProxyEvent> sorted = log.events;
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const auto& a, const auto& b) { return a.stream < b.stream; });
    for (const auto& e : sorted) {
      events << e.stream << "," << e.session << "," << e.sequence << "," << e.source_k << ","
             << stampString(e.t_in) << "," << e.state << "," << e.decision << ","
             << formatDouble(e.intended_delay_s) << "," << stampString(e.t_out) << "\n";
    }
    std::ofstream receipts(vdir + "/receipts.csv", std::ios::trunc);
    receipts << "stream,session,sequence,source_k,t_received,verdict\n";
    std::vector<ncs_compensation::PacketReceipt> by_stream =
        log.receipts;  // one publisher per stream
    std::stable_sort(by_stream.begin(), by_stream.end(),
                     [](const auto& a, const auto& b) { return a.stream < b.stream; });
    for (const auto& r : by_stream) {
      receipts << r.stream << "," << r.session << "," << r.sequence << "," << r.source_k << ","
               << stampString(r.t_received) << "," << r.verdict << "\n";
    }
    if (!counters || !events || !receipts) {
      throw IoError(vdir, "cannot write counters.csv, proxy_events.csv or receipts.csv");
    }
    results.push_back(std::move(result));
  }
  if (!loops_csv) throw std::runtime_error("cannot write " + dir + "/loops.csv");
  writeSummary(dir, results, metrics,
               RunInfo{scenario_.name, scenario_.source, scenario_.seed,
                       scenario_.sampling_period_s, source});
  return missing_total;
}

}  // namespace ncs
