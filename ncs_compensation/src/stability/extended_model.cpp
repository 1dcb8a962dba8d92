#include "ncs_compensation/stability/extended_model.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

std::string toString(Formulation formulation) {
  switch (formulation) {
    case Formulation::kPaper:
      return "paper";
    case Formulation::kConsistent:
      return "consistent";
    case Formulation::kDerived:
      break;
  }
  return "derived";
}

Formulation parseFormulation(const std::string& text, const std::string& where) {
  for (Formulation f : {Formulation::kDerived, Formulation::kPaper, Formulation::kConsistent})
    if (toString(f) == text) return f;
  throw ConfigError(where, "'" + text + "'", "must be 'derived', 'paper' or 'consistent'");
}

Formulation simulatedFormulation(Formulation formulation) {
  return formulation == Formulation::kPaper ? Formulation::kDerived : formulation;
}

ExtendedModel::ExtendedModel(const PlantMatrices& plant, const Eigen::MatrixXd& K, int m,
                             Formulation formulation, const std::string& where)
    : plant_(plant), K_(K), m_(m), formulation_(formulation) {
  plant_.validate(where + ".plant");
  n_ = plant_.stateSize();
  q_ = plant_.inputSize();
  if (K_.rows() != q_ || K_.cols() != n_) {
    throw ConfigError(
        where + ".K", shapeString(K_),
        "must be " + std::to_string(q_) + "x" + std::to_string(n_) + " (inputs x states)");
  }
  if (!K_.allFinite()) throw ConfigError(where + ".K", matrixString(K_), "entries must be finite");
  if (m_ < 1) {
    throw ConfigError(where + ".m", std::to_string(m_),
                      "must be >= 1: Z holds the prediction errors e(k|k-m) .. e(k|k-1)");
  }
  const int blocks = m_ + 1, N = extendedSize();
  const int s1 = plant_.uncertaintyRows(), s2 = plant_.uncertaintyCols();
  lambda_ = Eigen::MatrixXd::Zero(N, N);
  lambda_.block(0, 0, n_, n_) = plant_.A;
  // e(k+1|k−j) inherits A·e(k|k−j): block row b takes block b+1 (the next older error drops out).
  for (int b = 1; b < m_; ++b) lambda_.block(b * n_, (b + 1) * n_, n_, n_) = plant_.A;
  L_ = Eigen::MatrixXd::Zero(blocks * q_, N);
  Dhat_ = Eigen::MatrixXd::Zero(N, blocks * s1);
  E1hat_ = Eigen::MatrixXd::Zero(blocks * s2, N);
  for (int b = 0; b < blocks; ++b) {
    L_.block(b * q_, b * n_, q_, n_) = K_;
    Dhat_.block(b * n_, b * s1, n_, s1) = plant_.D;
    E1hat_.block(b * s2, 0, s2, n_) = plant_.E1;
  }
}

void ExtendedModel::requireAge(int r) const {
  if (r < 0 || r > m_) {
    throw ConfigError("extended model mode", std::to_string(r),
                      "ages must be in 0..m = 0.." + std::to_string(m_) +
                          " (older packets mean network collapse, which Z does not model)");
  }
}

Eigen::MatrixXd ExtendedModel::Gamma(int r) const {
  requireAge(r);
  const int N = extendedSize();
  const Eigen::MatrixXd& B = plant_.B;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(N, (m_ + 1) * q_);
  // The applied U(k) = −K X(k) + K e(k|k−r): its error term sits in block column m+1−r.
  const int applied = r >= 1 ? m_ + 1 - r : -1;
  G.block(0, 0, n_, q_) = -B;
  // kPaper drops the e(k+1|k) row; kConsistent's error rows have no nominal feedback at all
  // (X̃ is integrated with the applied U, so only ΔB U reaches ẽ, through D̂F̂Ê2(r)L).
  const int last_row = formulation_ == Formulation::kPaper        ? m_ - 1
                       : formulation_ == Formulation::kConsistent ? 0
                                                                  : m_;
  for (int b = 0; b <= last_row; ++b) {
    if (b >= 1 && b < m_) G.block(b * n_, (b + 1) * q_, n_, q_) -= B;
    if (applied > 0) G.block(b * n_, applied * q_, n_, q_) += B;
  }
  return G;
}

Eigen::MatrixXd ExtendedModel::E2hat(int r) const {
  requireAge(r);
  const int s2 = plant_.uncertaintyCols();
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero((m_ + 1) * s2, (m_ + 1) * q_);
  const int applied = r >= 1 ? m_ + 1 - r : -1;
  for (int b = 0; b <= m_; ++b) {
    E.block(b * s2, 0, s2, q_) = -plant_.E2;
    if (applied > 0) E.block(b * s2, applied * q_, s2, q_) = plant_.E2;
  }
  return E;
}

Eigen::MatrixXd ExtendedModel::Fhat(const Eigen::MatrixXd& F) const {
  const int s1 = plant_.uncertaintyRows(), s2 = plant_.uncertaintyCols();
  if (F.rows() != s1 || F.cols() != s2) {
    throw ConfigError("extended model F(k)", shapeString(F),
                      "must be " + std::to_string(s1) + "x" + std::to_string(s2) +
                          " (columns of D x rows of E1)");
  }
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero((m_ + 1) * s1, (m_ + 1) * s2);
  for (int b = 0; b <= m_; ++b) out.block(b * s1, b * s2, s1, s2) = F;
  return out;
}

Eigen::MatrixXd ExtendedModel::nominal(int r) const {
  return lambda_ + Gamma(r) * L_;
}

Eigen::MatrixXd ExtendedModel::uncertaintyOutput(int r) const {
  return E1hat_ + E2hat(r) * L_;
}

Eigen::MatrixXd ExtendedModel::Pi(int r, const Eigen::MatrixXd& F) const {
  return nominal(r) + Dhat_ * Fhat(F) * uncertaintyOutput(r);
}

Eigen::VectorXd extendedState(const Eigen::VectorXd& x,
                              const std::vector<Eigen::VectorXd>& predictions) {
  const int n = static_cast<int>(x.size()), m = static_cast<int>(predictions.size());
  Eigen::VectorXd z(n * (m + 1));
  z.head(n) = x;
  for (int i = 1; i <= m; ++i) {
    if (predictions[static_cast<size_t>(i - 1)].size() != n) {
      throw ConfigError("extendedState predictions[" + std::to_string(i - 1) + "]",
                        std::to_string(predictions[static_cast<size_t>(i - 1)].size()) + " entries",
                        "must have n = " + std::to_string(n) + " entries like X(k)");
    }
    // e(k|k−i) lives in block m+1−i: the oldest error comes first, eq. (10).
    z.segment((m + 1 - i) * n, n) = x - predictions[static_cast<size_t>(i - 1)];
  }
  return z;
}

PlantMatrices scaleUncertainty(const PlantMatrices& plant, double gamma) {
  PlantMatrices scaled = plant;
  scaled.D *= gamma;
  scaled.E1 *= gamma;
  scaled.E2 *= gamma;
  return scaled;
}

}  // namespace ncs
