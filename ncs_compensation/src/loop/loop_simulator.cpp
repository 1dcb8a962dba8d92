#include "ncs_compensation/loop/loop_simulator.h"

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

std::string toString(Variant variant) {
  switch (variant) {
    case Variant::kDelayFree:
      return "delay_free";
    case Variant::kUncompensated:
      return "uncompensated";
    case Variant::kCompensated:
      return "compensated";
    case Variant::kConsistent:
      return "consistent";
  }
  return "unknown";
}

Variant parseVariant(const std::string& text, const std::string& where) {
  for (Variant v : allVariants())
    if (toString(v) == text) return v;
  throw ConfigError(where, "'" + text + "'",
                    "must be one of delay_free, uncompensated, compensated, consistent");
}

std::vector<Variant> allVariants() {
  return {Variant::kDelayFree, Variant::kUncompensated, Variant::kCompensated,
          Variant::kConsistent};
}

std::string loopName(const LoopResult& result) {
  return result.name.empty() ? toString(result.variant) : result.name;
}

void validateAgeSequence(const std::vector<int64_t>& ages, const std::string& where) {
  for (size_t i = 0; i < ages.size(); ++i) {
    if (ages[i] < 0) {
      throw ConfigError(where + "[" + std::to_string(i) + "]", std::to_string(ages[i]),
                        "ages must be >= 0");
    }
    if (i > 0 && ages[i] > ages[i - 1] + 1) {
      throw ConfigError(where + "[" + std::to_string(i) + "]", std::to_string(ages[i]),
                        "follows age " + std::to_string(ages[i - 1]) +
                            "; an age can grow by at most one per step (r_{k+1} <= r_k + 1)");
    }
  }
}

LoopResult simulateLoop(Variant variant, const PlantModel& plant, const Predictor& predictor,
                        const SetpointSchedule& setpoint, const std::vector<int64_t>& ages,
                        const LoopOptions& options) {
  const int64_t W = options.warmup_steps, N = options.steps;
  const int H = predictor.horizon();
  if (N <= 0) throw ConfigError("steps", std::to_string(N), "must be > 0");
  if (W < H + 1) {
    throw ConfigError(
        "warmup_steps", std::to_string(W),
        "must be >= H + 1 = " + std::to_string(H + 1) + " so the buffer is full at k = 0");
  }
  if (variant != Variant::kDelayFree) {
    if (static_cast<int64_t>(ages.size()) != W + N) {
      throw ConfigError("ages", std::to_string(ages.size()) + " entries",
                        "need one age per step k = -W..N-1, i.e. " + std::to_string(W + N));
    }
    validateAgeSequence(ages, "ages");
  }

  const int n = plant.matrices().stateSize(), q = plant.matrices().inputSize();
  for (size_t i = 0; i < options.disturbances.size(); ++i) {
    const Disturbance& d = options.disturbances[i];
    const std::string where = "disturbances[" + std::to_string(i) + "]";
    if (d.k < 0 || d.k >= N) {
      throw ConfigError(where + ".k", std::to_string(d.k),
                        "must be in [0, steps - 1 = " + std::to_string(N - 1) + "]");
    }
    if (d.x.size() != n) {
      throw ConfigError(where + ".x", std::to_string(d.x.size()) + " entries",
                        "must have one entry per model state (" + std::to_string(n) + ")");
    }
  }
  if (options.process_noise.enabled() && options.process_noise.G.rows() != n) {
    throw ConfigError("process_noise", shapeString(options.process_noise.G) + " factor",
                      "must have one row per model state (" + std::to_string(n) + ")");
  }
  LoopResult result;
  result.variant = variant;
  result.rest_setpoint = setpoint.restValue();
  result.rows.reserve(static_cast<size_t>(N));
  const ActuatorMode mode = variant == Variant::kUncompensated ? ActuatorMode::kUncompensated
                            : variant == Variant::kConsistent  ? ActuatorMode::kConsistent
                                                               : ActuatorMode::kCompensated;
  const PredictorOptions& model = predictor.options();
  ActuatorBuffer buffer(q, H, mode, ConsistentModel{model.A, model.B, model.K});
  // Bumpless start: before the first packet the actuator outputs u_op (zeros by default).
  if (model.u_op.size() == q) buffer.setRestValue(model.u_op);
  // States before the run are the rest state, the operating point X_op (0 by default; physical
  // units): a measurement older than the warm-up is still X_op.
  std::vector<Eigen::VectorXd> history;  // X(k) at index k + W
  history.reserve(static_cast<size_t>(W + N));
  const Eigen::VectorXd rest = plant.restState();
  Eigen::VectorXd x = rest;
  uint64_t sequence = 0;
  for (int64_t k = -W; k < N; ++k) {
    for (const Disturbance& d : options.disturbances)
      if (d.k == k) x += d.x;
    history.push_back(x);
    const int64_t age = variant == Variant::kDelayFree ? 0 : ages[static_cast<size_t>(k + W)];
    const int64_t s = k - age;
    // A new source index means a new packet reached the actuator before instant k; the same index
    // as before means no newer packet arrived and the buffer ages by one.
    if (!buffer.hasPacket() || s > buffer.packet().source_k) {
      const Eigen::VectorXd x_s = s < -W ? rest : history[static_cast<size_t>(s + W)];
      ControlPacket packet;
      packet.source_k = s;
      packet.sequence = sequence++;
      packet.u = predictor.predict(s, x_s, setpoint).u;
      buffer.accept(packet, k);
    }
    const AppliedControl applied = buffer.apply(k);
    if (k >= 0) {
      StepRecord row;
      row.k = k;
      row.setpoint = setpoint.at(k);
      row.x = x;
      row.y = plant.output(x);
      row.u = applied.u;
      row.age = applied.age;
      row.source_k = applied.source_k;
      row.held = applied.held;
      result.rows.push_back(std::move(row));
    }
    x = plant.step(x, applied.u, k);
    if (k >= 0 && options.process_noise.enabled()) x += options.process_noise.at(k, n);
  }
  result.actuator = buffer.counters();
  return result;
}

}  // namespace ncs
