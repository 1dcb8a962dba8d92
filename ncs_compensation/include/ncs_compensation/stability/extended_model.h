/**
 * @file extended_model.h
 * @brief The extended model of the compensated loop, paper §4, eq. (10), (14)–(17), (A.2).
 *
 * Z(k) = [X(k); e(k|k−m); e(k|k−m+1); …; e(k|k−1)] ∈ R^{n(m+1)}            (10)
 * with e(k|k−i) = X(k) − X̂(k|k−i) and X̂ the controller's nominal prediction, eq. (7), (8):
 * X̂(s|s) = X(s), X̂(t+1|s) = (A − BK) X̂(t|s). The compensated actuator applies
 * U(k) = U(k|k−r_k) = −K X̂(k|k−r_k) (eq. 9, set-point h = 0), so for an age r_k ∈ 0..m
 *
 *   Z(k+1) = Π(r_k) Z(k),  Π(r) = Λ + Γ(r) L + D̂ F̂(k) (Ê1 + Ê2(r) L)                  (A.2)
 *
 * Block row 0 is X(k+1); block row b = 1..m is e(k+1|k+1−(m+1−b)). Derived from the definitions
 * (not copied from the print), every block row b < m reads
 *   e(k+1|k−(m−b)) = (ΔA − ΔBK) X + (A − BK) e(k|k−(m−b)) + (B + ΔB) K e(k|k−r_k)
 * and the last one, e(k+1|k) = (ΔA − ΔBK) X + (B + ΔB) K e(k|k−r_k) (e(k|k) = 0).
 *
 * Formulation::kDerived is that model; test_extended_model.cpp proves it against the loop
 * simulator to rounding. Formulation::kPaper follows the printed Γ(r_k) of eq. (14), whose last
 * block row is 0: it drops the nominal B K e(k|k−r_k) of e(k+1|k) (the first line of eq. (13)
 * has ΔBK where (B + ΔB)K is needed). Λ, L, D̂, F̂, Ê1 (§4 form) and Ê2(r) agree in both.
 * docs/stability.md lists the errata with the tests that back them.
 *
 * Formulation::kConsistent is the loop of the consistent actuator (loop/input_consistent.h, beyond
 * the paper): it applies U(k) = −K X̃(k|k−r_k) (h = 0) with X̃ integrated from X(s) by the nominal
 * model with the inputs really applied, X̃(t+1|s) = A X̃(t|s) + B U(t). Z holds
 * ẽ(k|k−i) = X(k) − X̃(k|k−i) in the same places, and from X(k+1) = (A + ΔA) X + (B + ΔB) U,
 * U = −K X + K ẽ(k|k−r_k):
 *   ẽ(k+1|k−(m−b)) = (ΔA − ΔBK) X + A ẽ(k|k−(m−b)) + ΔB K ẽ(k|k−r_k)     (b < m)
 *   ẽ(k+1|k)       = (ΔA − ΔBK) X + ΔB K ẽ(k|k−r_k)                      (ẽ(k|k) = 0)
 * The nominal error rows carry no feedback (the applied inputs are in X̃ itself), so Γ(r) keeps
 * block row 0 only: Λ, L, D̂, F̂, Ê1, Ê2(r) and the X row are those of kDerived. With F = 0 the
 * errors vanish after m steps whatever the ages: the loop is the delay-free one. Proven against
 * simulateLoop(Variant::kConsistent) in test_extended_model.cpp.
 */
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ncs_compensation/model/plant_model.h"

namespace ncs {

/// Which loop, and for the paper's compensated loop which Γ(r), the extended model describes.
enum class Formulation {
  kDerived,    ///< compensated loop, derived from §4's definitions, proven against the simulation
  kPaper,      ///< compensated loop, the printed Γ(r_k) of eq. (14) (last block row 0)
  kConsistent  ///< the consistent actuator's loop (Γ(r) = block row 0 only), proven likewise
};
/// "derived", "paper" or "consistent".
std::string toString(Formulation formulation);
/// Inverse of toString(); throws ConfigError naming @p where.
Formulation parseFormulation(const std::string& text, const std::string& where);
/// The formulation of the loop that really runs: kDerived for kPaper, else @p formulation.
Formulation simulatedFormulation(Formulation formulation);

class ExtendedModel {
 public:
  ExtendedModel() = default;
  /**
   * @param plant nominal A, B and the uncertainty structure D, E1, E2 (validated)
   * @param K     q×n state feedback
   * @param m     largest modelled age, ≥ 1 (Z holds e(k|k−m) … e(k|k−1))
   * @throws ConfigError naming @p where + ".K" / ".m" or the plant key for bad sizes or values
   */
  ExtendedModel(const PlantMatrices& plant, const Eigen::MatrixXd& K, int m,
                Formulation formulation, const std::string& where);

  int m() const { return m_; }
  int stateSize() const { return n_; }                ///< n
  int extendedSize() const { return n_ * (m_ + 1); }  ///< N = n(m+1), the size of Z
  Formulation formulation() const { return formulation_; }
  const PlantMatrices& plant() const { return plant_; }
  const Eigen::MatrixXd& K() const { return K_; }

  const Eigen::MatrixXd& Lambda() const { return lambda_; }  ///< Λ, N×N
  const Eigen::MatrixXd& L() const { return L_; }  ///< L = diag(K, …, K), (m+1)q×N, eq. (15)
  const Eigen::MatrixXd& Dhat() const { return Dhat_; }  ///< D̂ = diag(D, …, D), N×(m+1)s1
  const Eigen::MatrixXd& E1hat() const {
    return E1hat_;
  }  ///< Ê1, (m+1)s2×N, every block row [E1 0 … 0]
  /// Γ(r), N×(m+1)q; r ∈ 0..m (throws ConfigError otherwise).
  Eigen::MatrixXd Gamma(int r) const;
  /// Ê2(r), (m+1)s2×(m+1)q, every block row [−E2 δ(r−m)E2 … δ(r−1)E2].
  Eigen::MatrixXd E2hat(int r) const;
  /// F̂ = diag(F, …, F), (m+1)s1×(m+1)s2, for an s1×s2 F(k).
  Eigen::MatrixXd Fhat(const Eigen::MatrixXd& F) const;

  /// Λ + Γ(r)L: Π(r) of the nominal plant (ΔA = ΔB = 0).
  Eigen::MatrixXd nominal(int r) const;
  /// Ê1 + Ê2(r)L: the uncertainty output of mode r, (m+1)s2×N.
  Eigen::MatrixXd uncertaintyOutput(int r) const;
  /// Π(r) = Λ + Γ(r)L + D̂F̂(Ê1 + Ê2(r)L) for a given F(k), eq. (A.2).
  Eigen::MatrixXd Pi(int r, const Eigen::MatrixXd& F) const;

 private:
  void requireAge(int r) const;

  PlantMatrices plant_;
  Eigen::MatrixXd K_;
  int m_ = 1;
  int n_ = 0;
  int q_ = 0;
  Formulation formulation_ = Formulation::kDerived;
  Eigen::MatrixXd lambda_, L_, Dhat_, E1hat_;
};

/**
 * @brief Assembles Z(k) of eq. (10) from the loop's quantities.
 * @param x           X(k)
 * @param predictions X̂(k|k−i) for i = 1..m, in that order (predictions[i−1] = X̂(k|k−i))
 */
Eigen::VectorXd extendedState(const Eigen::VectorXd& x,
                              const std::vector<Eigen::VectorXd>& predictions);

/// The plant with D, E1 and E2 each multiplied by @p gamma (ΔA, ΔB scale by γ²).
PlantMatrices scaleUncertainty(const PlantMatrices& plant, double gamma);

}  // namespace ncs
