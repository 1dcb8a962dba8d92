#include "ncs_plant/plant_simulator.h"

#include <cmath>

namespace ncs {

int64_t SampleClock::indexAt(double t_s) const {
  return static_cast<int64_t>(std::floor((t_s - t0_s_) / period_s_));
}

PlantSimulator::PlantSimulator(PlantModel plant, int64_t first_k,
                               std::vector<Disturbance> disturbances)
    : plant_(std::move(plant)),
      disturbances_(std::move(disturbances)),
      k_(first_k),
      // At rest: the operating point (zeros by default), held by u_op.
      x_(plant_.restState()),
      last_u_(plant_.restInput()) {
  disturb();
}

void PlantSimulator::disturb() {
  for (const Disturbance& d : disturbances_)
    if (d.k == k_) x_ += d.x;
}

Sample PlantSimulator::sample() {
  return Sample{k_, sequence_++, x_};
}

PlantStep PlantSimulator::step(const std::optional<Eigen::VectorXd>& u) {
  PlantStep out;
  out.k = k_;
  if (!u) {
    out.deadline_miss = true;
    ++deadline_misses_;
  } else if (u->size() != last_u_.size() || !u->allFinite()) {
    out.deadline_miss = true;
    ++rejected_inputs_;
  } else {
    last_u_ = *u;
  }
  out.u = last_u_;
  x_ = plant_.step(x_, last_u_, k_);
  ++k_;
  disturb();
  return out;
}

}  // namespace ncs
