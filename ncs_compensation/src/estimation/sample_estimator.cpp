#include "ncs_compensation/estimation/sample_estimator.h"

namespace ncs {

SampleEstimator::SampleEstimator(const KalmanModel& model, int64_t nis_window,
                                 const std::string& where, const std::string& window_where)
    : filter_(model, where), nis_(static_cast<int>(model.C.rows()), nis_window, window_where) {}

void SampleEstimator::setOperatingPoint(const Eigen::VectorXd& x_op, const Eigen::VectorXd& u_op) {
  x_op_ = x_op;
  u_op_ = u_op;
  y_op_ = filter_.model().C * x_op;
}

EstimatorSample SampleEstimator::sample(const Eigen::VectorXd* u_prev, const Eigen::VectorXd* y) {
  const bool shifted = x_op_.size() > 0;
  if (u_prev) filter_.predict(shifted ? Eigen::VectorXd(*u_prev - u_op_) : *u_prev);
  EstimatorSample out;
  if (!y) {
    ++predictions_only_;
    return out;
  }
  out.innovation = filter_.update(shifted ? Eigen::VectorXd(*y - y_op_) : *y);
  nis_.add(out.innovation.nis);
  ++updates_;
  out.estimate = shifted ? Eigen::VectorXd(filter_.estimate() + x_op_) : filter_.estimate();
  return out;
}

}  // namespace ncs
