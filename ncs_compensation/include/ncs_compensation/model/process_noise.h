/**
 * @file process_noise.h
 * @brief Seeded process noise w(k) added to the plant state: X(k+1) = ... + w(k), beyond the
 *        paper's noise-free eq. (1).
 *
 * w(k) = G z(k) with z(k) ~ N(0, I_d) drawn from rngFor(seed, k), so a draw depends on (seed, k)
 * alone: the ROS plant and the offline loop simulator (and a replay) draw the same w(k) whatever
 * the order of evaluation. The covariance per sample is W = G Gᵀ (positive semidefinite).
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

namespace ncs {

struct ProcessNoise {
  Eigen::MatrixXd G;  ///< n × d factor of W = G Gᵀ (model state units per sample); empty: none
  uint64_t seed = 1;  ///< stream of the draws

  bool enabled() const { return G.size() > 0; }
  /// w(k), n entries (zeros when not enabled).
  Eigen::VectorXd at(int64_t k, int states) const;
  /**
   * @brief The noise with covariance @p W per sample (symmetric positive semidefinite, checked
   *        to 1e-9 relative); G = V Λ^½ from its eigen-decomposition.
   * @throws ConfigError naming @p where when W is not square, not symmetric, not finite or has a
   *         negative eigenvalue
   */
  static ProcessNoise fromCovariance(const Eigen::MatrixXd& W, uint64_t seed,
                                     const std::string& where);
};

/// A standard normal draw per entry of @p size from the generator of (seed, index).
Eigen::VectorXd standardNormal(uint64_t seed, uint64_t index, int size);

}  // namespace ncs
