#include "ncs_compensation/loop/scenario_estimator.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {
namespace {

// One noise given either way: <std_key>: [size] or <covariance_key>: size x size, not both.
Eigen::MatrixXd noiseCovariance(const YamlReader& e, const std::string& std_key,
                                const std::string& covariance_key, int size,
                                const std::string& entries) {
  const bool by_std = e.has(std_key), by_covariance = e.has(covariance_key);
  if (by_std && by_covariance) {
    throw ConfigError(e.where(covariance_key), "(given with " + std_key + ")",
                      "give either " + std_key + " or " + covariance_key + ", not both");
  }
  if (!by_std && !by_covariance) {
    throw ConfigError(e.where(std_key), "(missing)",
                      "give " + std_key + " (" + std::to_string(size) +
                          " standard deviations) or " + covariance_key + " (" +
                          std::to_string(size) + "x" + std::to_string(size) + ")");
  }
  if (by_std) {
    const Eigen::VectorXd std = e.getVector(std_key);
    if (std.size() != size) {
      throw ConfigError(
          e.where(std_key), std::to_string(std.size()) + " entries",
          "needs one standard deviation per " + entries + " (" + std::to_string(size) + ")");
    }
    return covarianceFromStd(std, e.where(std_key));
  }
  const Eigen::MatrixXd covariance = e.getMatrix(covariance_key);
  if (covariance.rows() != size || covariance.cols() != size) {
    throw ConfigError(
        e.where(covariance_key), shapeString(covariance),
        "must be " + std::to_string(size) + "x" + std::to_string(size) + " (" + entries + ")");
  }
  requireCovariance(covariance, e.where(covariance_key));
  return covariance;
}

}  // namespace

EstimatorOptions parseEstimator(const YamlReader& e, const Scenario& scenario) {
  e.rejectUnknownKeys(
      {"C", "measurement_std", "measurement_covariance", "process_std", "process_covariance"});
  const int n = scenario.measuredStates();
  EstimatorOptions out;
  out.C = e.getMatrix("C");
  if (out.C.rows() < 1 || out.C.cols() != n) {
    throw ConfigError(e.where("C"), shapeString(out.C),
                      "must be p x " + std::to_string(n) +
                          " (measured entries x states of the physical state x), p >= 1");
  }
  if (!out.C.allFinite()) throw ConfigError(e.where("C"), matrixString(out.C), "must be finite");
  const int p = static_cast<int>(out.C.rows());
  out.V = noiseCovariance(e, "measurement_std", "measurement_covariance", p, "measured entry");
  out.W = noiseCovariance(e, "process_std", "process_covariance", n, "state");
  Scenario checked = scenario;
  checked.estimator = out;
  SteadyStateKalman(checked.kalmanModel(), e.location());
  return out;
}

KalmanModel Scenario::kalmanModel() const {
  KalmanModel m;
  if (!hasEstimator()) return m;
  const int n = measuredStates();
  m.A = plant.A.topLeftCorner(n, n);
  m.B = plant.B.topRows(n);
  if (isAugmented()) m.B_delayed = plant.A.topRightCorner(n, plant.A.cols() - n);
  m.C = estimator.C;
  m.W = estimator.W;
  m.V = estimator.V;
  return m;
}

}  // namespace ncs
