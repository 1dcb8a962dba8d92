/**
 * @file lmi_condition.h
 * @brief The robust stability condition (18) of the paper: its blocks, the margin t* by SDP,
 *        a check of a given certificate (P_i, ε_i), and the robustness margin γ.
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
#include <functional>
#include <string>
#include <vector>

#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/stability/csdp_solver.h"
#include "ncs_compensation/stability/extended_model.h"

namespace ncs {

class YamlReader;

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

/// M_i of (18) for mode index @p i (symmetric when the P_j are).
Eigen::MatrixXd lmiMatrix(const LmiData& data, int i, const std::vector<Eigen::MatrixXd>& P,
                          double epsilon);

/// P_i and ε_i for every mode, e.g. the paper's printed P1, P2, P3, ε1..ε3.
struct Certificate {
  std::vector<int> states;         ///< ages the P_i belong to
  std::vector<Eigen::MatrixXd> P;  ///< P_i, N×N
  Eigen::VectorXd epsilon;         ///< ε_i
};

/**
 * @brief Reads a certificate file: `modes: [{age: 1, epsilon: 0.0973, P: [[...], ...]}, ...]`
 *        (see config/paper_certificate.yaml).
 * @throws ConfigError naming file and key for missing keys, non-square P or bad values
 */
Certificate readCertificate(const YamlReader& root);

/// What checkCertificate() finds.
struct CertificateCheck {
  std::vector<double> max_eigenvalues;    ///< λ_max(M_i); (18) needs every one < 0
  std::vector<double> min_eigenvalues_P;  ///< λ_min(sym P_i); needs > 0
  std::vector<double> asymmetry;          ///< max |P_i − P_iᵀ| (0 for a symmetric P_i)
  bool satisfied = false;                 ///< every λ_max(M_i) < 0, every P_i > 0, every ε_i > 0
  /// With the given P_i but the best ε_i > 0 for each mode (λ_max(M_i) is convex in ε_i):
  std::vector<double> best_epsilon;
  std::vector<double> best_max_eigenvalues;
};

/**
 * @brief Evaluates (18) at the given (P_i, ε_i). A non-symmetric P_i is evaluated through its
 *        symmetric part (P_i + P_iᵀ)/2 and its asymmetry is reported.
 * @throws ConfigError naming @p where when the modes or sizes do not match the data
 */
CertificateCheck checkCertificate(const LmiData& data, const Certificate& certificate,
                                  const std::string& where, bool search_epsilon = false);

/// The margin t* and what the solver returned.
struct LmiSolution {
  std::string status;        ///< "feasible", "infeasible" or "inconclusive"
  double margin = 0.0;       ///< t* (the solver's t at its returned point)
  double lower_bound = 0.0;  ///< CSDP's primal objective: t* ≥ this (up to its accuracy)
  Certificate certificate;   ///< the returned P_i (Σ tr P_i = 1) and ε_i
  CertificateCheck check;    ///< (18) re-evaluated at that point with Eigen
  int solver_code = -1;      ///< CSDP return code (0 or 3)
  int variables = 0;         ///< SDP variables
  double seconds = 0.0;      ///< wall time of the isolated solve(s)
  /// Reduced form only: its point did not verify nor prove infeasibility, so this is the
  /// compact form's solution (seconds include both solves).
  bool fallback = false;
};

/// The solver's facts about one margin SDP (t*, its bound, code, size, time); status and the
/// certificate are left for the form that decodes the point.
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
  /// "feasible": every re-evaluated λ_max(M_i) < −tolerance (and P_i > 0, ε_i > 0);
  /// "infeasible": a full-accuracy solve (code 0) with t* and its lower bound ≥ −tolerance.
  double tolerance = 1e-7;
};

/// The SDP of t*, in CSDP's LMI form (variables t, ε_1..ε_s, the P_j entries but P_1(0,0)).
SdpProblem buildMarginSdp(const LmiData& data);
/// Inverse of buildMarginSdp()'s variable layout: t, and the (P_j, ε_j) of a point y.
Certificate decodeMarginPoint(const LmiData& data, const Eigen::VectorXd& y, double* t);

/**
 * @brief Solves for t*. "feasible" only when the returned point verifies (checkCertificate);
 *        "infeasible" only from a full-accuracy solve; "inconclusive" otherwise.
 * @throws SolverError from solveSdp()
 */
LmiSolution solveLmiMargin(const LmiData& data, const SdpSettings& settings,
                           const LmiVerdictOptions& verdict = LmiVerdictOptions{});

/// The robustness margin: the largest γ for which (18) holds with D, E1, E2 scaled by γ.
struct RobustnessResult {
  double gamma = 0.0;           ///< largest γ found feasible (0 when the nominal case is not)
  double gamma_infeasible = 0;  ///< smallest γ found not feasible (the bracket's upper end)
  bool nominal_feasible = false;
  bool capped = false;  ///< feasible up to the search limit: gamma is a lower bound
  int solves = 0;
  double seconds = 0.0;
};

struct RobustnessOptions {
  double gamma_max = 1024.0;   ///< search limit
  double relative_tol = 1e-3;  ///< stop when (upper − lower) ≤ tol · upper
  LmiVerdictOptions verdict;   ///< form and tolerance of every solve
};

/**
 * @brief Bisection on γ (doubling from 1 first) for (18) built by @p data_at(γ). A solve that is
 *        not verified feasible counts as infeasible.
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
