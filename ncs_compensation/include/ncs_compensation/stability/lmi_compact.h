/**
 * @file lmi_compact.h
 * @brief The robust condition behind (18) in its compact Lyapunov form, solved for the same
 *        verdict with far smaller SDP blocks.
 *
 * (18) is the congruence (P_i = S_i⁻¹, Q = G⁻¹) of (A.6), which comes from the robust decrease
 * Π_iᵀ S̄_i Π_i − S_i < 0 for all F̂ᵀF̂ ≤ I, S̄_i = Σ_j P_ij S_j (A.4). The S-procedure writes
 * the same robust decrease, for S_i > 0 and λ_i > 0, as
 *
 *         ⎡ Π̄_iᵀ S̄_i Π̄_i − S_i + λ_i Ê_iᵀ Ê_i    Π̄_iᵀ S̄_i D̂        ⎤
 *   F_i = ⎣  *                                  D̂ᵀ S̄_i D̂ − λ_i I ⎦ < 0,
 *
 * and by the matrix inversion lemma F_i < 0 at (S_i, λ_i) ⇔ M_i < 0 of (18) at
 * (P_i = S_i⁻¹, ε_i = 1/λ_i): the two are feasible for exactly the same data, so the verdict and
 * the robustness margin γ are those of (18). F_i is (N + (m+1)s1)-square where M_i is
 * (N + sN + (m+1)s2)-square, and S̄_i touches only the modes i reaches.
 *
 * Margin: t_c* = min t s.t. F_i ⪯ t I, S_j ⪰ 0, λ_i ≥ 0, Σ_j tr S_j ≤ 1. (S, λ) = 0 gives
 * t = 0, so t_c* ≤ 0 and t_c* < 0 ⇔ feasible. t_c* is this form's own number, not (18)'s t*.
 */
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "ncs_compensation/stability/csdp_solver.h"

namespace ncs {

struct LmiData;
struct LmiSolution;
struct LmiVerdictOptions;

/// F_i at (S_j, λ_i) for mode index @p i.
Eigen::MatrixXd compactLmiMatrix(const LmiData& data, int i, const std::vector<Eigen::MatrixXd>& S,
                                 double lambda);

/// The SDP of t_c* (variables t, λ_1..λ_s, the S_j(a, b), a ≤ b).
SdpProblem buildCompactMarginSdp(const LmiData& data);

/// A point of buildCompactMarginSdp(): t, S_j and λ_i.
struct CompactPoint {
  double t = 0.0;
  std::vector<Eigen::MatrixXd> S;
  Eigen::VectorXd lambda;
};
CompactPoint decodeCompactPoint(const LmiData& data, const Eigen::VectorXd& y);

/**
 * @brief Re-evaluates a compact-form point with Eigen: sets @p out's certificate (P_i = S_i⁻¹,
 *        ε_i = 1/λ_i, zero where S_i or λ_i is not positive) and its (18) check.
 * @return true when every S_i ≻ 0, λ_i > 0 and λ_max(F_i) < −@p tolerance
 */
bool verifyCompactPoint(const LmiData& data, const CompactPoint& point, double tolerance,
                        LmiSolution* out);

/**
 * @brief solveLmiMargin() in the compact form: "feasible" only when F_i, S_j and λ_i verify at
 *        the returned point (re-evaluated with Eigen). The certificate and its check are those
 *        of (18) at P_i = S_i⁻¹, ε_i = 1/λ_i; margin and lower_bound are t_c*.
 */
LmiSolution solveCompactMargin(const LmiData& data, const SdpSettings& settings,
                               const LmiVerdictOptions& verdict);

}  // namespace ncs
