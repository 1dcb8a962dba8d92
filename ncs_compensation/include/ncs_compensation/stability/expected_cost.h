/**
 * @file expected_cost.h
 * @brief The stationary expected cost J = E[x'Qx + u'Ru] per sample of the four loops (delay-free,
 *        uncompensated, compensated, consistent) under process noise, exactly, from the second
 *        moments of each loop's Markov jump linear model (beyond the paper; issue 28).
 *
 * Each loop on the nominal plant (ΔA = ΔB = 0, set-point h = 0) with process noise w(k) of
 * covariance W per sample, added to X(k+1) (loop/loop_simulator.h, model/process_noise.h), is a
 * jump linear system over the age chain r_k:
 *
 *   ξ(k+1) = Φ(r_k) ξ(k) + G w(k),   X(k) = C_x ξ(k),   U(k) = C_u(r_k) ξ(k).
 *
 * - delay_free: ξ = X, Φ = A − BK, G = I, C_u = −K (every mode alike).
 * - uncompensated (eq. 5, U(k) = −K X(k − r_k)): ξ = [X(k); X(k−1); …; X(k−M)], M the chain's
 *   largest age; Φ(r) has block row 0 = [A, 0, …] − BK at block r, then the shift; G = [I; 0; …];
 *   C_u(r) = −K at block r.
 * - compensated / consistent: ξ = Z of extended_model.h (derived / consistent formulation),
 *   Φ(r) = Π̄(r) = Λ + Γ(r)L; every block row gets w(k): X(k+1) does, and each error
 *   e(k+1|s) = X(k+1) − X̂(k+1|s) (ẽ likewise) has a prediction from s ≤ k that cannot know w(k),
 *   so G = [I; I; …; I]; U(k) = −K X̂(k|k−r) = −K X + K e(k|k−r), so C_u(r) = −K at block 0 and
 *   +K at the block of e(k|k−r) (r ≥ 1).
 *
 * With Q_j(k) = E[ξ(k) ξ(k)' 1{r_k = j}] and π the chain's stationary distribution,
 *   Q_j = Σ_i P_ij (Φ_i Q_i Φ_i' + π_i G W G'),      J = Σ_i tr((C_x'QC_x + C_u(i)'RC_u(i)) Q_i),
 * a linear system in the Q_i, solved when ρ(T) < 1 (mean-square stable); J = +∞ otherwise.
 * test_expected_cost.cpp checks each model against simulateLoop step by step and each J against a
 * Monte Carlo of the loop simulator.
 */
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/model/plant_model.h"

namespace ncs {

/// The weights of J and the noise covariance, on the model state (n) and the input (q).
struct CostWeights {
  Eigen::MatrixXd Q;  ///< n×n, symmetric positive semidefinite
  Eigen::MatrixXd R;  ///< q×q, symmetric positive semidefinite
  Eigen::MatrixXd W;  ///< n×n process-noise covariance per sample, symmetric PSD
};

/**
 * @brief Refuses weights of the wrong size or not symmetric positive semidefinite.
 * @throws ConfigError naming @p prefix + "Q" / "R" / "W", the value and the rule
 */
void checkCostWeights(const CostWeights& weights, int n, int q, const std::string& prefix);

/// ξ(k+1) = Φ(r_k) ξ(k) + G w(k), X = C_x ξ, U = C_u(r_k) ξ; one Φ and C_u per chain state.
struct JumpLinearModel {
  std::vector<Eigen::MatrixXd> Phi;
  std::vector<Eigen::MatrixXd> Cu;
  Eigen::MatrixXd Cx;
  Eigen::MatrixXd G;
};

/**
 * @brief The jump linear model of @p variant's loop (see the file comment) for the nominal
 *        @p plant, gain @p K, horizon m and the ages of @p chain (each in 0..m).
 * @throws ConfigError from ExtendedModel for bad sizes
 */
JumpLinearModel noisyLoopModel(Variant variant, const PlantMatrices& plant,
                               const Eigen::MatrixXd& K, int m, const MarkovChain& chain);

/// One loop's stationary cost.
struct SchemeCost {
  Variant variant = Variant::kCompensated;
  double ms_radius = 0.0;  ///< ρ(T) of its jump linear model; J is finite iff < 1
  double cost = 0.0;       ///< J per sample, +∞ when not mean-square stable
};

/**
 * @brief J of @p model on @p chain (ρ(T) first; +∞ when ≥ 1).
 * @throws SolverError when the second-moment equations do not converge to 1e-10 relative
 */
SchemeCost stationaryCost(const JumpLinearModel& model, const MarkovChain& chain,
                          const CostWeights& weights);

/// The four loops' costs in allVariants() order (weights checked first).
std::vector<SchemeCost> expectedCosts(const PlantMatrices& plant, const Eigen::MatrixXd& K, int m,
                                      const MarkovChain& chain, const CostWeights& weights);

}  // namespace ncs
