#include "ncs_compensation/stability/stability_analysis.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/estimation/steady_state_kalman.h"
#include "ncs_compensation/evaluation/results_writer.h"

namespace ncs {
namespace {

std::string listString(const std::vector<int>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
  return out + "]";
}

void emitDoubles(YAML::Emitter& out, const std::vector<double>& v) {
  emitVector(out, Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
}

std::string fixed(double v, int digits = 6) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

MarkovChain loadChainFile(const std::string& path) {
  const YamlReader root = YamlReader::fromFile(path);
  std::vector<int> states;
  for (int64_t v : root.getIntList("states")) states.push_back(static_cast<int>(v));
  const Eigen::MatrixXd P = root.getMatrix("transition_matrix");
  try {
    return MarkovChain(states, P, path);
  } catch (const ConfigError& e) {
    // MarkovChain names "<prefix>.transition_matrix"; these keys are at the file's top level.
    std::string where = e.where();
    if (where.rfind(path + ".", 0) == 0) where = path + ": " + where.substr(path.size() + 1);
    throw ConfigError(where, e.value(), e.rule());
  }
}

void checkChainAgainstModel(const MarkovChain& chain, int m, const std::string& where) {
  for (int r : chain.states()) {
    if (r < 0 || r > m) {
      throw ConfigError(where + ".states", listString(chain.states()),
                        "every state must be an age in 0..m = 0.." + std::to_string(m) +
                            " (m from the scenario's controller.m); age " + std::to_string(r) +
                            " has no mode in the extended model");
    }
  }
  std::string violation;
  if (!chain.respectsAgeStructure(&violation))
    throw ConfigError(where + ".transition_matrix", "(matrix)", violation);
}

StabilityReport analyseStability(const Scenario& scenario, const MarkovChain& chain,
                                 const std::string& chain_source,
                                 const std::string& certificate_file,
                                 const StabilityOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkChainAgainstModel(chain, scenario.m, chain_source);
  StabilityReport r;
  r.scenario_name = scenario.name;
  // Scenario::source is the YAML location ("file:"); reports want the plain path.
  r.scenario_file = scenario.source;
  if (!r.scenario_file.empty() && r.scenario_file.back() == ':') r.scenario_file.pop_back();
  r.chain_source = chain_source;
  r.chain = chain;
  r.formulation = options.formulation;
  const ExtendedModel model(scenario.plant, scenario.K, scenario.m, options.formulation,
                            r.scenario_file);
  r.n = model.stateSize();
  r.q = scenario.plant.inputSize();
  r.m = model.m();
  r.N = model.extendedSize();
  r.nominal = meanSquareStability(nominalModes(model, chain), chain, options.ms_method);
  const LmiData data = makeLmiData(model, chain);
  r.lmi = solveLmiMargin(data, options.sdp, options.verdict);
  r.lmi_form = options.verdict.form;
  r.uncertainty_free = uncertaintyFree(data);
  RobustnessOptions robustness = options.robustness_options;
  robustness.verdict = options.verdict;
  if (options.robustness) {
    r.robustness = robustnessMargin(scenario.plant, scenario.K, scenario.m, options.formulation,
                                    chain, options.sdp, robustness);
  }
  if (options.compare_modes) {
    for (Formulation f : {Formulation::kDerived, Formulation::kConsistent}) {
      ModeFigures figures;
      figures.formulation = f;
      if (f == options.formulation) {
        figures.nominal = r.nominal;
        figures.lmi_status = r.lmi.status;
        figures.robustness = r.robustness;
      } else {
        const ExtendedModel other(scenario.plant, scenario.K, scenario.m, f, r.scenario_file);
        figures.nominal = meanSquareStability(nominalModes(other, chain), chain, options.ms_method);
        figures.lmi_status =
            solveLmiMargin(makeLmiData(other, chain), options.sdp, options.verdict).status;
        if (options.robustness) {
          figures.robustness = robustnessMargin(scenario.plant, scenario.K, scenario.m, f, chain,
                                                options.sdp, robustness);
        }
      }
      r.modes_compared.push_back(std::move(figures));
    }
  }
  if (!certificate_file.empty()) {
    r.certificate_file = certificate_file;
    r.certificate = checkCertificate(data, readCertificate(YamlReader::fromFile(certificate_file)),
                                     certificate_file, true);
  }
  // The evidence propagates the loop that really runs: the derived model for the paper's print.
  const ExtendedModel loop(scenario.plant, scenario.K, scenario.m,
                           simulatedFormulation(options.formulation), r.scenario_file);
  const PlantModel plant = scenario.plantModel();
  MonteCarloOptions mc = options.monte_carlo;
  if (chain_source == "scenario delay section") mc.initial_index = scenario.initial_age_index;
  r.monte_carlo = monteCarloMeanSquare(loop, plant.uncertainty(), chain, mc);
  r.uncertainty_kind = toString(scenario.uncertainty.kind);
  if (options.cost) {
    r.cost_weights = options.cost;
    r.costs = expectedCosts(scenario.plant, scenario.K, scenario.m, chain, *options.cost);
  }
  r.fallback_radius = spectralRadius(scenario.plant.A - scenario.plant.B * scenario.fallback_K);
  r.fallback_K_is_K = scenario.fallback_K_is_K;
  if (scenario.hasEstimator()) {
    r.estimator_radius =
        SteadyStateKalman(scenario.kalmanModel(), r.scenario_file + ": estimator").errorRadius();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void writeStabilityYaml(const std::string& path, const StabilityReport& r) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "scenario" << YAML::Value << r.scenario_file;
  out << YAML::Key << "chain" << YAML::Value << r.chain_source;
  out << YAML::Key << "formulation" << YAML::Value << toString(r.formulation);
  out << YAML::Key << "m" << YAML::Value << r.m;
  out << YAML::Key << "extended_size" << YAML::Value << r.N;
  out << YAML::Key << "modes" << YAML::Value << YAML::Flow << r.chain.states();
  out << YAML::Key << "stationary" << YAML::Value;
  emitVector(out, r.nominal.stationary);
  out << YAML::Key << "stable" << YAML::Value << r.stable();
  out << YAML::Key << "ms_radius_nominal" << YAML::Value << formatDouble(r.nominal.radius);
  out << YAML::Key << "ms_stable_nominal" << YAML::Value << r.nominal.stable();
  out << YAML::Key << "mode_radii" << YAML::Value;
  emitDoubles(out, r.nominal.mode_radii);

  out << YAML::Key << "lmi" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "formulation" << YAML::Value << toString(r.formulation);
  out << YAML::Key << "form" << YAML::Value << toString(r.lmi_form);
  out << YAML::Key << "status" << YAML::Value << toString(r.lmi.status);
  out << YAML::Key << "decided_by" << YAML::Value << (r.lmi.exact ? "mean_square_test" : "sdp");
  out << YAML::Key << "fallback_to_compact" << YAML::Value << r.lmi.fallback;
  out << YAML::Key << "margin" << YAML::Value << formatDouble(r.lmi.margin);
  out << YAML::Key << "margin_lower_bound" << YAML::Value << formatDouble(r.lmi.lower_bound);
  out << YAML::Key << "robustness_gamma" << YAML::Value;
  if (r.robustness)
    out << formatDouble(r.robustness->gamma);
  else
    out << YAML::Null;
  if (r.robustness) {
    out << YAML::Key << "robustness_gamma_infeasible" << YAML::Value;
    if (std::isfinite(r.robustness->gamma_infeasible) && r.robustness->nominal_feasible)
      out << formatDouble(r.robustness->gamma_infeasible);
    else
      out << YAML::Null;
    out << YAML::Key << "robustness_capped" << YAML::Value << r.robustness->capped;
    out << YAML::Key << "robustness_solves" << YAML::Value << r.robustness->solves;
  }
  out << YAML::Key << "solver" << YAML::Value << "CSDP " + csdpVersion();
  out << YAML::Key << "solver_code" << YAML::Value << r.lmi.solver_code;
  out << YAML::Key << "solver_status" << YAML::Value << csdpReturnCodeText(r.lmi.solver_code);
  out << YAML::Key << "variables" << YAML::Value << r.lmi.variables;
  out << YAML::Key << "solve_time_s" << YAML::Value << formatDouble(r.lmi.seconds);
  out << YAML::Key << "verified_max_eigenvalues" << YAML::Value;
  emitDoubles(out, r.lmi.check.max_eigenvalues);
  out << YAML::EndMap;

  out << YAML::Key << "modes_compared" << YAML::Value << YAML::BeginSeq;
  for (const ModeFigures& f : r.modes_compared) {
    out << YAML::BeginMap << YAML::Key << "formulation" << YAML::Value << toString(f.formulation);
    out << YAML::Key << "ms_radius_nominal" << YAML::Value << formatDouble(f.nominal.radius);
    out << YAML::Key << "ms_stable_nominal" << YAML::Value << f.nominal.stable();
    out << YAML::Key << "lmi_status" << YAML::Value << toString(f.lmi_status);
    out << YAML::Key << "robustness_gamma" << YAML::Value;
    if (f.robustness)
      out << formatDouble(f.robustness->gamma);
    else
      out << YAML::Null;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "certificate" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "file" << YAML::Value;
  if (r.certificate)
    out << r.certificate_file;
  else
    out << YAML::Null;
  out << YAML::Key << "max_eigenvalues" << YAML::Value;
  emitDoubles(out, r.certificate ? r.certificate->max_eigenvalues : std::vector<double>{});
  out << YAML::Key << "satisfied" << YAML::Value;
  if (r.certificate)
    out << r.certificate->satisfied;
  else
    out << YAML::Null;
  if (r.certificate) {
    out << YAML::Key << "min_eigenvalues_P" << YAML::Value;
    emitDoubles(out, r.certificate->min_eigenvalues_P);
    out << YAML::Key << "asymmetry" << YAML::Value;
    emitDoubles(out, r.certificate->asymmetry);
    out << YAML::Key << "best_epsilon" << YAML::Value;
    emitDoubles(out, r.certificate->best_epsilon);
    out << YAML::Key << "best_max_eigenvalues" << YAML::Value;
    emitDoubles(out, r.certificate->best_max_eigenvalues);
  }
  out << YAML::EndMap;

  out << YAML::Key << "monte_carlo" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "paths" << YAML::Value << r.monte_carlo.paths;
  out << YAML::Key << "steps" << YAML::Value << r.monte_carlo.steps;
  out << YAML::Key << "final_mean_sq" << YAML::Value << formatDouble(r.monte_carlo.final_mean_sq);
  out << YAML::Key << "final_max_sq" << YAML::Value << formatDouble(r.monte_carlo.final_max_sq);
  out << YAML::Key << "seed" << YAML::Value << r.monte_carlo.seed;
  out << YAML::Key << "uncertainty" << YAML::Value << r.uncertainty_kind;
  out << YAML::Key << "checkpoints" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : r.monte_carlo.checkpoints) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "k" << YAML::Value << c.first << YAML::Key
        << "mean_sq" << YAML::Value << formatDouble(c.second) << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "note" << YAML::Value
      << "evidence only: a simulation cannot prove mean-square stability";
  out << YAML::EndMap;
  if (r.cost_weights) {
    // J per sample of each loop; .inf (YAML's infinity) when it is not mean-square stable.
    out << YAML::Key << "cost" << YAML::Value << YAML::BeginMap;
    for (const SchemeCost& c : r.costs) {
      out << YAML::Key << toString(c.variant) << YAML::Value
          << (std::isfinite(c.cost) ? formatDouble(c.cost) : std::string(".inf"));
    }
    out << YAML::EndMap;
    out << YAML::Key << "cost_ms_radius" << YAML::Value << YAML::BeginMap;
    for (const SchemeCost& c : r.costs)
      out << YAML::Key << toString(c.variant) << YAML::Value << formatDouble(c.ms_radius);
    out << YAML::EndMap;
    out << YAML::Key << "cost_weights" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "Q" << YAML::Value;
    emitMatrix(out, r.cost_weights->Q);
    out << YAML::Key << "R" << YAML::Value;
    emitMatrix(out, r.cost_weights->R);
    out << YAML::Key << "W" << YAML::Value;
    emitMatrix(out, r.cost_weights->W);
    out << YAML::EndMap;
  }
  out << YAML::Key << "fallback_loop" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "gain" << YAML::Value
      << (r.fallback_K_is_K ? "controller.K" : "controller.fallback_K");
  out << YAML::Key << "spectral_radius" << YAML::Value << formatDouble(r.fallback_radius);
  out << YAML::Key << "stable" << YAML::Value << (r.fallback_radius < 1.0);
  out << YAML::EndMap;
  if (r.estimator_radius) {
    out << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "error_spectral_radius" << YAML::Value << formatDouble(*r.estimator_radius);
    out << YAML::Key << "stable" << YAML::Value << (*r.estimator_radius < 1.0);
    out << YAML::EndMap;
  }
  out << YAML::Key << "analysis_time_s" << YAML::Value << formatDouble(r.seconds);
  out << YAML::EndMap;

  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) makeDirectories(parent.string());
  std::ofstream file(path);
  if (!file) throw IoError(path, "cannot be opened for writing");
  file << "# check_stability output (docs/stability.md describes every key)\n"
       << out.c_str() << "\n";
  if (!file) throw IoError(path, "writing failed");
}

void printStabilityReport(std::ostream& o, const StabilityReport& r) {
  const std::vector<int>& ages = r.chain.states();
  o << "Stability analysis: " << r.scenario_name << "\n"
    << "  scenario        " << r.scenario_file << "\n"
    << "  delay chain     " << r.chain_source << ", ages " << listString(ages) << ", stationary [";
  for (Eigen::Index i = 0; i < r.nominal.stationary.size(); ++i)
    o << (i ? ", " : "") << fixed(r.nominal.stationary(i), 4);
  o << "]\n"
    << "  extended model  Z = [X; e(k|k-m) .. e(k|k-1)], n = " << r.n << ", q = " << r.q
    << ", m = " << r.m << ", N = " << r.N << ", formulation " << toString(r.formulation) << "\n\n";

  o << "Nominal mean-square stability (exact, dA = dB = 0)\n"
    << "  rho((P' x I) blockdiag(Pi_i x Pi_i)) = " << fixed(r.nominal.radius) << "  -> "
    << (r.nominal.stable() ? "mean-square stable" : "NOT mean-square stable")
    << "\n  per-mode rho(Pi_i):";
  for (size_t i = 0; i < ages.size(); ++i) {
    o << "  age " << ages[i] << ": " << fixed(r.nominal.mode_radii[i]);
    if (r.nominal.stationary(static_cast<Eigen::Index>(i)) == 0.0)
      o << " (stationary probability 0)";
  }
  o << "\n\n";

  if (r.lmi.exact) {
    o << "Robust LMI (18), decided by the exact mean-square test (no SDP)\n";
    if (r.uncertainty_free) {
      o << "  no uncertainty reaches the loop (D, E1, E2 give D^ F^ E^ = 0): (18) is the coupled "
           "Lyapunov inequality, feasible iff rho(T) < 1";
    } else {
      o << "  rho(T) >= 1: (18) implies the coupled Lyapunov inequality, so it cannot hold";
    }
    o << "  -> " << toString(r.lmi.status) << "\n";
  } else {
    o << "Robust LMI (18), " << toString(r.lmi_form) << " form, CSDP " << csdpVersion() << " ("
      << r.lmi.variables << " variables, " << fixed(r.lmi.seconds, 3) << " s, "
      << csdpReturnCodeText(r.lmi.solver_code) << (r.lmi.fallback ? ", via the compact form" : "")
      << ")\n"
      << "  margin t* = " << fixed(r.lmi.margin) << " (lower bound " << fixed(r.lmi.lower_bound)
      << ", t* < 0 <=> (18) strictly feasible)  -> " << toString(r.lmi.status) << "\n";
  }
  if (r.robustness) {
    const RobustnessResult& g = *r.robustness;
    o << "  robustness margin: (18) holds with D, E1, E2 scaled by gamma up to ";
    if (!g.nominal_feasible) {
      o << "none (not even the nominal plant, gamma = 0)";
    } else if (g.capped) {
      o << ">= " << fixed(g.gamma) << " (search limit)";
    } else {
      o << "gamma = " << fixed(g.gamma) << " (fails at " << fixed(g.gamma_infeasible)
        << "); uncertainty x gamma^2 = " << fixed(g.gamma * g.gamma);
    }
    o << "  [" << g.solves << " solves, " << fixed(g.seconds, 3) << " s]\n";
  }
  o << "\n";

  if (!r.modes_compared.empty()) {
    o << "Compensation modes compared (the loops that run; (18) at the scenario's D, E1, E2)\n";
    for (const ModeFigures& f : r.modes_compared) {
      o << "  " << std::left << std::setw(11) << toString(f.formulation) << std::right
        << " rho(T) = " << fixed(f.nominal.radius) << " ("
        << (f.nominal.stable() ? "mean-square stable" : "NOT mean-square stable") << "), (18) "
        << toString(f.lmi_status) << ", gamma = ";
      if (!f.robustness)
        o << "not computed (--no-robustness)";
      else if (!f.robustness->nominal_feasible)
        o << "none";
      else
        o << (f.robustness->capped ? ">= " : "") << fixed(f.robustness->gamma);
      o << "\n";
    }
    o << "\n";
  }

  o << "Local fallback loop (actuator fallback local_feedback: u = -K_fb x(k) on the plant host, "
       "no network)\n"
    << "  K_fb = "
    << (r.fallback_K_is_K ? "controller.K (no controller.fallback_K)" : "controller.fallback_K")
    << "\n  rho(A - B K_fb) = " << fixed(r.fallback_radius) << "  -> "
    << (r.fallback_radius < 1.0 ? "stable" : "NOT stable") << "\n\n";
  if (r.estimator_radius) {
    // Block triangular: the estimate error evolves on its own (docs/stability.md).
    o << "Estimator (scenario estimator: steady-state Kalman filter on the plant host)\n"
      << "  rho((I - L C) A) = " << fixed(*r.estimator_radius) << "  -> "
      << (*r.estimator_radius < 1.0 ? "the estimate error decays: the nominal verdicts above hold "
                                      "for the loop with the estimator"
                                    : "NOT stable")
      << "\n\n";
  }

  if (r.certificate) {
    const CertificateCheck& c = *r.certificate;
    o << "Certificate " << r.certificate_file << " (formulation " << toString(r.formulation)
      << ")\n";
    for (size_t i = 0; i < ages.size(); ++i) {
      o << "  age " << ages[i] << ": lambda_max(M_i) = " << fixed(c.max_eigenvalues[i])
        << ", lambda_min(P_i) = " << fixed(c.min_eigenvalues_P[i]) << ", asymmetry "
        << fixed(c.asymmetry[i]) << "; best eps_i " << fixed(c.best_epsilon[i]) << " gives "
        << fixed(c.best_max_eigenvalues[i]) << "\n";
    }
    o << "  -> " << (c.satisfied ? "satisfies (18)" : "does NOT satisfy (18)") << "\n\n";
  }

  if (r.cost_weights) {
    o << "Expected cost J = E[x'Qx + u'Ru] per sample (nominal plant, process noise W per sample; "
         "exact second moments)\n"
      << "  Q = " << matrixString(r.cost_weights->Q) << ", R = " << matrixString(r.cost_weights->R)
      << ", W = " << matrixString(r.cost_weights->W) << "\n";
    for (const SchemeCost& c : r.costs) {
      o << "  " << std::left << std::setw(14) << toString(c.variant) << std::right << " J = "
        << (std::isfinite(c.cost) ? fixed(c.cost) : std::string("inf (not mean-square stable)"))
        << "  (rho(T) = " << fixed(c.ms_radius) << ")\n";
    }
    o << "\n";
  }

  const MonteCarloResult& mc = r.monte_carlo;
  o << "Monte Carlo E|Z_k|^2 (evidence only: a simulation cannot prove mean-square stability)\n"
    << "  " << mc.paths << " seeded paths (seed " << mc.seed << ") x " << mc.steps
    << " steps, F(k) = " << r.uncertainty_kind << ", "
    << toString(simulatedFormulation(r.formulation)) << " model, |Z_0| = 1:";
  for (const auto& c : mc.checkpoints) o << "  k=" << c.first << ": " << fixed(c.second, 4);
  o << "\n  largest |Z_" << mc.steps << "|^2 over the paths: " << fixed(mc.final_max_sq, 4)
    << "\n\n";
  o << "Verdict: nominal " << (r.nominal.stable() ? "mean-square stable" : "mean-square UNSTABLE")
    << "; robust stability "
    << (r.lmi.status == LmiVerdict::kFeasible
            ? "certified by (18)"
            : "NOT certified by (18) (" + toString(r.lmi.status) + ")")
    << "  [" << fixed(r.seconds, 3) << " s]\n";
}

}  // namespace ncs
