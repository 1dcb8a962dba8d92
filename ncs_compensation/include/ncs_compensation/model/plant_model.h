/**
 * @file plant_model.h
 * @brief The uncertain discrete plant of the paper, eq. (1), (3), (4).
 *
 *   X(k+1) = (A + ΔA(k)) X(k) + (B + ΔB(k)) U(k),   Y(k) = C X(k)            (1)
 *   [ΔA ΔB] = D F(k) [E1 E2]                                                  (3)
 *   Fᵀ(k) F(k) ≤ I                                                            (4)
 *
 * The nominal pair (A, B) is what the controller predicts with; D, E1, E2 and F(k) are the
 * uncertainty that only the simulated plant (and the robust stability test) sees. Time is the
 * sample index k; the sampling period does not enter the discrete model.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

namespace ncs {

/// The plant matrices. Dimensions: n states, q inputs, p outputs, D n×s1, E1 s2×n, E2 s2×q.
struct PlantMatrices {
  Eigen::MatrixXd A;   ///< n×n nominal state matrix
  Eigen::MatrixXd B;   ///< n×q nominal input matrix
  Eigen::MatrixXd C;   ///< p×n output matrix
  Eigen::MatrixXd D;   ///< n×s1 uncertainty input structure, eq. (3)
  Eigen::MatrixXd E1;  ///< s2×n uncertainty state structure, eq. (3)
  Eigen::MatrixXd E2;  ///< s2×q uncertainty input structure, eq. (3)

  int stateSize() const { return static_cast<int>(A.rows()); }
  int inputSize() const { return static_cast<int>(B.cols()); }
  int outputSize() const { return static_cast<int>(C.rows()); }
  int uncertaintyRows() const { return static_cast<int>(D.cols()); }   ///< s1
  int uncertaintyCols() const { return static_cast<int>(E1.rows()); }  ///< s2

  /**
   * @brief Checks dimensions and finiteness; throws ConfigError naming @p where + ".A" etc.
   * @param where prefix for the error location, e.g. "scenario.yaml: plant"
   */
  void validate(const std::string& where) const;
};

/// How F(k) of eq. (3) evolves. All kinds satisfy eq. (4), ‖F(k)‖₂ ≤ 1.
enum class UncertaintyKind {
  kZero,      ///< F(k) = 0: the plant is exactly the nominal model
  kSin,       ///< F(k) = sin(k)·I (the paper's §5), I the s1×s2 rectangular identity
  kConstant,  ///< F(k) = F0 for all k, with ‖F0‖₂ ≤ 1
  kRandom     ///< F(k) drawn per k from a seeded distribution, scaled so that ‖F(k)‖₂ ≤ 1
};

/// Parses "zero", "sin", "constant", "random"; throws ConfigError naming @p where otherwise.
UncertaintyKind parseUncertaintyKind(const std::string& text, const std::string& where);
std::string toString(UncertaintyKind kind);

/// Options of F(k).
struct UncertaintyOptions {
  UncertaintyKind kind = UncertaintyKind::kSin;
  Eigen::MatrixXd constant;  ///< F0 for kConstant (s1×s2)
  uint64_t seed = 1;         ///< stream for kRandom; F(k) depends on (seed, k) only
};

/**
 * @brief F(k) as a pure function of the sample index k (so the ROS plant and the offline simulator
 *        agree step by step whatever the order of evaluation).
 */
class Uncertainty {
 public:
  Uncertainty() = default;
  /// @throws ConfigError if the constant has the wrong size or norm > 1.
  Uncertainty(const UncertaintyOptions& options, int rows, int cols, const std::string& where);

  /// F(k), s1×s2. k counts from 0 at the start of a run (negative during warm-up).
  Eigen::MatrixXd at(int64_t k) const;
  const UncertaintyOptions& options() const { return options_; }

 private:
  UncertaintyOptions options_;
  int rows_ = 0;
  int cols_ = 0;
};

/// A continuous plant ẋ = A x + B u sampled with period T, its input applied at t_k + θT.
struct ContinuousPlant {
  Eigen::MatrixXd A;    ///< n×n
  Eigen::MatrixXd B;    ///< n×q
  double period_s = 0;  ///< T > 0
  double theta = 0;     ///< actuator phase θ ∈ [0, 1)
};

/// The true (uncertain) plant: eq. (1) with (3).
class PlantModel {
 public:
  PlantModel() = default;
  PlantModel(PlantMatrices matrices, Uncertainty uncertainty);
  /**
   * @brief A continuous plant integrated exactly over each period, the input switching from
   *        U(k−1) to U(k) at t_k + θT. @p matrices is its discrete model (discretization.h): the
   *        state is X = [x; U(k−1)] when θ > 0, x otherwise; D F(k) (E1 X + E2 U) is added to x
   *        at each sample (the uncertainty acts on the discrete model, as eq. 3).
   */
  PlantModel(PlantMatrices matrices, Uncertainty uncertainty, const ContinuousPlant& continuous);

  /**
   * @brief X(k+1) = (A + D F(k) E1) X(k) + (B + D F(k) E2) U(k); a continuous plant is integrated.
   *        With an operating point (setOperatingPoint) the matrices act on the deviations:
   *        X(k+1) = X_op + (A + D F(k) E1)(X(k) − X_op) + (B + D F(k) E2)(U(k) − u_op), X and U
   *        in physical units (X_op, u_op an equilibrium of the linearized plant).
   */
  Eigen::VectorXd step(const Eigen::VectorXd& x, const Eigen::VectorXd& u, int64_t k) const;
  /**
   * @brief The linearization point (scenario `operating_point`): @p x_op on the model state
   *        (n entries, [x_op; u_op] when augmented), @p u_op q entries, physical units. All zeros
   *        (the default) leaves step() exactly the unshifted eq. (1).
   * @throws std::invalid_argument when a size does not fit the model
   */
  void setOperatingPoint(const Eigen::VectorXd& x_op, const Eigen::VectorXd& u_op);
  /// Y(k) = C X(k).
  Eigen::VectorXd output(const Eigen::VectorXd& x) const { return m_.C * x; }

  /// X_op on the model state (zeros without an operating point): the rest state a run starts in.
  Eigen::VectorXd restState() const {
    return x_op_.size() ? x_op_ : Eigen::VectorXd::Zero(m_.stateSize());
  }
  /// u_op (zeros without an operating point): the input that keeps restState().
  Eigen::VectorXd restInput() const {
    return u_op_.size() ? u_op_ : Eigen::VectorXd::Zero(m_.inputSize());
  }
  const PlantMatrices& matrices() const { return m_; }
  const Uncertainty& uncertainty() const { return uncertainty_; }

 private:
  PlantMatrices m_;
  Uncertainty uncertainty_;
  bool continuous_ = false;
  // The exact flow over [t_k, t_k + θT) with U(k−1) and over [t_k + θT, t_k+1) with U(k).
  Eigen::MatrixXd early_Ad_, early_Bd_, late_Ad_, late_Bd_;
  // The operating point; empty when it is zero (step() then skips the shift, bit for bit).
  Eigen::VectorXd x_op_, u_op_;
  Eigen::VectorXd deviationStep(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                int64_t k) const;
};

}  // namespace ncs
