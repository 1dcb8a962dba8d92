#include "ncs_compensation/stability/ms_stability.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {
namespace {

void validateModes(const std::vector<Eigen::MatrixXd>& modes, const MarkovChain& chain) {
  if (static_cast<int>(modes.size()) != chain.size()) {
    throw ConfigError("mean-square test modes", std::to_string(modes.size()) + " matrices",
                      "need one mode matrix per chain state (" + std::to_string(chain.size()) + ")");
  }
  for (size_t i = 0; i < modes.size(); ++i) {
    const std::string where = "mode " + std::to_string(chain.states()[i]);
    const Eigen::MatrixXd& Pi = modes[i];
    if (Pi.rows() == 0 || Pi.rows() != Pi.cols()) {
      throw ConfigError(where, shapeString(Pi), "mode matrices must be square and non-empty");
    }
    if (Pi.rows() != modes.front().rows()) {
      throw ConfigError(where, shapeString(Pi),
                        "all modes must have the size of the first (" + shapeString(modes.front()) + ")");
    }
    if (!Pi.allFinite()) throw ConfigError(where, matrixString(Pi), "entries must be finite");
  }
}

}  // namespace

Eigen::MatrixXd secondMomentOperator(const std::vector<Eigen::MatrixXd>& modes,
                                     const MarkovChain& chain) {
  validateModes(modes, chain);
  const Eigen::Index s = chain.size(), N = modes.front().rows(), N2 = N * N;
  const Eigen::MatrixXd& P = chain.transitionMatrix();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(s * N2, s * N2);
  for (Eigen::Index i = 0; i < s; ++i) {
    const Eigen::MatrixXd& Pi = modes[static_cast<size_t>(i)];
    // vec(Π Q Πᵀ) = (Π ⊗ Π) vec(Q) with column-major vec.
    Eigen::MatrixXd kron(N2, N2);
    for (Eigen::Index a = 0; a < N; ++a)
      for (Eigen::Index b = 0; b < N; ++b) kron.block(a * N, b * N, N, N) = Pi(a, b) * Pi;
    for (Eigen::Index j = 0; j < s; ++j) {
      if (P(i, j) != 0.0) T.block(j * N2, i * N2, N2, N2) = P(i, j) * kron;
    }
  }
  return T;
}

MeanSquareResult meanSquareStability(const std::vector<Eigen::MatrixXd>& modes, const MarkovChain& chain) {
  MeanSquareResult result;
  result.radius = spectralRadius(secondMomentOperator(modes, chain));
  for (const auto& Pi : modes) result.mode_radii.push_back(spectralRadius(Pi));
  result.stationary = chain.stationary();
  return result;
}

std::vector<Eigen::MatrixXd> nominalModes(const ExtendedModel& model, const MarkovChain& chain) {
  std::vector<Eigen::MatrixXd> modes;
  for (int r : chain.states()) modes.push_back(model.nominal(r));
  return modes;
}

}  // namespace ncs
