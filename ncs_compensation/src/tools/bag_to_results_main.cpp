// bag_to_results: a recorded run (ncs.bag) turned into the results contract by the same
// RunRecorder as run_logger_node (README, "Reports and plots").
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>
#include <iostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/ros/bag/run_recorder.h"

namespace ncs {
namespace {

const char* kUsage =
    "usage: bag_to_results --bag FILE --output DIR [--scenario FILE] [--sampling-period S]\n"
    "                      [--settle S] [--quiet]\n"
    "  --bag FILE           a bag of a run (ncs run: results/latest/ncs.bag)\n"
    "  --output DIR         where the contract is written (summary.csv, <variant>/*.csv, summary.md)\n"
    "  --scenario FILE      the scenario of the run (default: the paper's)\n"
    "  --sampling-period S  T the run used, written into summary.md (default 0.02, as ncs run)\n"
    "  --settle S           like run_logger_node, keep counters and events received up to S seconds\n"
    "                       (bag time) after the run was complete (default 1.2; -1: keep all)\n"
    "  --quiet              no progress on stderr\n"
    "exit codes: 0 written, 1 written but instants missing, 2 usage, 3 config, 4 bag unreadable\n";

// The variant of a topic "/<variant>/<rest>", or false for a topic outside the loops.
bool splitTopic(const std::string& topic, Variant* variant, std::string* rest) {
  const size_t slash = topic.find('/', 1);
  if (topic.empty() || topic[0] != '/' || slash == std::string::npos) return false;
  const std::string name = topic.substr(1, slash - 1);
  for (Variant v : allVariants()) {
    if (toString(v) == name) {
      *variant = v;
      *rest = topic.substr(slash + 1);
      return true;
    }
  }
  return false;
}

// A message on a loop topic whose type is not the expected one: the bag is not of this project.
[[noreturn]] void wrongType(const std::string& bag, const rosbag::MessageInstance& m, const char* expected) {
  throw ConfigError(bag + ": topic " + m.getTopic(), m.getDataType(), std::string("must be of type ") + expected);
}

int run(const CliArgs& args) {
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional().front() + "'");
  const std::string bag_path = args.require("bag"), out = args.require("output");
  const std::string scenario_path = args.get("scenario", NCS_CONFIG_DIR "/paper_scenario.yaml");
  const double period = args.getDouble("sampling-period", 0.02);
  if (!(period > 0.0)) throw UsageError("--sampling-period: must be > 0 seconds, got " + args.get("sampling-period", ""));
  const double settle = args.getDouble("settle", 1.2);
  const bool quiet = args.has("quiet");
  Scenario scenario = loadScenario(scenario_path);
  scenario.setSamplingPeriod(period,
                             "--sampling-period");  // a continuous plant is discretized for it
  RunRecorder recorder(scenario, allVariants());

  rosbag::Bag bag;
  try {
    bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    std::cerr << "bag_to_results: cannot read " << bag_path << ": " << e.what() << "\n";
    return kExitIo;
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
      std::cerr << "bag_to_results: " << read << " / " << total << " messages (" << decile * 10 << " %)\n";
    }
    Variant v;
    std::string rest;
    if (!splitTopic(m.getTopic(), &v, &rest)) {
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
      const auto msg = m.instantiate<ncs_compensation::AppliedControl>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/AppliedControl");
      recorder.addApplied(v, *msg);
    } else if (rest.size() > 9 && rest.compare(rest.size() - 9, 9, "/counters") == 0 &&
               std::count(counterNodes().begin(), counterNodes().end(), rest.substr(0, rest.size() - 9))) {
      const auto msg = m.instantiate<ncs_compensation::Counters>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/Counters");
      if (late) { ++after_settle; continue; }
      recorder.addCounters(v, rest.substr(0, rest.size() - 9), *msg);
    } else if (rest.size() > 7 && rest.compare(rest.size() - 7, 7, "/events") == 0 &&
               std::count(proxyNodes().begin(), proxyNodes().end(), rest.substr(0, rest.size() - 7))) {
      const auto msg = m.instantiate<ncs_compensation::ProxyEvent>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/ProxyEvent");
      if (late) { ++after_settle; continue; }
      recorder.addEvent(v, *msg);
    } else if (rest.size() > 9 && rest.compare(rest.size() - 9, 9, "/receipts") == 0 &&
               std::count(receiptNodes().begin(), receiptNodes().end(), rest.substr(0, rest.size() - 9))) {
      const auto msg = m.instantiate<ncs_compensation::PacketReceipt>();
      if (!msg) wrongType(bag_path, m, "ncs_compensation/PacketReceipt");
      if (late) { ++after_settle; continue; }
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
  const size_t missing = recorder.writeResults(out, "ROS loop (bag_to_results from " + bag_path + ")");
  std::cerr << "bag_to_results: " << read << " messages read, " << ignored << " on other topics (not used), "
            << after_settle << " counters/events/receipts after the settle time (left out, like the live logger); wrote "
            << out << "\n";
  if (missing > 0) {
    std::cerr << "bag_to_results: " << missing << " logged instants missing from the bag (run incomplete)\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace
}  // namespace ncs

int main(int argc, char** argv) {
  try {
    const ncs::CliArgs args(argc, argv, {"bag", "output", "scenario", "sampling-period", "settle"}, {"quiet", "help"});
    if (args.has("help")) {
      std::cout << ncs::kUsage;
      return ncs::kExitOk;
    }
    return ncs::run(args);
  } catch (const ncs::UsageError& e) {
    std::cerr << "bag_to_results: " << e.what() << "\n" << ncs::kUsage;
    return ncs::kExitUsage;
  } catch (const ncs::ConfigError& e) {
    std::cerr << "bag_to_results: " << e.what() << "\n";
    return ncs::kExitConfig;
  } catch (const rosbag::BagException& e) {
    std::cerr << "bag_to_results: bag unreadable: " << e.what() << "\n";
    return ncs::kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "bag_to_results: " << e.what() << "\n";
    return ncs::kExitIo;
  }
}
