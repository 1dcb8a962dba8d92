// Replays a logged run (results dir) through the core loop simulator with its logged ages.
#include <cstdio>
#include <iostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/evaluation/replay.h"

namespace {

const char* kUsage =
    "usage: replay_check --scenario FILE --results DIR [--tolerance 1e-9] [--variants LIST]\n"
    "  Replays DIR/<variant>/{trajectory,ages}.csv through the loop simulator and prints the\n"
    "  largest relative differences. Exit 0 when every variant is within the tolerance and\n"
    "  applied the same ages, 1 otherwise.\n"
    "exit codes: 0 matches, 1 differs, 2 usage, 3 config, 4 I/O, 5 internal, 7 out of memory\n";

int run(int argc, char** argv) {
  const ncs::CliArgs args(argc, argv, {"scenario", "results", "tolerance", "variants"}, {});
  const ncs::Scenario scenario = ncs::loadScenario(args.require("scenario"));
  const std::string dir = args.require("results");
  const double tolerance = args.getDouble("tolerance", 1e-9);
  std::vector<ncs::Variant> variants = ncs::allVariants();
  if (args.has("variants")) {
    variants.clear();
    std::string list = args.get("variants", "") + ",";
    for (size_t at = 0, next; (next = list.find(',', at)) != std::string::npos; at = next + 1) {
      if (next > at)
        variants.push_back(ncs::parseVariant(list.substr(at, next - at), "--variants"));
    }
  }
  bool ok = true;
  std::printf("%-14s %6s %8s %14s %14s %s\n", "variant", "rows", "compared", "max_rel_err_x",
              "max_rel_err_u", "ages");
  for (ncs::Variant v : variants) {
    const ncs::ReplayReport r = ncs::replayVariant(scenario, dir, v);
    const bool pass =
        r.ages_equal && r.max_rel_error_x <= tolerance && r.max_rel_error_u <= tolerance;
    ok = ok && pass;
    std::printf("%-14s %6zu %8zu %14.3e %14.3e %s", ncs::toString(v).c_str(), r.rows,
                r.rows_compared, r.max_rel_error_x, r.max_rel_error_u,
                r.ages_equal ? "equal" : r.first_difference.c_str());
    // From a deadline miss on, the plant used an input the simulator has no packet for.
    if (r.first_deadline_miss_k)
      std::printf(" (compared up to the deadline miss at k = %ld)",
                  static_cast<long>(*r.first_deadline_miss_k));
    std::printf("\n");
  }
  std::printf("replay %s (tolerance %.1e)\n", ok ? "matches" : "DIFFERS", tolerance);
  return ok ? ncs::kExitOk : ncs::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  return ncs::runTool(argc, argv, "replay_check", kUsage, run);
}
