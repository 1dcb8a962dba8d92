// Seeded age log from a scenario's age chain, for bench_fit.sh: "k,age" lines, optionally with a
// fraction of the samples removed at random (the k column then marks the gaps).
//   generate_ages --scenario FILE --samples N --seed S --out FILE [--drop FRACTION]
#include <cstdio>
#include <iostream>
#include <string>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/loop/scenario.h"

int main(int argc, char** argv) {
  try {
    const ncs::CliArgs args(argc, argv, {"scenario", "samples", "seed", "out", "drop"}, {});
    const ncs::Scenario scenario = ncs::loadScenario(args.require("scenario"));
    const int64_t samples = args.getInt("samples", 1000000);
    const double drop = args.getDouble("drop", 0.0);
    if (samples < 2 || drop < 0.0 || drop >= 1.0)
      throw ncs::UsageError("--samples >= 2, --drop in [0, 1)");
    ncs::Rng path_rng(static_cast<uint64_t>(args.getInt("seed", 1)));
    ncs::Rng drop_rng(static_cast<uint64_t>(args.getInt("seed", 1)) + 1);
    const std::vector<int> ages = scenario.age_chain.samplePath(samples, path_rng);
    std::FILE* out = std::fopen(args.require("out").c_str(), "w");
    if (!out) throw std::runtime_error(args.require("out") + ": cannot be written");
    std::fputs("k,age\n", out);
    for (int64_t k = 0; k < samples; ++k) {
      if (drop > 0.0 && drop_rng.uniform() < drop) continue;
      std::fprintf(out, "%lld,%d\n", static_cast<long long>(k), ages[static_cast<size_t>(k)]);
    }
    if (std::fclose(out) != 0) throw std::runtime_error("writing failed");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "generate_ages: " << e.what() << "\n";
    return 2;
  }
}
