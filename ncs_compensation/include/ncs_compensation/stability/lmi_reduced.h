/**
 * @file lmi_reduced.h
 * @brief The compact form of lmi_compact.h with each mode's Lyapunov matrix on the coordinates
 *        that mode's future actually depends on: the same strict feasibility, far fewer unknowns.
 *
 * The relevant coordinates D_r of mode r are the least sets with
 *   D_r ⊇ {c : Ê_r(:, c) ≠ 0} ∪ {c : Π̄_r(a, c) ≠ 0 for some a ∈ ∪_{j: P_rj > 0} D_j}.
 * In mode r, Z(k+1) restricted to the coordinates the next modes' D_j hold, and the uncertainty
 * output Ê_r Z(k), do not depend on Z(k)'s coordinates outside D_r. For the extended model
 * (Z = [X; e(k|k−m); …; e(k|k−1)]) with ages that grow by at most one a step, D_r is X and
 * e(k|k−1) … e(k|k−r): n(r+1) coordinates instead of n(m+1).
 *
 * Reduced LMI: S̃_j ≻ 0 on D_j, λ_i > 0 and F̃_i < 0, F̃_i being F_i of lmi_compact.h at
 * S_j = embed(S̃_j), restricted to D_i and to the columns of D̂ with a non-zero row in
 * ∪_{j: P_ij > 0} D_j (the rows and columns F_i then has besides are −λ_i I and 0). It is strictly
 * feasible exactly when the compact form (so (18)) is:
 * - compact ⇒ reduced: the Schur complements S̃_j = S_j / S_j(I_j, I_j) (I_j the other
 *   coordinates) satisfy it, and its margin is ≤ the compact one (t̃* ≤ t_c*);
 * - reduced ⇒ compact: S_j = embed(S̃_j) + δ W_j with W_j on I_j solving the Lyapunov recursion
 *   W_r = I + Π̄_r(:, I_r)ᵀ (Σ_j P_rj W_j) Π̄_r(:, I_r) of the dynamics outside the relevant
 *   coordinates (which they cannot feed back into) satisfies F_i < 0 for small δ > 0 when that
 *   recursion converges (finite for the extended model: those coordinates only shift out).
 * solveReducedMargin() builds that full point and verifies it with Eigen on F_i and (18); when
 * it does not verify and the reduced solve does not prove infeasibility, it solves the compact
 * form instead, so every verdict is one the compact form would give (up to the tolerance band).
 */
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "ncs_compensation/stability/csdp_solver.h"

namespace ncs {

struct LmiData;
struct LmiSolution;
struct LmiVerdictOptions;

/// Which coordinates each mode's reduced LMI keeps (indices into Z and into D̂'s columns).
struct ReducedStructure {
  std::vector<std::vector<int>> coordinates;  ///< D_r, sorted
  std::vector<std::vector<int>> inputs;       ///< columns of D̂ kept in F̃_r, sorted
  int variables() const;                      ///< 1 + s + Σ_j |D_j|(|D_j| + 1)/2
};

/// The least relevant sets D_r of @p data (exact zeros of Π̄_r, Ê_r, D̂ and P decide).
ReducedStructure reducedStructure(const LmiData& data);

/// The SDP of t̃* (variables t, λ_1..λ_s, the S̃_j(a, b), a ≤ b, local indices of D_j).
SdpProblem buildReducedMarginSdp(const LmiData& data, const ReducedStructure& structure);

/**
 * @brief The reduced solve with the verdict rules of solveCompactMargin(); margin and
 *        lower_bound are t̃* (the compact form's when it fell back to it: LmiSolution::fallback).
 * @throws SolverError from solveSdp()
 */
LmiSolution solveReducedMargin(const LmiData& data, const SdpSettings& settings,
                               const LmiVerdictOptions& verdict);

}  // namespace ncs
