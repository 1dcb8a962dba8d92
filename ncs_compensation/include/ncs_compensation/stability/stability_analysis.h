/**
 * @file stability_analysis.h
 * @brief The stability analysis of a scenario as `check_stability` runs it: chain loading and
 *        checks, the exact nominal mean-square test, the LMI (18) margin and robustness margin,
 *        an optional certificate check, the Monte Carlo evidence, and the stability.yaml writer.
 */
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/expected_cost.h"
#include "ncs_compensation/stability/lmi_condition.h"
#include "ncs_compensation/stability/lmi_robustness.h"
#include "ncs_compensation/stability/monte_carlo.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {

/**
 * @brief Reads a delay chain from a fit.yaml-like file: top-level `states: [..]` and
 *        `transition_matrix: [[..]]`; every other key is ignored.
 * @throws ConfigError naming the file and key (P not stochastic, sizes, missing keys)
 */
MarkovChain loadChainFile(const std::string& path);

/**
 * @brief The chain must describe ages the extended model has modes for: every state in 0..m and
 *        no transition that raises the age by more than one (the buffer keeps the newest packet).
 * @throws ConfigError naming @p where
 */
void checkChainAgainstModel(const MarkovChain& chain, int m, const std::string& where);

struct StabilityOptions {
  Formulation formulation = Formulation::kDerived;
  bool robustness = true;  ///< run the γ bisection
  MsMethod ms_method = MsMethod::kKrylov;
  RobustnessOptions robustness_options;
  SdpSettings sdp;
  MonteCarloOptions monte_carlo;
  LmiVerdictOptions verdict;
  /// Also give the nominal mean-square test, (18) and γ of both loops that run, derived (the
  /// paper's compensation) and consistent, side by side (StabilityReport::modes_compared).
  bool compare_modes = false;
  /// Also the expected cost of the four loops (expected_cost.h) with these weights.
  std::optional<CostWeights> cost;
};

/// One loop's nominal mean-square test and (18) at the scenario's D, E1, E2, and its γ.
struct ModeFigures {
  Formulation formulation = Formulation::kDerived;
  MeanSquareResult nominal;
  LmiVerdict lmi_status = LmiVerdict::kInconclusive;  ///< LmiSolution::status
  std::optional<RobustnessResult> robustness;         ///< absent with robustness off
};

struct StabilityReport {
  std::string scenario_name;
  std::string scenario_file;
  std::string chain_source;  ///< "scenario delay section" or the --chain file
  MarkovChain chain;
  int n = 0, q = 0, m = 0, N = 0;
  Formulation formulation = Formulation::kDerived;
  MeanSquareResult nominal;  ///< exact test of the selected formulation's nominal modes
  LmiSolution lmi;
  LmiForm lmi_form = LmiForm::kReduced;  ///< the SDP that decided lmi (unless lmi.exact)
  bool uncertainty_free = false;         ///< no uncertainty reaches the loop (uncertaintyFree())
  std::optional<RobustnessResult> robustness;
  std::string certificate_file;  ///< empty when no certificate was checked
  std::optional<CertificateCheck> certificate;
  /// With the model of the loop itself: simulatedFormulation(formulation)
  MonteCarloResult monte_carlo;
  std::vector<ModeFigures> modes_compared;  ///< derived, consistent; empty without compare_modes
  std::string uncertainty_kind;
  std::optional<CostWeights> cost_weights;  ///< StabilityOptions::cost
  std::vector<SchemeCost> costs;            ///< the four loops' J; empty without cost
  /// The actuator's local_feedback fallback loop, on the plant host without the network:
  /// ρ(A − B K_fb) of the nominal model with K_fb = controller.fallback_K (config/actuator.yaml).
  double fallback_radius = 0.0;
  bool fallback_K_is_K = true;  ///< controller.fallback_K absent: K_fb = controller.K
  /// With the scenario's `estimator:` block: ρ((I − L C) A) of the steady-state Kalman filter,
  /// the estimate error's transition (docs/stability.md "With an estimator"); empty without it.
  std::optional<double> estimator_radius;
  double seconds = 0.0;  ///< wall time of the whole analysis

  /// Nominal mean-square stable and (18) verified feasible.
  bool stable() const { return nominal.stable() && lmi.status == LmiVerdict::kFeasible; }
};

/**
 * @brief Runs the whole analysis.
 * @param certificate_file empty for none
 * @throws ConfigError for inconsistent input, SolverError when CSDP fails
 */
StabilityReport analyseStability(const Scenario& scenario, const MarkovChain& chain,
                                 const std::string& chain_source,
                                 const std::string& certificate_file,
                                 const StabilityOptions& options);

/// Writes stability.yaml (keys: docs/stability.md); creates the parent directory.
void writeStabilityYaml(const std::string& path, const StabilityReport& report);
/// The readable report of check_stability.
void printStabilityReport(std::ostream& out, const StabilityReport& report);

}  // namespace ncs
