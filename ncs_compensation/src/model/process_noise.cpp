#include "ncs_compensation/model/process_noise.h"

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/rng.h"

namespace ncs {

Eigen::VectorXd standardNormal(uint64_t seed, uint64_t index, int size) {
  Rng rng = rngFor(seed, index);
  Eigen::VectorXd z(size);
  // Box-Muller with our own uniforms: std::normal_distribution differs between libraries.
  for (int i = 0; i < size; i += 2) {
    const double u1 = 1.0 - rng.uniform();  // (0, 1]: the logarithm stays finite
    const double u2 = rng.uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    z(i) = radius * std::cos(2.0 * M_PI * u2);
    if (i + 1 < size) z(i + 1) = radius * std::sin(2.0 * M_PI * u2);
  }
  return z;
}

Eigen::VectorXd ProcessNoise::at(int64_t k, int states) const {
  if (!enabled()) return Eigen::VectorXd::Zero(states);
  // A stream of its own: F(k)'s random draws use rngFor(seed, k ^ 2^63).
  return G * standardNormal(seed ^ 0x70726F636E6F6973ULL, static_cast<uint64_t>(k),
                            static_cast<int>(G.cols()));
}

ProcessNoise ProcessNoise::fromCovariance(const Eigen::MatrixXd& W, uint64_t seed,
                                          const std::string& where) {
  if (W.rows() != W.cols() || W.size() == 0) {
    throw ConfigError(where, shapeString(W), "must be a square covariance matrix");
  }
  if (!W.allFinite()) throw ConfigError(where, matrixString(W), "entries must be finite");
  const double scale = std::max(1.0, W.cwiseAbs().maxCoeff());
  if (!(W - W.transpose()).isZero(1e-9 * scale)) {
    throw ConfigError(where, matrixString(W), "must be symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(W);
  if (eig.eigenvalues().minCoeff() < -1e-9 * scale) {
    throw ConfigError(where, matrixString(W),
                      "must be positive semidefinite (smallest eigenvalue " +
                          formatDouble(eig.eigenvalues().minCoeff()) + ")");
  }
  ProcessNoise noise;
  noise.seed = seed;
  noise.G = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  return noise;
}

}  // namespace ncs
