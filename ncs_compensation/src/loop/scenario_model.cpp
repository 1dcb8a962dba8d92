// The objects a Scenario derives from what was given: the model state of a measurement, the
// operating point on it, the plant and the controller's predictor (scenario.h).
#include "ncs_compensation/loop/scenario.h"

namespace ncs {

Eigen::VectorXd Scenario::modelState(const Eigen::VectorXd& x,
                                     const Eigen::VectorXd& u_prev) const {
  if (!isAugmented() || x.size() != continuous.stateSize()) return x;
  const int n = continuous.stateSize(), q = continuous.inputSize();
  Eigen::VectorXd X = Eigen::VectorXd::Zero(n + q);
  X.head(n) = x;
  if (u_prev.size() == q) {
    X.tail(q) = u_prev;
  } else if (u_op.size() == q) {
    X.tail(q) = u_op;  // at rest: the operating input (zeros by default)
  }
  return X;
}

bool Scenario::hasOperatingPoint() const {
  return !x_op.isZero(0.0) || !u_op.isZero(0.0);
}

Eigen::VectorXd Scenario::operatingInput() const {
  return u_op.size() == plant.inputSize() ? u_op : Eigen::VectorXd::Zero(plant.inputSize());
}

Eigen::VectorXd Scenario::modelOperatingPoint() const {
  const Eigen::VectorXd x =
      x_op.size() == measuredStates() ? x_op : Eigen::VectorXd::Zero(measuredStates());
  return modelState(x, operatingInput());
}

PlantModel Scenario::plantModel() const {
  Uncertainty f(uncertainty, plant.uncertaintyRows(), plant.uncertaintyCols(),
                source + " uncertainty");
  PlantModel model = isContinuous() ? PlantModel(plant, std::move(f),
                                                 ContinuousPlant{continuous.A, continuous.B,
                                                                 sampling_period_s, actuator_phase})
                                    : PlantModel(plant, std::move(f));
  if (hasOperatingPoint()) model.setOperatingPoint(modelOperatingPoint(), operatingInput());
  return model;
}

Predictor Scenario::predictor() const {
  PredictorOptions o{plant.A, plant.B, K, N, horizon};
  if (hasOperatingPoint()) {
    o.x_op = modelOperatingPoint();
    o.u_op = operatingInput();
    o.y_op = plant.C * o.x_op;
  }
  return Predictor(std::move(o), source + " controller");
}

}  // namespace ncs
