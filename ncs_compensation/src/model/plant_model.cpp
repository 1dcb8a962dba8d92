#include "ncs_compensation/model/plant_model.h"

#include <cmath>
#include <stdexcept>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/model/discretization.h"

namespace ncs {
namespace {

void requireShape(const Eigen::MatrixXd& m, int rows, int cols, const std::string& where,
                  const std::string& rule) {
  if (m.rows() != rows || m.cols() != cols) {
    throw ConfigError(
        where, shapeString(m),
        "must be " + std::to_string(rows) + "x" + std::to_string(cols) + " (" + rule + ")");
  }
}

}  // namespace

void PlantMatrices::validate(const std::string& where) const {
  const int n = static_cast<int>(A.rows());
  if (n == 0 || A.cols() != n)
    throw ConfigError(where + ".A", shapeString(A), "must be square and non-empty");
  if (B.cols() == 0)
    throw ConfigError(where + ".B", shapeString(B), "must have at least one column");
  requireShape(B, n, static_cast<int>(B.cols()), where + ".B", "rows = rows of A");
  if (C.rows() == 0) throw ConfigError(where + ".C", shapeString(C), "must have at least one row");
  requireShape(C, static_cast<int>(C.rows()), n, where + ".C", "columns = rows of A");
  if (D.cols() == 0)
    throw ConfigError(where + ".D", shapeString(D), "must have at least one column");
  requireShape(D, n, static_cast<int>(D.cols()), where + ".D", "rows = rows of A");
  if (E1.rows() == 0)
    throw ConfigError(where + ".E1", shapeString(E1), "must have at least one row");
  requireShape(E1, static_cast<int>(E1.rows()), n, where + ".E1", "columns = rows of A");
  requireShape(E2, static_cast<int>(E1.rows()), static_cast<int>(B.cols()), where + ".E2",
               "rows = rows of E1, columns = columns of B");
  const std::pair<const char*, const Eigen::MatrixXd*> all[] = {
      {"A", &A}, {"B", &B}, {"C", &C}, {"D", &D}, {"E1", &E1}, {"E2", &E2}};
  for (const auto& entry : all) {
    if (!entry.second->allFinite()) {
      throw ConfigError(where + "." + entry.first, matrixString(*entry.second),
                        "all entries must be finite");
    }
  }
}

UncertaintyKind parseUncertaintyKind(const std::string& text, const std::string& where) {
  if (text == "zero") return UncertaintyKind::kZero;
  if (text == "sin") return UncertaintyKind::kSin;
  if (text == "constant") return UncertaintyKind::kConstant;
  if (text == "random") return UncertaintyKind::kRandom;
  throw ConfigError(where, "'" + text + "'", "must be one of zero, sin, constant, random");
}

std::string toString(UncertaintyKind kind) {
  switch (kind) {
    case UncertaintyKind::kZero:
      return "zero";
    case UncertaintyKind::kSin:
      return "sin";
    case UncertaintyKind::kConstant:
      return "constant";
    case UncertaintyKind::kRandom:
      return "random";
  }
  return "unknown";
}

Uncertainty::Uncertainty(const UncertaintyOptions& options, int rows, int cols,
                         const std::string& where)
    : options_(options), rows_(rows), cols_(cols) {
  if (options_.kind == UncertaintyKind::kConstant) {
    requireShape(options_.constant, rows, cols, where + ".constant",
                 "F is s1 x s2: columns of D x rows of E1");
    if (!options_.constant.allFinite()) {
      throw ConfigError(where + ".constant", matrixString(options_.constant),
                        "entries must be finite");
    }
    const double norm = spectralNorm(options_.constant);
    if (norm > 1.0 + 1e-12) {
      throw ConfigError(
          where + ".constant", matrixString(options_.constant),
          "spectral norm " + std::to_string(norm) + " must be <= 1 (eq. 4: F'F <= I)");
    }
  }
}

Eigen::MatrixXd Uncertainty::at(int64_t k) const {
  switch (options_.kind) {
    case UncertaintyKind::kZero:
      return Eigen::MatrixXd::Zero(rows_, cols_);
    case UncertaintyKind::kSin:
      return std::sin(static_cast<double>(k)) * Eigen::MatrixXd::Identity(rows_, cols_);
    case UncertaintyKind::kConstant:
      return options_.constant;
    case UncertaintyKind::kRandom: {
      // Keyed by k, not by call count: the ROS plant and the offline replay must draw the same
      // F(k).
      Rng rng = rngFor(options_.seed, static_cast<uint64_t>(k) ^ 0x8000000000000000ULL);
      Eigen::MatrixXd f(rows_, cols_);
      for (int i = 0; i < rows_; ++i)
        for (int j = 0; j < cols_; ++j) f(i, j) = rng.uniform(-1.0, 1.0);
      const double norm = spectralNorm(f);
      return norm > 1.0 ? Eigen::MatrixXd(f / norm) : f;
    }
  }
  return Eigen::MatrixXd::Zero(rows_, cols_);
}

PlantModel::PlantModel(PlantMatrices matrices, Uncertainty uncertainty)
    : m_(std::move(matrices)), uncertainty_(std::move(uncertainty)) {}

PlantModel::PlantModel(PlantMatrices matrices, Uncertainty uncertainty, const ContinuousPlant& c)
    : PlantModel(std::move(matrices), std::move(uncertainty)) {
  continuous_ = true;
  const ZohPair early = zeroOrderHold(c.A, c.B, c.theta * c.period_s, "plant early interval");
  const ZohPair late = zeroOrderHold(c.A, c.B, (1.0 - c.theta) * c.period_s, "plant late interval");
  early_Ad_ = early.Ad;
  early_Bd_ = early.Bd;
  late_Ad_ = late.Ad;
  late_Bd_ = late.Bd;
}

void PlantModel::setOperatingPoint(const Eigen::VectorXd& x_op, const Eigen::VectorXd& u_op) {
  if (x_op.size() != m_.stateSize() || u_op.size() != m_.inputSize()) {
    throw std::invalid_argument("PlantModel: operating point of " + std::to_string(x_op.size()) +
                                " states and " + std::to_string(u_op.size()) +
                                " inputs for a model of " + std::to_string(m_.stateSize()) +
                                " and " + std::to_string(m_.inputSize()));
  }
  const bool zero = x_op.isZero(0.0) && u_op.isZero(0.0);
  x_op_ = zero ? Eigen::VectorXd() : x_op;
  u_op_ = zero ? Eigen::VectorXd() : u_op;
}

Eigen::VectorXd PlantModel::step(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                 int64_t k) const {
  if (x_op_.size() == 0) return deviationStep(x, u, k);
  return x_op_ + deviationStep(x - x_op_, u - u_op_, k);
}

Eigen::VectorXd PlantModel::deviationStep(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                          int64_t k) const {
  const Eigen::MatrixXd df = m_.D * uncertainty_.at(k);
  if (!continuous_) return (m_.A + df * m_.E1) * x + (m_.B + df * m_.E2) * u;
  // Integrated in two pieces, not through the augmented (A, B): the simulated plant is an
  // independent check of the model the controller predicts with.
  const Eigen::Index n = late_Ad_.rows(), q = late_Bd_.cols();
  const bool augmented = x.size() == n + q;
  const Eigen::VectorXd u_prev = augmented ? Eigen::VectorXd(x.tail(q)) : Eigen::VectorXd::Zero(q);
  const Eigen::VectorXd x_theta = early_Ad_ * x.head(n) + early_Bd_ * u_prev;
  Eigen::VectorXd next(x.size());
  next.head(n) = late_Ad_ * x_theta + late_Bd_ * u + (df * (m_.E1 * x + m_.E2 * u)).head(n);
  if (augmented) next.tail(q) = u;
  return next;
}

}  // namespace ncs
