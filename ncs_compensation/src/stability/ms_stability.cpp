#include "ncs_compensation/stability/ms_stability.h"

#include <algorithm>
#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {
namespace {

void validateModes(const std::vector<Eigen::MatrixXd>& modes, const MarkovChain& chain) {
  if (static_cast<int>(modes.size()) != chain.size()) {
    throw ConfigError(
        "mean-square test modes", std::to_string(modes.size()) + " matrices",
        "need one mode matrix per chain state (" + std::to_string(chain.size()) + ")");
  }
  for (size_t i = 0; i < modes.size(); ++i) {
    const std::string where = "mode " + std::to_string(chain.states()[i]);
    const Eigen::MatrixXd& Pi = modes[i];
    if (Pi.rows() == 0 || Pi.rows() != Pi.cols()) {
      throw ConfigError(where, shapeString(Pi), "mode matrices must be square and non-empty");
    }
    if (Pi.rows() != modes.front().rows()) {
      throw ConfigError(
          where, shapeString(Pi),
          "all modes must have the size of the first (" + shapeString(modes.front()) + ")");
    }
    if (!Pi.allFinite()) throw ConfigError(where, matrixString(Pi), "entries must be finite");
  }
}

/// (T x) for x = the column-major vec of the tuple (Q_1, …, Q_s).
Eigen::VectorXd applySecondMoment(const std::vector<Eigen::MatrixXd>& modes,
                                  const Eigen::MatrixXd& P, const Eigen::VectorXd& x) {
  const Eigen::Index s = P.rows(), N = modes.front().rows(), N2 = N * N;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  for (Eigen::Index i = 0; i < s; ++i) {
    const Eigen::MatrixXd& Pi = modes[static_cast<size_t>(i)];
    const Eigen::MatrixXd image =
        Pi * Eigen::Map<const Eigen::MatrixXd>(x.data() + i * N2, N, N) * Pi.transpose();
    for (Eigen::Index j = 0; j < s; ++j) {
      if (P(i, j) != 0.0)
        y.segment(j * N2, N2) += P(i, j) * Eigen::Map<const Eigen::VectorXd>(image.data(), N2);
    }
  }
  return y;
}

}  // namespace

std::string toString(MsMethod method) {
  return method == MsMethod::kDense ? "dense" : "krylov";
}

MsMethod parseMsMethod(const std::string& text, const std::string& where) {
  if (text == "krylov") return MsMethod::kKrylov;
  if (text == "dense") return MsMethod::kDense;
  throw ConfigError(where, "'" + text + "'", "must be 'krylov' or 'dense'");
}

double secondMomentRadius(const std::vector<Eigen::MatrixXd>& modes, const MarkovChain& chain) {
  validateModes(modes, chain);
  const Eigen::MatrixXd& P = chain.transitionMatrix();
  const Eigen::Index s = chain.size(), N = modes.front().rows(), d = s * N * N;
  const Eigen::Index k = std::min<Eigen::Index>(d, 40);
  Eigen::VectorXd v(d);
  for (Eigen::Index j = 0; j < s; ++j) {
    Eigen::Map<Eigen::MatrixXd>(v.data() + j * N * N, N, N) = Eigen::MatrixXd::Identity(N, N);
  }
  // One step first: a mode no transition enters has a zero block row in T, so its (possibly huge)
  // share of the start would only cost accuracy in the orthogonalisation.
  v = applySecondMoment(modes, P, v);
  if (v.norm() == 0.0) return 0.0;
  double radius = 0.0;
  for (int restart = 0; restart < 500; ++restart) {
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(d, k + 1), H = Eigen::MatrixXd::Zero(k + 1, k);
    V.col(0) = v / v.norm();
    Eigen::Index size = k;
    bool invariant = false;
    for (Eigen::Index j = 0; j < k; ++j) {
      Eigen::VectorXd w = applySecondMoment(modes, P, V.col(j));
      const double scale = w.norm();
      for (int pass = 0; pass < 2; ++pass) {  // twice: Gram–Schmidt loses orthogonality once
        for (Eigen::Index l = 0; l <= j; ++l) {
          const double h = V.col(l).dot(w);
          H(l, j) += h;
          w -= h * V.col(l);
        }
      }
      H(j + 1, j) = w.norm();
      if (H(j + 1, j) <= 1e-14 * std::max(scale, 1e-300)) {
        size = j + 1;
        invariant = true;
        break;
      }
      V.col(j + 1) = w / H(j + 1, j);
    }
    Eigen::EigenSolver<Eigen::MatrixXd> eig(H.topLeftCorner(size, size));
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < size; ++i)
      if (std::abs(eig.eigenvalues()(i)) > std::abs(eig.eigenvalues()(best))) best = i;
    radius = std::abs(eig.eigenvalues()(best));
    Eigen::VectorXcd y = eig.eigenvectors().col(best);
    y /= y.norm();
    const double residual = invariant ? 0.0 : H(size, size - 1) * std::abs(y(size - 1));
    if (residual <= 1e-13 * radius || radius == 0.0) return radius;
    const Eigen::VectorXcd x = V.leftCols(size) * y;
    v = x.real().norm() >= 1e-3 * x.norm() ? Eigen::VectorXd(x.real()) : Eigen::VectorXd(x.imag());
  }
  return radius;
}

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

MeanSquareResult meanSquareStability(const std::vector<Eigen::MatrixXd>& modes,
                                     const MarkovChain& chain, MsMethod method) {
  MeanSquareResult result;
  result.radius = method == MsMethod::kDense ? spectralRadius(secondMomentOperator(modes, chain))
                                             : secondMomentRadius(modes, chain);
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
