/**
 * @file csdp_solver.h
 * @brief A semidefinite program in LMI form, solved by CSDP (Debian libsdp-dev) in an isolated
 *        child process (isolated_call.h). The only part of ncs that includes CSDP.
 *
 *   minimize cᵀy   subject to   F(y) = Σ_j y_j A_j − C ⪰ 0   (block diagonal)
 *
 * is CSDP's dual problem; its primal is max tr(C X) s.t. tr(A_j X) = c_j, X ⪰ 0, so tr(C X) of
 * a primal-feasible X is a lower bound on the minimum (weak duality).
 */
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ncs_compensation/stability/isolated_call.h"

namespace ncs {

enum class SdpBlockKind { kMatrix, kDiagonal };

struct SdpBlockShape {
  int size = 0;
  SdpBlockKind kind = SdpBlockKind::kMatrix;
};

/// One entry (i, j), i ≤ j, 0-based, of a symmetric block; (j, i) is implied.
struct SdpEntry {
  int block = 0;
  int i = 0;
  int j = 0;
  double value = 0.0;
};

struct SdpProblem {
  std::vector<SdpBlockShape> blocks;
  Eigen::VectorXd objective;             ///< c, one entry per variable
  std::vector<std::vector<SdpEntry>> A;  ///< A_j, one entry list per variable (no duplicates)
  std::vector<SdpEntry> C;               ///< the constant term

  int variables() const { return static_cast<int>(A.size()); }
  /// Throws ConfigError naming the variable/entry that breaks the rules CSDP relies on.
  void validate() const;
};

struct SdpSettings {
  double timeout_s = 300.0;  ///< the child is killed after this (SolverError)
  int max_iterations = 100;  ///< CSDP maxiter
  double tolerance = 1e-8;   ///< CSDP axtol, atytol and objtol
  /// false hands the data to CSDP unchecked: only for testing that its exit() is contained.
  bool check_input = true;
};

struct SdpSolution {
  int code = -1;                  ///< CSDP return code: 0 success, 3 partial success
  double primal_objective = 0.0;  ///< tr(C X): lower bound on the minimum
  double dual_objective = 0.0;    ///< cᵀy at the returned y
  Eigen::VectorXd y;
  double seconds = 0.0;  ///< wall time of the isolated solve
  std::string log;       ///< CSDP's printout (printlevel 1)
};

/// CSDP's meaning of an easy_sdp() return code.
std::string csdpReturnCodeText(int code);
/// The CSDP version this was built against: libsdp-dev's upstream version (e.g. "6.2.0").
std::string csdpVersion();

/**
 * @brief Solves @p problem with CSDP in a child process (fresh working directory holding the
 *        param.csdp written here, output captured).
 * @return the solution for return codes 0 and 3 (3: reduced accuracy, the caller decides)
 * @throws ConfigError for invalid data (when check_input), SolverError for any other return code,
 *         a CSDP exit(), a crash or a timeout
 */
SdpSolution solveSdp(const SdpProblem& problem, const SdpSettings& settings);

}  // namespace ncs
