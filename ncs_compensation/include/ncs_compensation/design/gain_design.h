/**
 * @file gain_design.h
 * @brief Gain design for a scenario (issue 16 item 5): the discrete LQR gain on the scenario's
 *        model, its evaluation by the stability analysis of check_stability (nominal mean-square
 *        radius, LMI (18) verdict, robustness margin γ of (18)) and IAE of the loop, and a
 *        derivative-free search for the K that maximizes γ.
 */
#pragma once

#include <Eigen/Dense>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/expected_cost.h"
#include "ncs_compensation/stability/lmi_robustness.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {

/**
 * @brief The discrete LQR gain (estimation/riccati.h) for the scenario's model x(k+1) = A x + B u:
 * the plant's discrete A, B, i.e. the augmented pair on [x; U(k−1)] for a continuous plant with
 *        actuator_phase > 0 (the gain is then q×(n+q)).
 * @param Q empty for the default I (model state size); @param R empty for the default I (q×q)
 * @throws ConfigError from discreteLqr()
 */
Eigen::MatrixXd lqrGain(const Scenario& scenario, const Eigen::MatrixXd& Q,
                        const Eigen::MatrixXd& R);

/**
 * @brief The scenario with controller.K replaced by @p K (q×n, or q×(n+q) for an augmented
 *        model), N = auto recomputed for it.
 * @throws ConfigError naming @p where for a gain of the wrong shape
 */
Scenario withGain(const Scenario& scenario, const Eigen::MatrixXd& K, const std::string& where);

/// What searchGain() optimizes.
enum class GainObjective {
  kGamma,  ///< the largest robustness margin γ of (18)
  kCost    ///< the smallest expected cost J of the designed loop (expected_cost.h)
};
/// "gamma" or "cost".
std::string toString(GainObjective objective);
/// Inverse of toString(); throws ConfigError naming @p where.
GainObjective parseGainObjective(const std::string& text, const std::string& where);

/// The loop a gain of @p formulation runs in: the consistent actuator's, else the paper's.
Variant designedLoop(Formulation formulation);

struct GainSearchOptions {
  Formulation formulation = Formulation::kDerived;
  MsMethod ms_method = MsMethod::kKrylov;
  SdpSettings sdp;
  /// γ bisection of every evaluation; the search default is coarser than check_stability's.
  RobustnessOptions robustness{1024.0, 1e-2, LmiVerdictOptions{}};
  int max_evaluations = 40;   ///< γ evaluations of the search, the start's included
  double initial_step = 0.2;  ///< first pattern step, relative to |K_ij| (to ‖K‖ for K_ij = 0)
  double min_step = 1e-3;     ///< stop when every relative step is below this
  GainObjective objective = GainObjective::kGamma;
  CostWeights cost;  ///< Q, R, W of J (objective kCost): the LQR weights and the noise
};

/// One gain and its stability figures.
struct GainEvaluation {
  Eigen::MatrixXd K;
  double ms_radius = 0.0;  ///< nominal mean-square radius (stable iff < 1)
  double gamma = 0.0;      ///< verified robustness margin of (18); 0 when ms_radius ≥ 1
  bool capped = false;     ///< γ reached the search limit: a lower bound
  int solves = 0;          ///< CSDP solves of the γ bisection
  /// J of designedLoop() (objective kCost; +∞ when not mean-square stable), else not computed.
  double cost = std::numeric_limits<double>::infinity();
};

/// The search's figure of merit, larger is better: γ, or −J.
double score(const GainEvaluation& evaluation, GainObjective objective);

/**
 * @brief Nominal mean-square radius and, for objective kGamma, the robustness γ of the scenario's
 *        model with gain @p K (the CSDP bisection is skipped, γ = 0, when the nominal loop is not
 *        mean-square stable); for kCost, J of designedLoop() instead (no SDP).
 * @throws SolverError from CSDP
 */
GainEvaluation evaluateGain(const Scenario& scenario, const MarkovChain& chain,
                            const Eigen::MatrixXd& K, const GainSearchOptions& options);

struct GainSearchResult {
  GainEvaluation start;
  GainEvaluation best;   ///< score(best) ≥ score(start) always
  int evaluations = 0;   ///< evaluateGain calls, the start's included
  int improvements = 0;  ///< accepted steps
};

/**
 * @brief Compass (pattern) search over the entries of K for the best score() (largest γ, or
 *        smallest J): from @p K0, each entry in turn is moved by ± its step; a strictly better
 *        score is accepted at once; after a sweep
 *        without improvement every step is halved. Stops at options.max_evaluations or when the
 *        steps are below options.min_step. Derivative-free because γ is the result of a bisection
 *        over SDP feasibility (piecewise constant at the bisection's resolution).
 * @throws SolverError from CSDP
 */
GainSearchResult searchGain(const Scenario& scenario, const MarkovChain& chain,
                            const Eigen::MatrixXd& K0, const GainSearchOptions& options);

}  // namespace ncs
