// bag_to_results: a recorded run (ncs.bag) turned into the results contract by the same
// RunRecorder as run_logger_node (docs/reports.md).
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>
#include <iostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/bag/applied_control_bag.h"
#include "ncs_compensation/ros/bag/run_recorder.h"

namespace ncs {
namespace {

const char* kUsage =
    "usage: bag_to_results --bag FILE --output DIR [--scenario FILE] [--sampling-period S]\n"
    "                      [--loop NS:ROLE]... [--settle S] [--quiet]\n"
    "  --bag FILE           a bag of a run (ncs run: results/latest/ncs.bag)\n"
    "  --output DIR         where the contract is written (summary.csv, <loop>/*.csv, summary.md)\n"
    "  --loop NS:ROLE       a loop to log: its namespace (from the root, any depth) and role\n"
    "                       delay_free | uncompensated | compensated, e.g. "
    "lab/robot1:compensated;\n"
    "                       repeatable (default: delay_free:delay_free, "
    "uncompensated:uncompensated,\n"
    "                       compensated:compensated, the paper's three loops)\n"
    "  --scenario FILE      the scenario of the run (default: the paper's)\n"
    "  --sampling-period S  T the run used, written into summary.md (default 0.02, as ncs run)\n"
    "  --settle S           like run_logger_node, keep counters and events received up to S "
    "seconds\n"
    "                       (bag time) after the run was complete (default 1.2; -1: keep all)\n"
    "  --quiet              no progress on stderr\n"
    "exit codes: 0 written, 1 written but instants missing, 2 usage, 3 config,\n"
    "  4 I/O (bag unreadable), 5 internal, 7 out of memory\n";

// The loop of a topic "/<namespace>/<rest>" (the longest namespace that matches), or false for a
// topic outside the loops.
bool splitTopic(const std::string& topic, const std::vector<LoopSpec>& loops, size_t* loop,
                std::string* rest) {
  size_t best = 0;
  bool found = false;
  for (size_t i = 0; i < loops.size(); ++i) {
    const std::string prefix = "/" + loops[i].name + "/";
    if (topic.compare(0, prefix.size(), prefix) != 0) continue;
    if (found && loops[i].name.size() <= loops[best].name.size()) continue;
    best = i;
    found = true;
  }
  if (!found) return false;
  *loop = best;
  *rest = topic.substr(loops[best].name.size() + 2);
  return true;
}

// The paper scenario of the package as found at run time (source tree or install space), so that
// no path of the build machine is compiled in.
std::string paperScenario() {
  const std::string share = ros::package::getPath("ncs_compensation");
  if (share.empty()) {
    throw IoError("package ncs_compensation",
                  "not found (ROS_PACKAGE_PATH): source setup.bash or give --scenario");
  }
  return share + "/config/paper_scenario.yaml";
}

// A message on a loop topic whose type is not the expected one: the bag is not of this project.
[[noreturn]] void wrongType(const std::string& bag, const rosbag::MessageInstance& m,
                            const char* expected) {
  throw ConfigError(bag + ": topic " + m.getTopic(), m.getDataType(),
                    std::string("must be of type ") + expected);
}

int run(int argc, char** argv) {
  const CliArgs args(argc, argv, {"bag", "output", "scenario", "sampling-period", "settle", "loop"},
                     {"quiet", "help"});
  if (args.has("help")) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional().front() + "'");
  const std::string bag_path = args.require("bag"), out = args.require("output");
  const std::string scenario_path =
      args.has("scenario") ? args.get("scenario", "") : paperScenario();
  const double period = args.getDouble("sampling-period", 0.02);
  if (!(period > 0.0))
    throw UsageError("--sampling-period: must be > 0 seconds, got " +
                     args.get("sampling-period", ""));
  const double settle = args.getDouble("settle", 1.2);
  const bool quiet = args.has("quiet");
  Scenario scenario = loadScenario(scenario_path);
  scenario.setSamplingPeriod(period,
                             "--sampling-period");  // a continuous plant is discretized for it
  std::vector<LoopSpec> loops;
  for (const std::string& text : args.getAll("loop"))
    loops.push_back(parseLoopSpec(text, "--loop"));
  if (loops.empty()) loops = defaultLoops();
  RunRecorder recorder(scenario, loops);

  rosbag::Bag bag;
  try {
    bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw IoError(bag_path, std::string("cannot be opened as a bag: ") + e.what());
  }
  rosbag::View view(bag);
  const size_t total = view.size();
  size_t read = 0, ignored = 0, after_settle = 0, decile = 0;
  bool complete = false;
  ros::Time cutoff;
  for (const rosbag::MessageInstance& m : view) {
    ++read;
    if (!quiet && read * 10 / total > decile) {
      decile = read * 10 / total;
      std::cerr << "bag_to_results: " << read << " / " << total << " messages (" << decile * 10
                << " %)\n";
    }
    size_t v;
    std::string rest;
    if (!splitTopic(m.getTopic(), loops, &v, &rest)) {
      ++ignored;
      continue;
    }
    // The live logger writes once the run is complete plus its settle time: what came later is
    // not in its files, so it is left out here too (and counted).
    const bool late = complete && settle >= 0.0 && m.getTime() > cutoff;
    if (rest == "plant/measurement") {
      const auto msg = m.instantiate<ncs_compensation::Measurement>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/Measurement");
      recorder.addMeasurement(v, *msg);
    } else if (rest == "controller/setpoint_used") {
      const auto msg = m.instantiate<ncs_compensation::SetpointChange>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/SetpointChange");
      recorder.addSetpointChange(v, *msg);
    } else if (rest == "actuator/applied") {
      const auto msg = instantiateApplied(m);  // either version
      if (!msg) wrongType(bag_path, m, "ncs_compensation/AppliedControl");
      recorder.addApplied(v, *msg);
    } else if (rest.size() > 9 && rest.compare(rest.size() - 9, 9, "/counters") == 0 &&
               std::count(counterNodes().begin(), counterNodes().end(),
                          rest.substr(0, rest.size() - 9))) {
      const auto msg = m.instantiate<ncs_compensation::Counters>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/Counters");
      if (late) {
        ++after_settle;
        continue;
      }
      recorder.addCounters(v, rest.substr(0, rest.size() - 9), *msg);
    } else if (rest.size() > 7 && rest.compare(rest.size() - 7, 7, "/events") == 0 &&
               std::count(proxyNodes().begin(), proxyNodes().end(),
                          rest.substr(0, rest.size() - 7))) {
      const auto msg = m.instantiate<ncs_compensation::ProxyEvent>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/ProxyEvent");
      if (late) {
        ++after_settle;
        continue;
      }
      recorder.addEvent(v, *msg);
    } else if (rest.size() > 9 && rest.compare(rest.size() - 9, 9, "/receipts") == 0 &&
               std::count(receiptNodes().begin(), receiptNodes().end(),
                          rest.substr(0, rest.size() - 9))) {
      const auto msg = m.instantiate<ncs_compensation::PacketReceipt>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/PacketReceipt");
      if (late) {
        ++after_settle;
        continue;
      }
      recorder.addReceipt(v, *msg);
    } else {
      ++ignored;
      continue;
    }
    if (!complete && recorder.complete()) {
      complete = true;
      cutoff = m.getTime() + ros::Duration(std::max(settle, 0.0));
    }
  }
  const size_t missing =
      recorder.writeResults(out, "ROS loop (bag_to_results from " + bag_path + ")");
  std::cerr
      << "bag_to_results: " << read << " messages read, " << ignored
      << " on other topics (not used), " << after_settle
      << " counters/events/receipts after the settle time (left out, like the live logger); wrote "
      << out << "\n";
  if (missing > 0) {
    std::cerr << "bag_to_results: " << missing
              << " logged instants missing from the bag (run incomplete)\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  return ncs::runTool(argc, argv, "bag_to_results", ncs::kUsage, ncs::run,
                      [](const std::exception& e, std::ostream& err) {
                        // Reading the records: the file ends early or a chunk is corrupt.
                        if (!dynamic_cast<const rosbag::BagException*>(&e)) return -1;
                        err << "bag_to_results: bag unreadable: " << e.what() << "\n";
                        return static_cast<int>(ncs::kExitIo);
                      });
}
