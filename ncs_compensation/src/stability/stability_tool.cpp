#include "ncs_compensation/stability/stability_tool.h"

#include <algorithm>
#include <ostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/resource_bound.h"
#include "ncs_compensation/stability/lmi_reduced.h"
#include "ncs_compensation/stability/stability_analysis.h"

namespace ncs {
namespace {

const char* kUsage =
    "usage: check_stability --scenario FILE [--chain fit.yaml]\n"
    "                       [--formulation derived|paper|consistent]\n"
    "                       [--certificate FILE] [--output stability.yaml] [--require-stable]\n"
    "                       [--compare-modes]\n"
    "                       [--no-robustness] [--mc-paths N] [--mc-steps N] [--seed N]\n"
    "                       [--solver-timeout S] [--gamma-max G] [--gamma-tol T]\n"
    "                       [--lmi-form reduced|compact|reference] [--ms-method krylov|dense]\n"
    "                       [--always-sdp] [--cost [--Q M] [--R M] [--W M]]\n"
    "  --scenario FILE     plant, K, m and delay chain (see config/paper_scenario.yaml)\n"
    "  --chain FILE        delay chain from FILE (top-level states, transition_matrix; e.g. "
    "fit.yaml)\n"
    "                      instead of the scenario's delay section\n"
    "  --formulation F     the loop and its Pi(r): derived (default: the paper's compensation,\n"
    "                      proven against the loop simulation), paper (the printed Gamma(r_k) of\n"
    "                      eq. (14)) or consistent (the consistent actuator's loop, proven too)\n"
    "  --compare-modes     also give rho(T), (18) and gamma of both running loops, derived and\n"
    "                      consistent, side by side\n"
    "  --certificate FILE  check given P_i, eps_i against (18) (see "
    "config/paper_certificate.yaml)\n"
    "  --output FILE       write the results as YAML (e.g. results/latest/stability.yaml)\n"
    "  --require-stable    exit 1 unless nominally mean-square stable and (18) feasible\n"
    "  --no-robustness     skip the robustness-margin bisection over gamma\n"
    "  --mc-paths N        Monte Carlo paths (default 1000)\n"
    "  --mc-steps N        Monte Carlo steps per path (default 200)\n"
    "  --seed N            Monte Carlo seed (default: the scenario's seed)\n"
    "  --solver-timeout S  seconds per CSDP solve before it is killed (default 300)\n"
    "  --gamma-max G       robustness search limit (default 1024)\n"
    "  --gamma-tol T       relative width of the final gamma bracket (default 1e-3)\n"
    "  --lmi-form F        reduced (default: same verdict and gamma as (18), fewest unknowns),\n"
    "                      compact (the same on the full extended state; slow for m >= 8) or\n"
    "                      reference ((18) itself in P_i, eps_i; slow for m >= 5)\n"
    "  --ms-method M       krylov (default: matrix-free) or dense (the s N^2 operator, reference)\n"
    "  --always-sdp        solve (18)'s SDP also where the exact mean-square test decides it\n"
    "                      (no uncertainty reaching the loop, or rho(T) >= 1): for comparison\n"
    "  --cost              also the stationary E[x'Qx + u'Ru] per sample of the four loops under\n"
    "                      process noise of covariance W per sample (nominal plant, exact)\n"
    "  --Q M, --R M, --W M weights on the model state / input and the noise covariance on the\n"
    "                      model state, as [[..],[..]] (default: identities of n / q / n)\n"
    "exit codes: 0 analysed, 1 not stable (--require-stable), 2 usage, 3 config, 4 I/O,\n"
    "  5 internal, 6 solver failure, 7 out of memory\n";

int run(const CliArgs& args, std::ostream& out) {
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional().front() + "'");
  const std::string scenario_path = args.require("scenario");
  const Scenario scenario = loadScenario(scenario_path);
  StabilityOptions options;
  options.formulation = parseFormulation(args.get("formulation", "derived"), "--formulation");
  options.robustness = !args.has("no-robustness");
  options.compare_modes = args.has("compare-modes");
  options.verdict.form = parseLmiForm(args.get("lmi-form", "reduced"), "--lmi-form");
  options.ms_method = parseMsMethod(args.get("ms-method", "krylov"), "--ms-method");
  options.verdict.exact_when_decidable = !args.has("always-sdp");
  for (const char* name : {"Q", "R", "W"}) {
    if (args.has(name) && !args.has("cost"))
      throw UsageError(std::string("--") + name + " goes with --cost");
  }
  if (args.has("cost")) {
    const int n = scenario.plant.stateSize(), q = scenario.plant.inputSize();
    CostWeights w{matrixOption(args, "Q"), matrixOption(args, "R"), matrixOption(args, "W")};
    if (!w.Q.size()) w.Q = Eigen::MatrixXd::Identity(n, n);
    if (!w.R.size()) w.R = Eigen::MatrixXd::Identity(q, q);
    if (!w.W.size()) w.W = Eigen::MatrixXd::Identity(n, n);
    checkCostWeights(w, n, q, "--");
    options.cost = w;
  }
  options.monte_carlo.paths = args.getInt("mc-paths", 1000);
  options.monte_carlo.steps = args.getInt("mc-steps", 200);
  const int64_t seed = args.getInt("seed", static_cast<int64_t>(scenario.seed));
  if (seed < 0) throw UsageError("--seed: must be >= 0, got " + std::to_string(seed));
  options.monte_carlo.seed = static_cast<uint64_t>(seed);
  options.sdp.timeout_s = args.getDouble("solver-timeout", 300.0);
  if (!(options.sdp.timeout_s > 0.0)) throw UsageError("--solver-timeout: must be > 0 seconds");
  options.robustness_options.gamma_max = args.getDouble("gamma-max", 1024.0);
  if (!(options.robustness_options.gamma_max >= 1.0)) throw UsageError("--gamma-max: must be >= 1");
  options.robustness_options.relative_tol = args.getDouble("gamma-tol", 1e-3);
  if (!(options.robustness_options.relative_tol > 0.0 &&
        options.robustness_options.relative_tol < 1.0)) {
    throw UsageError("--gamma-tol: must be in (0, 1)");
  }
  MarkovChain chain = scenario.age_chain;
  std::string chain_source = "scenario delay section";
  if (args.has("chain")) {
    chain_source = args.get("chain", "");
    chain = loadChainFile(chain_source);
  }
  requireStabilitySizes(scenario, chain, options.ms_method, options.verdict.form,
                        options.formulation);
  const StabilityReport report =
      analyseStability(scenario, chain, chain_source, args.get("certificate", ""), options);
  printStabilityReport(out, report);
  if (args.has("output")) {
    writeStabilityYaml(args.get("output", ""), report);
    out << "wrote " << args.get("output", "") << "\n";
  }
  if (args.has("require-stable") && !report.stable()) return kExitFailure;
  return kExitOk;
}

}  // namespace

// The extended state Z has N = n(m+1) entries (eq. 12). The dense mean-square test builds the
// operator of the second moments, (modes N^2) x (modes N^2); the Krylov one keeps 40 basis
// tuples of modes N^2. CSDP's Schur complement is the square of the number of LMI unknowns:
// modes N(N+1)/2 for the compact and reference forms, the reduced structure's count for the
// reduced form (its fallback to the compact form is skipped when that one would not fit).
// Refused before any of them (or the model, for the structure) is allocated.
void requireStabilitySizes(const Scenario& scenario, const MarkovChain& chain, MsMethod ms_method,
                           LmiForm form, Formulation formulation) {
  const double n = scenario.plant.stateSize(), modes = chain.size();
  const double N = n * (scenario.m + 1.0);
  const double operator_side = modes * N * N;
  const double ms_bytes = ms_method == MsMethod::kDense ? 2.0 * 8.0 * operator_side * operator_side
                                                        : 8.0 * 45.0 * operator_side;
  std::string where = scenario.source;
  if (!where.empty() && where.back() == ':') where.pop_back();
  const std::string what =
      "extended size N = n(m+1) = " + formatDouble(N) + " with " + formatDouble(modes) + " modes: ";
  requireMemoryWithinBound(where + ": controller.m", std::to_string(scenario.m), ms_bytes,
                           what + "the mean-square test (" + toString(ms_method) + ")");
  double unknowns = modes * N * (N + 1.0) / 2.0;
  if (form == LmiForm::kReduced) {
    const LmiData d = makeLmiData(
        ExtendedModel(scenario.plant, scenario.K, scenario.m, formulation, where), chain);
    unknowns = reducedStructure(d).variables();
  }
  requireMemoryWithinBound(where + ": controller.m", std::to_string(scenario.m),
                           8.0 * unknowns * unknowns,
                           what + "the Schur complement of the LMI's " + formatDouble(unknowns) +
                               " unknowns (" + toString(form) + " form)");
}

int runCheckStability(int argc, char** argv, std::ostream& out, std::ostream& err) {
  const auto body = [&out](int count, char** values) {
    const CliArgs args(
        count, values,
        {"scenario", "chain", "formulation", "certificate", "output", "mc-paths", "mc-steps",
         "seed", "solver-timeout", "gamma-max", "gamma-tol", "lmi-form", "ms-method", "Q", "R",
         "W"},
        {"require-stable", "no-robustness", "compare-modes", "always-sdp", "cost", "help"});
    if (args.has("help")) {
      out << kUsage;
      return static_cast<int>(kExitOk);
    }
    return run(args, out);
  };
  return runTool(argc, argv, "check_stability", kUsage, body, err,
                 [](const std::exception& e, std::ostream& to) {
                   if (!dynamic_cast<const SolverError*>(&e)) return -1;
                   to << "check_stability: solver failure: " << e.what() << "\n";
                   return static_cast<int>(kExitSolver);
                 });
}

}  // namespace ncs
