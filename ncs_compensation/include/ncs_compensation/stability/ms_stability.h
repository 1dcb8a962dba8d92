/**
 * @file ms_stability.h
 * @brief Exact mean-square stability of a discrete Markov jump linear system.
 *
 * For Z(k+1) = Π(r_k) Z(k) with r_k a Markov chain over modes i = 1..s (P(i, j) = Pr{j | i}),
 * the second moments Q_j(k) = E[Z Zᵀ 1{r_k = j}] obey Q_j(k+1) = Σ_i P_ij Π_i Q_i(k) Π_iᵀ, i.e.
 *   vec Q(k+1) = T vec Q(k),   T = (Pᵀ ⊗ I) · blockdiag(Π_i ⊗ Π_i).
 * The system is mean-square stable (E‖Z_k‖² → 0 for every Z_0 and initial distribution) iff
 * ρ(T) < 1. This is necessary and sufficient, unlike the LMI (18), but only for the nominal plant
 * (ΔA = ΔB = 0) since it has no uncertainty F(k).
 *
 * Modes with zero probability need no special treatment: a mode no transition enters contributes
 * a zero block row to T (it cannot carry energy past its first step), and a transient mode is
 * still counted, as the definition is over every initial distribution.
 */
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ncs_compensation/model/markov_chain.h"
#include "ncs_compensation/stability/extended_model.h"

namespace ncs {

struct MeanSquareResult {
  double radius = 0.0;             ///< ρ(T); mean-square stable iff < 1
  std::vector<double> mode_radii;  ///< ρ(Π_i) per mode, in the chain's state order
  Eigen::VectorXd stationary;  ///< stationary probability of each mode (0 = never in steady state)
  bool stable() const { return radius < 1.0; }
};

/// How ρ(T) is computed; both give the same radius (to ~1e-12) and so the same verdict.
enum class MsMethod {
  kKrylov,  ///< matrix-free: Arnoldi on Q ↦ (Σ_i P_ij Π_i Q_i Π_iᵀ)_j, s·N³ work per step
  kDense    ///< eigenvalues of the dense T (s·N² square): the reference, cubic in s·N²
};
/// "krylov" or "dense".
std::string toString(MsMethod method);
/// Inverse of toString(); throws ConfigError naming @p where.
MsMethod parseMsMethod(const std::string& text, const std::string& where);

/// T = (Pᵀ ⊗ I) · blockdiag(Π_i ⊗ Π_i), s·N² square.
Eigen::MatrixXd secondMomentOperator(const std::vector<Eigen::MatrixXd>& modes,
                                     const MarkovChain& chain);

/**
 * @brief The exact test for given mode matrices Π_i (one per chain state, same order).
 * @throws ConfigError naming "mode <state>" when a Π_i is not square, sizes differ, entries are
 *         not finite or the count does not match the chain.
 */
MeanSquareResult meanSquareStability(const std::vector<Eigen::MatrixXd>& modes,
                                     const MarkovChain& chain, MsMethod method = MsMethod::kKrylov);

/**
 * @brief ρ(T) without forming T: restarted Arnoldi (Krylov dimension ≤ 40) on the second-moment
 *        map, started from T applied to Q_j = I. T maps the cone of PSD tuples into itself, so ρ(T)
 * is an eigenvalue with a PSD eigenvector whose left partner is PSD too; the start tr-pairs with it
 * positively, so the Krylov space always holds ρ's direction. Stops when the Ritz residual of the
 * largest-modulus Ritz value is ≤ 1e-13 · ρ.
 */
double secondMomentRadius(const std::vector<Eigen::MatrixXd>& modes, const MarkovChain& chain);

/// The nominal extended model's modes Λ + Γ(r)L for r = the chain's states (ages).
std::vector<Eigen::MatrixXd> nominalModes(const ExtendedModel& model, const MarkovChain& chain);

}  // namespace ncs
