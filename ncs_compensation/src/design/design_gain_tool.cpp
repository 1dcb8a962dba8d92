#include "ncs_compensation/design/design_gain_tool.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/exit_codes.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/design/gain_design.h"
#include "ncs_compensation/evaluation/metrics.h"
#include "ncs_compensation/evaluation/results_writer.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/stability/isolated_call.h"
#include "ncs_compensation/stability/stability_analysis.h"
#include "ncs_compensation/stability/stability_tool.h"

namespace ncs {
namespace {

const char* kUsage =
    "usage: design_gain --scenario FILE --output gain.yaml [--chain fit.yaml] [--Q M] [--R M]\n"
    "                   [--search] [--max-evaluations N] [--formulation derived|paper|consistent]\n"
    "                   [--seeds SPEC] [--solver-timeout S] [--gamma-max G] [--gamma-tol T]\n"
    "                   [--objective gamma|cost] [--W M]\n"
    "  --scenario FILE        plant, K, m and delay chain (see config/paper_scenario.yaml)\n"
    "  --output FILE          gain.yaml: K, ms_radius, gamma (load it as controller.K: {file: "
    "..})\n"
    "  --chain FILE           delay chain from FILE (states, transition_matrix) instead of the\n"
    "                         scenario's delay section\n"
    "  --Q M, --R M           LQR weights as [[..],[..]] on the model state / input\n"
    "                         (default: identity of the model's state size / of q)\n"
    "  --search               search from the LQR gain for the best --objective\n"
    "  --objective O          gamma (default: the largest robustness margin of (18)) or cost\n"
    "                         (the smallest stationary E[x'Qx + u'Ru] per sample of the loop,\n"
    "                         with the LQR weights Q, R and process noise W; no SDP per step)\n"
    "  --W M                  process-noise covariance per sample on the model state for the cost\n"
    "                         (default: identity)\n"
    "  --max-evaluations N    gamma evaluations of the search, the start's included (default 40)\n"
    "  --formulation F        derived (default), paper or consistent (the consistent actuator's\n"
    "                         loop, also for the IAE), for the radius and gamma\n"
    "  --seeds SPEC           seeds of the mean IAE (default 1-20); IAE is also given for the\n"
    "                         scenario's seed; compensated (consistent) loop, same ages for every "
    "K\n"
    "                         (drawn from the scenario's delay section, also with --chain)\n"
    "  --solver-timeout S     seconds per CSDP solve (default 300)\n"
    "  --gamma-max G          gamma search limit (default 1024)\n"
    "  --gamma-tol T          relative width of the gamma bracket (default 1e-2)\n"
    "exit codes: 0 written, 2 usage, 3 config, 4 I/O, 5 internal, 6 solver failure,\n"
    "  7 out of memory\n";

/// One row of the comparison: a gain, its verdicts and its IAE on the common ages.
struct GainRow {
  std::string label;
  GainEvaluation eval;
  LmiVerdict lmi_status = LmiVerdict::kInconclusive;  ///< (18) at the model's uncertainty (γ = 1)
  double iae_seed = 0.0, iae_mean = 0.0;
};

// 5 significant digits: a readable table (gain.yaml keeps every digit).
std::string brief(double v) {
  std::ostringstream s;
  s << std::setprecision(5) << v;
  return s.str();
}

std::string brief(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += i ? ", [" : "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) out += (j ? ", " : "") + brief(m(i, j));
    out += "]";
  }
  return out + "]";
}

double loopIae(const Scenario& s, uint64_t seed, Variant variant) {
  return computeMetrics(simulateLoop(variant, s.plantModel(), s.predictor(), s.setpoint,
                                     s.sampleAges(seed), s.loopOptions()))
      .iae;
}

GainRow makeRow(const std::string& label, const GainEvaluation& eval, const Scenario& scenario,
                const MarkovChain& chain, const GainSearchOptions& options,
                const std::vector<int64_t>& seeds) {
  GainRow row{label, eval, LmiVerdict::kInconclusive, 0.0, 0.0};
  const Scenario s = withGain(scenario, eval.K, "design_gain: " + label + " K");
  if (options.objective == GainObjective::kCost) {
    // The search ran without SDPs; each reported gain still gets its γ.
    GainSearchOptions gamma = options;
    gamma.objective = GainObjective::kGamma;
    const GainEvaluation g = evaluateGain(scenario, chain, eval.K, gamma);
    row.eval.gamma = g.gamma;
    row.eval.capped = g.capped;
    row.eval.solves = g.solves;
  }
  const ExtendedModel model(s.plant, eval.K, s.m, options.formulation, label);
  row.lmi_status =
      solveLmiMargin(makeLmiData(model, chain), options.sdp, options.robustness.verdict).status;
  const Variant variant = designedLoop(options.formulation);
  row.iae_seed = loopIae(s, s.seed, variant);
  for (int64_t seed : seeds) row.iae_mean += loopIae(s, static_cast<uint64_t>(seed), variant);
  row.iae_mean /= static_cast<double>(seeds.size());
  return row;
}

void writeGainYaml(const std::string& path, const GainRow& row, const std::string& scenario,
                   const std::string& chain, const GainSearchOptions& options, int evaluations) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "K" << YAML::Value;
  emitMatrix(out, row.eval.K);
  out << YAML::Key << "ms_radius" << YAML::Value << formatDouble(row.eval.ms_radius);
  out << YAML::Key << "gamma" << YAML::Value << formatDouble(row.eval.gamma);
  out << YAML::Key << "gamma_capped" << YAML::Value << row.eval.capped;
  out << YAML::Key << "formulation" << YAML::Value << toString(options.formulation);
  out << YAML::Key << "objective" << YAML::Value << toString(options.objective);
  if (options.objective == GainObjective::kCost) {
    out << YAML::Key << "cost" << YAML::Value
        << (std::isfinite(row.eval.cost) ? formatDouble(row.eval.cost) : std::string(".inf"));
    out << YAML::Key << "W" << YAML::Value;
    emitMatrix(out, options.cost.W);
  }
  out << YAML::Key << "lmi_status" << YAML::Value << toString(row.lmi_status);
  out << YAML::Key << "design" << YAML::Value << row.label;
  out << YAML::Key << "Q" << YAML::Value;
  emitMatrix(out, options.cost.Q);
  out << YAML::Key << "R" << YAML::Value;
  emitMatrix(out, options.cost.R);
  out << YAML::Key << "evaluations" << YAML::Value << evaluations;
  out << YAML::Key << "scenario" << YAML::Value << scenario;
  out << YAML::Key << "chain" << YAML::Value << chain;
  out << YAML::EndMap;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) makeDirectories(parent.string());
  std::ofstream file(path);
  if (!file) throw IoError(path, "cannot be opened for writing");
  file << "# design_gain output (docs/stability.md \"Designing a gain\"); a scenario loads K with\n"
       << "# controller: {K: {file: <this file>}}\n"
       << out.c_str() << "\n";
  if (!file) throw IoError(path, "writing failed");
}

int run(const CliArgs& args, std::ostream& out) {
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional().front() + "'");
  const std::string scenario_path = args.require("scenario");
  const std::string output = args.require("output");
  GainSearchOptions options;
  options.formulation = parseFormulation(args.get("formulation", "derived"), "--formulation");
  const int64_t evaluations = args.getInt("max-evaluations", 40);
  if (evaluations < 1 || evaluations > 100000) {
    throw UsageError("--max-evaluations: must be in 1..100000, got " + std::to_string(evaluations));
  }
  options.max_evaluations = static_cast<int>(evaluations);
  options.sdp.timeout_s = args.getDouble("solver-timeout", 300.0);
  if (!(options.sdp.timeout_s > 0.0)) throw UsageError("--solver-timeout: must be > 0 seconds");
  options.robustness.gamma_max = args.getDouble("gamma-max", 1024.0);
  if (!(options.robustness.gamma_max >= 1.0)) throw UsageError("--gamma-max: must be >= 1");
  options.robustness.relative_tol = args.getDouble("gamma-tol", 1e-2);
  if (!(options.robustness.relative_tol > 0.0 && options.robustness.relative_tol < 1.0)) {
    throw UsageError("--gamma-tol: must be in (0, 1)");
  }
  const std::string seeds_spec = args.get("seeds", "1-20");
  if (integerSetSize(seeds_spec, "--seeds") > 10000)
    throw UsageError("--seeds: at most 10000 seeds");
  const std::vector<int64_t> seeds = parseIntegerSet(seeds_spec, "--seeds");
  for (int64_t s : seeds) {
    if (s < 0) throw UsageError("--seeds: seeds must be >= 0, got " + std::to_string(s));
  }
  const Eigen::MatrixXd Q_arg = matrixOption(args, "Q"), R_arg = matrixOption(args, "R");
  const Eigen::MatrixXd W_arg = matrixOption(args, "W");
  options.objective = parseGainObjective(args.get("objective", "gamma"), "--objective");
  if (args.has("W") && options.objective != GainObjective::kCost)
    throw UsageError("--W goes with --objective cost");

  const Scenario scenario = loadScenario(scenario_path);
  MarkovChain chain = scenario.age_chain;
  std::string chain_source = "scenario delay section";
  if (args.has("chain")) {
    chain_source = args.get("chain", "");
    chain = loadChainFile(chain_source);
  }
  checkChainAgainstModel(chain, scenario.m, chain_source);
  requireStabilitySizes(scenario, chain);

  const int n = scenario.plant.stateSize(), q = scenario.plant.inputSize();
  const Eigen::MatrixXd Q = Q_arg.size() ? Q_arg : Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd R = R_arg.size() ? R_arg : Eigen::MatrixXd::Identity(q, q);
  const Eigen::MatrixXd K_lqr = lqrGain(scenario, Q, R);
  options.cost = CostWeights{Q, R, W_arg.size() ? W_arg : Eigen::MatrixXd::Identity(n, n)};
  if (options.objective == GainObjective::kCost) checkCostWeights(options.cost, n, q, "--");

  std::vector<GainRow> rows;
  rows.push_back(makeRow("scenario", evaluateGain(scenario, chain, scenario.K, options), scenario,
                         chain, options, seeds));
  int used = 1;
  GainEvaluation lqr = evaluateGain(scenario, chain, K_lqr, options);
  GainEvaluation chosen = lqr;
  std::string chosen_label = "lqr";
  if (args.has("search")) {
    const GainSearchResult found = searchGain(scenario, chain, K_lqr, options);
    lqr = found.start;
    chosen = found.best;
    chosen_label = "search";
    used = found.evaluations;
  }
  rows.push_back(makeRow("lqr", lqr, scenario, chain, options, seeds));
  if (args.has("search"))
    rows.push_back(makeRow("search", chosen, scenario, chain, options, seeds));

  out << "design_gain: " << scenario.name << "\n"
      << "  model           " << (scenario.isAugmented() ? "augmented [x; U(k-1)]" : "discrete")
      << ", n = " << n << ", q = " << q << ", m = " << scenario.m << "\n"
      << "  chain           " << chain_source << "\n"
      << "  formulation     " << toString(options.formulation) << "\n"
      << "  LQR weights     Q = " << matrixString(Q) << ", R = " << matrixString(R) << "\n";
  if (args.has("search"))
    out << "  search          " << used << " evaluations of " << toString(options.objective)
        << " from the LQR gain\n";
  if (options.objective == GainObjective::kCost)
    out << "  cost            J = E[x'Qx + u'Ru] per sample of the "
        << toString(designedLoop(options.formulation))
        << " loop, process noise W = " << matrixString(options.cost.W) << "\n";
  out << "  IAE             " << toString(designedLoop(options.formulation)) << " loop, seed "
      << scenario.seed << " and mean over seeds " << seeds_spec << ", the same ages for every K\n";
  size_t width = 4;
  for (const GainRow& r : rows) width = std::max(width, brief(r.eval.K).size() + 2);
  out << std::left << "  " << std::setw(10) << "gain" << std::setw(width) << "K" << std::setw(11)
      << "ms_radius" << std::setw(14) << "(18) at g=1" << std::setw(10) << "gamma" << std::setw(10)
      << "IAE seed"
      << "IAE mean" << (options.objective == GainObjective::kCost ? "  J" : "") << "\n";
  for (const GainRow& r : rows) {
    out << "  " << std::setw(10) << r.label << std::setw(width) << brief(r.eval.K) << std::setw(11)
        << brief(r.eval.ms_radius) << std::setw(14) << toString(r.lmi_status) << std::setw(10)
        << (brief(r.eval.gamma) + (r.eval.capped ? "+" : "")) << std::setw(10) << brief(r.iae_seed)
        << brief(r.iae_mean);
    if (options.objective == GainObjective::kCost) out << "  " << brief(r.eval.cost);
    out << "\n";
  }
  std::string scenario_file = scenario.source;
  if (!scenario_file.empty() && scenario_file.back() == ':') scenario_file.pop_back();
  writeGainYaml(output, rows.back(), scenario_file, chain_source, options, used);
  out << "wrote " << output << " (" << chosen_label << " gain)\n";
  return kExitOk;
}

}  // namespace

int runDesignGain(int argc, char** argv, std::ostream& out, std::ostream& err) {
  const auto body = [&out](int count, char** values) {
    const CliArgs args(count, values,
                       {"scenario", "chain", "Q", "R", "output", "max-evaluations", "formulation",
                        "seeds", "solver-timeout", "gamma-max", "gamma-tol", "objective", "W"},
                       {"search", "help"});
    if (args.has("help")) {
      out << kUsage;
      return static_cast<int>(kExitOk);
    }
    return run(args, out);
  };
  return runTool(argc, argv, "design_gain", kUsage, body, err,
                 [](const std::exception& e, std::ostream& to) {
                   if (!dynamic_cast<const SolverError*>(&e)) return -1;
                   to << "design_gain: solver failure: " << e.what() << "\n";
                   return static_cast<int>(kExitSolver);
                 });
}

}  // namespace ncs
