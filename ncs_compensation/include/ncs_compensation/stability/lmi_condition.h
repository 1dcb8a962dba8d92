/**
 * @file lmi_condition.h
 * @brief The robust stability condition (18) of the paper: its data, the verdict and the rule
 *        that decides it, and the margin solve in the chosen form. The parts live apart:
 *        lmi_certificate.h (a given (P_i, ε_i): reading and checking it), lmi_reference.h (the SDP
 *        of (18) itself), lmi_compact.h and lmi_reduced.h (the smaller equivalent SDPs),
 *        lmi_robustness.h (the robustness margin γ).
 *
 * For every mode i (an age r of the chain, the paper's P^r over 1..m) with Π̄_i = Λ + Γ_i L,
 * Ê_i = Ê1 + Ê2(i) L, W_i = [√P_i1 I … √P_is I] (N × sN) and Q = diag(P_1, …, P_s):
 *
 *         ⎡ −P_i   P_i Π̄_iᵀ W_i                 P_i Ê_iᵀ ⎤
 *   M_i = ⎢  *     −Q + ε_i W_iᵀ D̂ D̂ᵀ W_i       0        ⎥ < 0                          (18)
 *         ⎣  *      *                           −ε_i I   ⎦
 *
 * (18) is homogeneous in (P, ε), so its margin is defined with a normalization:
 *   t* = min t  s.t.  M_i ⪯ t I,  P_i ⪰ 0,  ε_i ≥ 0,  Σ_i tr P_i = 1,
 * and t* < 0 ⇔ (18) is strictly feasible. The trace constraint is eliminated (P_1(0,0) is
 * 1 − the other diagonal entries) so the SDP keeps a strict interior.
 *
 * For the extended model t* ≤ 0 always: a P_j concentrated on the e(k|k−m) coordinates (which
 * Π̄_r and Ê_r ignore for r ≠ m) with P_m = 0 and ε = 0 gives M_i ⪯ 0 for every mode. So an
 * infeasible (18) shows as t* = 0, not t* > 0: the verdicts are t* < −tol versus t* ≥ −tol.
 */
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/stability/csdp_solver.h"
#include "ncs_compensation/stability/extended_model.h"
#include "ncs_compensation/stability/lmi_certificate.h"

namespace ncs {

/// The matrices (18) is built from, one entry per mode in the chain's state order.
struct LmiData {
  std::vector<int> states;               ///< ages r of the modes
  Eigen::MatrixXd P;                     ///< transition matrix over the modes
  std::vector<Eigen::MatrixXd> nominal;  ///< Π̄_i = Λ + Γ_i L, N×N
  std::vector<Eigen::MatrixXd> output;   ///< Ê_i = Ê1 + Ê2(i) L, S2×N
  Eigen::MatrixXd Dhat;                  ///< D̂, N×S1

  int modes() const { return static_cast<int>(states.size()); }
  int N() const { return nominal.empty() ? 0 : static_cast<int>(nominal.front().rows()); }
  int blockSize() const;  ///< size of M_i: N + sN + S2
};

/// (18)'s data of @p model for the modes of @p chain (every state must be an age in 0..m).
LmiData makeLmiData(const ExtendedModel& model, const MarkovChain& chain);

/// What a margin solve says of (18).
enum class LmiVerdict {
  kFeasible,     ///< the returned point re-verifies with Eigen: (18) strictly feasible
  kInfeasible,   ///< a full-accuracy solve bounds the margin at ≥ −tolerance: not feasible
  kInconclusive  ///< neither (reduced accuracy, or a margin inside the tolerance band)
};
/// "feasible", "infeasible" or "inconclusive" (the text of the report and of stability.yaml).
std::string toString(LmiVerdict verdict);

/**
 * @brief The one rule every form decides by: kFeasible when @p point_verified (the form's
 *        Eigen re-check of its returned point passed); kInfeasible when a full-accuracy solve
 *        (CSDP code 0) gives a margin and a lower bound both ≥ −@p tolerance; kInconclusive
 *        otherwise.
 */
LmiVerdict decideLmiVerdict(bool point_verified, int solver_code, double margin, double lower_bound,
                            double tolerance);

/// The margin t* and what the solver returned.
struct LmiSolution {
  LmiVerdict status = LmiVerdict::kInconclusive;  ///< decideLmiVerdict() of this solve
  double margin = 0.0;                            ///< t* (the solver's t at its returned point)
  double lower_bound = 0.0;  ///< CSDP's primal objective: t* ≥ this (up to its accuracy)
  Certificate certificate;   ///< the returned P_i (Σ tr P_i = 1) and ε_i
  CertificateCheck check;    ///< (18) re-evaluated at that point with Eigen
  int solver_code = -1;      ///< CSDP return code (0 or 3)
  int variables = 0;         ///< SDP variables
  double seconds = 0.0;      ///< wall time of the isolated solve(s)
  /// Reduced form only: its point did not verify nor prove infeasibility, so this is the
  /// compact form's solution (seconds include both solves).
  bool fallback = false;
  /// Decided by the exact mean-square test without an SDP (exactLmiVerdict()): margin and
  /// lower_bound are then ρ(T) − 1, variables 0, solver_code −1, no certificate.
  bool exact = false;
};

/// The solver's facts about one margin SDP (t*, its bound, code, size, time); the verdict and
/// the certificate are left for the form that decodes the point.
LmiSolution solverFacts(const SdpProblem& problem, const SdpSolution& solution);

/// Which SDP decides (18): all give the same verdict and γ; only t* differs (lmi_compact.h,
/// lmi_reduced.h).
enum class LmiForm {
  kReduced,   ///< the compact form on each mode's relevant coordinates (default: fewest unknowns)
  kCompact,   ///< the compact Lyapunov form of lmi_compact.h (far smaller blocks than (18))
  kReference  ///< (18) itself in P_i, ε_i (buildMarginSdp), kept as the reference
};
/// "reduced", "compact" or "reference".
std::string toString(LmiForm form);
/// Inverse of toString(); throws ConfigError naming @p where.
LmiForm parseLmiForm(const std::string& text, const std::string& where);

/// Tolerance of the verdict, in units of the trace-normalized t (CSDP solves to ~1e-8).
struct LmiVerdictOptions {
  LmiForm form = LmiForm::kReduced;
  /// kFeasible: every re-evaluated λ_max(M_i) < −tolerance (and P_i > 0, ε_i > 0);
  /// kInfeasible: a full-accuracy solve (code 0) with t* and its lower bound ≥ −tolerance.
  double tolerance = 1e-7;
  /// Let the exact mean-square test decide where it can (exactLmiVerdict()); false always
  /// solves the SDP (the tools' --always-sdp, for comparison).
  bool exact_when_decidable = true;
};

/**
 * @brief (18) decided without an SDP where the exact nominal test settles it:
 *        - no uncertainty reaches the loop (D̂ = 0 or every Ê_i = 0, e.g. D, E1, E2 all zero):
 *          (18) is then the coupled Lyapunov inequality Π̄_iᵀ(Σ_j P_ij S_j)Π̄_i − S_i ≺ 0,
 *          S_i ≻ 0 (λ_i → ∞ for Ê = 0, λ_i → 0 for D̂ = 0 in the compact form), which is
 *          feasible exactly when ρ(T) < 1 (Costa, Fragoso, Marques, Discrete-Time Markov Jump
 *          Linear Systems, Thm. 3.9): kFeasible or kInfeasible by ρ(T);
 *        - ρ(T) ≥ 1 with uncertainty: (18) implies that inequality (its top-left block), so
 *          kInfeasible.
 * @return the decision (LmiSolution::exact), or nothing when an SDP must decide
 */
std::optional<LmiSolution> exactLmiVerdict(const LmiData& data);

/// True when no uncertainty reaches the loop: D̂ = 0 or every Ê_i = 0.
bool uncertaintyFree(const LmiData& data);

/**
 * @brief exactLmiVerdict() when it decides (and verdict.exact_when_decidable), else the
 *        margin SDP in @p verdict.form (lmi_reference.h, lmi_compact.h, lmi_reduced.h), each
 *        decided by decideLmiVerdict().
 * @throws SolverError from solveSdp()
 */
LmiSolution solveLmiMargin(const LmiData& data, const SdpSettings& settings,
                           const LmiVerdictOptions& verdict = LmiVerdictOptions{});

}  // namespace ncs
