#include "ncs_compensation/model/predictor.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

Eigen::MatrixXd computeFeedforward(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::MatrixXd& C, const Eigen::MatrixXd& K,
                                   const std::string& where) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd closed = Eigen::MatrixXd::Identity(n, n) - A + B * K;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(closed);
  if (!lu.isInvertible()) {
    throw ConfigError(where, "auto",
                      "unit DC gain needs I - A + BK invertible (the closed loop has a pole at 1); "
                      "give the feed-forward gain as a matrix");
  }
  const Eigen::MatrixXd G = C * lu.solve(B);  // p×q DC gain from u to y
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(G);
  if (cod.rank() < G.rows()) {
    throw ConfigError(where, "auto",
                      "unit DC gain needs the DC gain C(I-A+BK)^-1 B = " + matrixString(G) +
                          " to have full row rank; give the feed-forward gain as a matrix");
  }
  return cod.pseudoInverse();
}

Predictor::Predictor(PredictorOptions options, const std::string& where)
    : options_(std::move(options)) {
  const auto& o = options_;
  const Eigen::Index n = o.A.rows(), q = o.B.cols();
  if (o.A.cols() != n || n == 0)
    throw ConfigError(where + ".A", shapeString(o.A), "must be square");
  if (o.B.rows() != n)
    throw ConfigError(where + ".B", shapeString(o.B), "rows must equal rows of A");
  if (o.K.rows() != q || o.K.cols() != n) {
    throw ConfigError(
        where + ".K", shapeString(o.K),
        "must be " + std::to_string(q) + "x" + std::to_string(n) + " (inputs x states)");
  }
  if (o.N.rows() != q) {
    throw ConfigError(where + ".feedforward", shapeString(o.N),
                      "must have one row per input (" + std::to_string(q) + ")");
  }
  if (!o.K.allFinite())
    throw ConfigError(where + ".K", matrixString(o.K), "entries must be finite");
  if (!o.N.allFinite())
    throw ConfigError(where + ".feedforward", matrixString(o.N), "entries must be finite");
  if (o.horizon < 0)
    throw ConfigError(where + ".horizon", std::to_string(o.horizon), "must be >= 0");
}

Prediction Predictor::predict(int64_t s, const Eigen::VectorXd& x_s,
                              const SetpointSchedule& h) const {
  const auto& o = options_;
  const int columns = o.horizon + 1;
  Prediction p;
  p.source_k = s;
  p.u.resize(o.B.cols(), columns);
  p.x.resize(o.A.rows(), columns);
  Eigen::VectorXd x = x_s;
  for (int j = 0; j < columns; ++j) {
    p.x.col(j) = x;
    p.u.col(j) = o.N * h.at(s + j) - o.K * x;
    x = o.A * x + o.B * p.u.col(j);
  }
  return p;
}

}  // namespace ncs
