#include "ncs_compensation/estimation/sample_estimator.h"

namespace ncs {

SampleEstimator::SampleEstimator(const KalmanModel& model, int64_t nis_window,
                                 const std::string& where, const std::string& window_where)
    : filter_(model, where), nis_(static_cast<int>(model.C.rows()), nis_window, window_where) {}

EstimatorSample SampleEstimator::sample(const Eigen::VectorXd* u_prev, const Eigen::VectorXd* y) {
  if (u_prev) filter_.predict(*u_prev);
  EstimatorSample out;
  if (!y) {
    ++predictions_only_;
    return out;
  }
  out.innovation = filter_.update(*y);
  nis_.add(out.innovation.nis);
  ++updates_;
  out.estimate = filter_.estimate();
  return out;
}

}  // namespace ncs
