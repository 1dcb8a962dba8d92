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
  const auto checkPoint = [&](const Eigen::VectorXd& v, Eigen::Index size, const char* key) {
    if (v.size() == 0 || (v.size() == size && v.allFinite())) return;
    throw ConfigError(where + ".operating_point." + key, matrixString(v),
                      "must have " + std::to_string(size) + " finite entries");
  };
  checkPoint(o.x_op, n, "x");
  checkPoint(o.u_op, q, "u");
  checkPoint(o.y_op, o.N.cols(), "y");
}

Prediction Predictor::predict(int64_t s, const Eigen::VectorXd& x_s,
                              const SetpointSchedule& h) const {
  const auto& o = options_;
  const int columns = o.horizon + 1;
  Prediction p;
  p.source_k = s;
  p.u.resize(o.B.cols(), columns);
  p.x.resize(o.A.rows(), columns);
  if (o.x_op.size() == 0 && o.u_op.size() == 0 && o.y_op.size() == 0) {
    Eigen::VectorXd x = x_s;
    for (int j = 0; j < columns; ++j) {
      p.x.col(j) = x;
      p.u.col(j) = o.N * h.at(s + j) - o.K * x;
      x = o.A * x + o.B * p.u.col(j);
    }
    return p;
  }
  // On the deviations from the operating point; the packet is physical again.
  const Eigen::VectorXd x_op = o.x_op.size() ? o.x_op : Eigen::VectorXd::Zero(o.A.rows());
  const Eigen::VectorXd u_op = o.u_op.size() ? o.u_op : Eigen::VectorXd::Zero(o.B.cols());
  const Eigen::VectorXd y_op = o.y_op.size() ? o.y_op : Eigen::VectorXd::Zero(o.N.cols());
  Eigen::VectorXd x = x_s - x_op;
  for (int j = 0; j < columns; ++j) {
    p.x.col(j) = x_op + x;
    const Eigen::VectorXd u = o.N * (h.at(s + j) - y_op) - o.K * x;
    p.u.col(j) = u_op + u;
    x = o.A * x + o.B * u;
  }
  return p;
}

}  // namespace ncs
