/**
 * @file cartpole.h
 * @brief The example lab plant's ROS-free core: a nonlinear cart-pole (pole on a cart on a rail,
 *        force on the cart), integrated with classical RK4, its energy and its linearization.
 *
 * State x = [p, φ, ṗ, φ̇]: cart position (m), pole angle from upright (rad), their rates; input the
 * force on the cart F (N). Uniform pole of half-length l (moment of inertia m l²/3 about its
 * centre), frictionless:
 *   φ̈ = (g sin φ − cos φ (F + m l φ̇² sin φ)/(M + m)) / (l (4/3 − m cos² φ/(M + m)))
 *   p̈ = (F + m l (φ̇² sin φ − φ̈ cos φ))/(M + m)
 */
#pragma once

#include <Eigen/Dense>

namespace ncs {

struct CartPoleParams {
  double cart_mass_kg = 1.0;   ///< M > 0
  double pole_mass_kg = 0.1;   ///< m > 0
  double half_length_m = 0.5;  ///< l > 0
  double gravity_m_s2 = 9.81;  ///< g > 0
};

/// ẋ of the nonlinear plant for force @p force_n.
Eigen::Vector4d cartPoleDerivative(const CartPoleParams& p, const Eigen::Vector4d& x,
                                   double force_n);
/// One classical Runge–Kutta 4 step of @p dt_s seconds with the force held constant.
Eigen::Vector4d cartPoleRk4(const CartPoleParams& p, const Eigen::Vector4d& x, double force_n,
                            double dt_s);
/// Total mechanical energy (J), potential zero at the pivot height; conserved when F = 0.
double cartPoleEnergy(const CartPoleParams& p, const Eigen::Vector4d& x);
/// The Jacobians A = ∂ẋ/∂x, B = ∂ẋ/∂F at the upright rest x = 0, F = 0 (exact, closed form).
void cartPoleLinearization(const CartPoleParams& p, Eigen::Matrix4d* A, Eigen::Vector4d* B);
/**
 * @brief Zero-order-hold discretization for period @p period_s: Ad = e^{A T}, Bd = ∫₀ᵀ e^{A τ} dτ
 * B, from the exponential of the block matrix [[A, B], [0, 0]] T.
 */
void zeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double period_s,
                   Eigen::MatrixXd* Ad, Eigen::MatrixXd* Bd);

}  // namespace ncs
