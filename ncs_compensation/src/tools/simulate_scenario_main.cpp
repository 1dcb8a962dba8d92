// Runs a scenario through the offline loop simulator and writes the results contract.
#include <iostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/evaluation/metrics.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/loop/scenario.h"

namespace {

const char* kUsage =
    "usage: simulate_scenario --scenario FILE [--out DIR] [--seed N] [--seeds SPEC]\n"
    "  --scenario FILE  scenario YAML (see config/paper_scenario.yaml)\n"
    "  --out DIR        results directory (default results/latest)\n"
    "  --seed N         seed of the age sequence (default: the scenario's seed)\n"
    "  --seeds SPEC     also run these seeds (e.g. 1-20) and write seeds_summary.{csv,md}\n"
    "exit codes: 0 written, 2 usage, 3 config, 4 I/O, 5 internal, 7 out of memory\n";

int run(int argc, char** argv) {
  const ncs::CliArgs args(argc, argv, {"scenario", "out", "seed", "seeds"}, {});
  const ncs::Scenario scenario = ncs::loadScenario(args.require("scenario"));
  const std::string out = args.get("out", "results/latest");
  const auto seed = static_cast<uint64_t>(args.getInt("seed", static_cast<int64_t>(scenario.seed)));
  const ncs::PlantModel plant = scenario.plantModel();
  const ncs::Predictor predictor = scenario.predictor();
  const ncs::RunInfo info{scenario.name, args.require("scenario"), seed, scenario.sampling_period_s,
                          "offline loop simulator (simulate_scenario)"};

  auto runSeed = [&](uint64_t s, std::vector<ncs::LoopResult>* results,
                     std::vector<ncs::RunMetrics>* metrics) {
    const std::vector<int64_t> ages = scenario.sampleAges(s);
    for (ncs::Variant v : ncs::allVariants()) {
      results->push_back(
          ncs::simulateLoop(v, plant, predictor, scenario.setpoint, ages, scenario.loopOptions()));
      metrics->push_back(ncs::computeMetrics(results->back()));
    }
  };

  std::vector<ncs::LoopResult> results;
  std::vector<ncs::RunMetrics> metrics;
  runSeed(seed, &results, &metrics);
  for (size_t i = 0; i < results.size(); ++i) ncs::writeTrajectory(out, results[i], metrics[i]);
  ncs::writeSummary(out, results, metrics, info);
  std::cout << "wrote " << out << "/summary.csv, summary.md and <variant>/trajectory.csv (seed "
            << seed << ")\n";

  if (args.has("seeds")) {
    std::vector<ncs::SeedMetrics> runs;
    for (int64_t s : ncs::parseIntegerSet(args.get("seeds", ""), "--seeds")) {
      if (s < 0) throw ncs::UsageError("--seeds: seeds must be >= 0, got " + std::to_string(s));
      std::vector<ncs::LoopResult> r;
      std::vector<ncs::RunMetrics> m;
      runSeed(static_cast<uint64_t>(s), &r, &m);
      for (size_t i = 0; i < r.size(); ++i)
        runs.push_back({static_cast<uint64_t>(s), r[i].variant, m[i]});
    }
    ncs::writeSeedSummary(out, runs, info);
    std::cout << "wrote " << out << "/seeds_summary.{csv,md} over "
              << runs.size() / ncs::allVariants().size() << " seeds\n";
  }
  return ncs::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return ncs::runTool(argc, argv, "simulate_scenario", kUsage, run);
}
