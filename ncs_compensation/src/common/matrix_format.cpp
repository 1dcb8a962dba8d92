#include "ncs_compensation/common/matrix_format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ncs_compensation/common/config_error.h"

namespace ncs {

std::string shapeString(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

std::string formatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Shortest representation that reads back to the same double: CSV files must be reproducible
  // byte for byte and must not lose precision.
  char buffer[32];
  // Integral values print as integers ("20", not the equally exact "2e+01").
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);
    return std::string(buffer) == "-0" ? "0" : buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string vectorString(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) out += ", ";
    out += formatDouble(v(i));
  }
  return out + "]";
}

std::string matrixString(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (i > 0) out += ", ";
    out += vectorString(m.row(i).transpose());
  }
  return out + "]";
}

double spectralNorm(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0);
}

double spectralRadius(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues().cwiseAbs().maxCoeff();
}

void requireSymmetricSemidefinite(const Eigen::MatrixXd& M, const std::string& where,
                                  bool definite) {
  const int n = static_cast<int>(M.rows());
  if (M.cols() != n || n == 0) throw ConfigError(where, shapeString(M), "must be square");
  if (!M.allFinite() ||
      (M - M.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + M.cwiseAbs().maxCoeff())) {
    throw ConfigError(where, matrixString(M), "must be symmetric with finite entries");
  }
  const double min_eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (definite ? !(min_eig > 0.0) : !(min_eig >= -1e-12)) {
    throw ConfigError(where, matrixString(M),
                      definite ? "must be positive definite" : "must be positive semidefinite");
  }
}

}  // namespace ncs
