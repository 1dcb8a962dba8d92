#include "ncs_plant/cartpole.h"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace ncs {

Eigen::Vector4d cartPoleDerivative(const CartPoleParams& p, const Eigen::Vector4d& x,
                                   double force_n) {
  const double M = p.cart_mass_kg, m = p.pole_mass_kg, l = p.half_length_m, g = p.gravity_m_s2;
  const double s = std::sin(x(1)), c = std::cos(x(1)), w = x(3);
  const double total = M + m;
  const double phi_dd =
      (g * s - c * (force_n + m * l * w * w * s) / total) / (l * (4.0 / 3.0 - m * c * c / total));
  const double p_dd = (force_n + m * l * (w * w * s - phi_dd * c)) / total;
  return Eigen::Vector4d(x(2), x(3), p_dd, phi_dd);
}

Eigen::Vector4d cartPoleRk4(const CartPoleParams& p, const Eigen::Vector4d& x, double force_n,
                            double dt_s) {
  const Eigen::Vector4d k1 = cartPoleDerivative(p, x, force_n);
  const Eigen::Vector4d k2 = cartPoleDerivative(p, x + 0.5 * dt_s * k1, force_n);
  const Eigen::Vector4d k3 = cartPoleDerivative(p, x + 0.5 * dt_s * k2, force_n);
  const Eigen::Vector4d k4 = cartPoleDerivative(p, x + dt_s * k3, force_n);
  return x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double cartPoleEnergy(const CartPoleParams& p, const Eigen::Vector4d& x) {
  const double M = p.cart_mass_kg, m = p.pole_mass_kg, l = p.half_length_m, g = p.gravity_m_s2;
  const double v = x(2), w = x(3), c = std::cos(x(1));
  // Pole centre velocity (v + l w cos φ, −l w sin φ) plus its rotation about the centre, m l² w²/6.
  const double kinetic =
      0.5 * (M + m) * v * v + m * l * v * w * c + (2.0 / 3.0) * m * l * l * w * w;
  return kinetic + m * g * l * c;
}

void cartPoleLinearization(const CartPoleParams& p, Eigen::Matrix4d* A, Eigen::Vector4d* B) {
  const double M = p.cart_mass_kg, m = p.pole_mass_kg, l = p.half_length_m, g = p.gravity_m_s2;
  const double total = M + m;
  const double den = l * (4.0 / 3.0 - m / total);  // l (4/3 − m/(M+m)) at φ = 0
  A->setZero();
  (*A)(0, 2) = 1.0;
  (*A)(1, 3) = 1.0;
  (*A)(3, 1) = g / den;                      // ∂φ̈/∂φ
  (*A)(2, 1) = -m * l * (*A)(3, 1) / total;  // ∂p̈/∂φ = −(m l/(M+m)) ∂φ̈/∂φ
  (*B) << 0.0, 0.0, 0.0, 0.0;
  (*B)(3) = -1.0 / (total * den);
  (*B)(2) = (1.0 - m * l * (*B)(3)) / total;
}

void zeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double period_s,
                   Eigen::MatrixXd* Ad, Eigen::MatrixXd* Bd) {
  const Eigen::Index n = A.rows(), q = B.cols();
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n + q, n + q);
  block.topLeftCorner(n, n) = A * period_s;
  block.topRightCorner(n, q) = B * period_s;
  const Eigen::MatrixXd e = block.exp();
  *Ad = e.topLeftCorner(n, n);
  *Bd = e.topRightCorner(n, q);
}

}  // namespace ncs
