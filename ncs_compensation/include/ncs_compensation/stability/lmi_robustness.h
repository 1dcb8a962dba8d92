/**
 * @file lmi_robustness.h
 * @brief The robustness margin γ of (18): the largest scaling of D, E1, E2 for which (18) holds.
 */
#pragma once

#include <Eigen/Dense>
#include <functional>

#include "ncs_compensation/stability/lmi_condition.h"

namespace ncs {

/// The robustness margin: the largest γ for which (18) holds with D, E1, E2 scaled by γ.
struct RobustnessResult {
  double gamma = 0.0;           ///< largest γ found feasible (0 when the nominal case is not)
  double gamma_infeasible = 0;  ///< smallest γ found not feasible (the bracket's upper end)
  bool nominal_feasible = false;
  bool capped = false;  ///< feasible up to the search limit: gamma is a lower bound
  int solves = 0;       ///< SDP solves (a γ the exact mean-square test decides needs none)
  double seconds = 0.0;
};

struct RobustnessOptions {
  double gamma_max = 1024.0;   ///< search limit
  double relative_tol = 1e-3;  ///< stop when (upper − lower) ≤ tol · upper
  LmiVerdictOptions verdict;   ///< form and tolerance of every solve
};

/**
 * @brief Bisection on γ (doubling from 1 first) for (18) built by @p data_at(γ). A solve that is
 *        not verified feasible counts as infeasible. γ = 0 is decided by the exact mean-square
 *        test, and an uncertainty that does not reach the loop gives γ = gamma_max (capped)
 *        without a solve, unless options.verdict.exact_when_decidable is false.
 */
RobustnessResult robustnessMargin(const std::function<LmiData(double)>& data_at,
                                  const SdpSettings& settings,
                                  const RobustnessOptions& options = RobustnessOptions{});

/// The same for the extended model with D, E1, E2 scaled by γ (ΔA = γD F γE1 scales by γ²).
RobustnessResult robustnessMargin(const PlantMatrices& plant, const Eigen::MatrixXd& K, int m,
                                  Formulation formulation, const MarkovChain& chain,
                                  const SdpSettings& settings,
                                  const RobustnessOptions& options = RobustnessOptions{});

}  // namespace ncs
