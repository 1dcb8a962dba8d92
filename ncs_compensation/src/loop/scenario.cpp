#include "ncs_compensation/loop/scenario.h"

#include <cmath>
#include <filesystem>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/resource_bound.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario_estimator.h"
#include "ncs_compensation/model/discretization.h"

namespace ncs {
namespace {

// A continuous plant is returned with its continuous (A, B); Scenario::resolveModel() derives the
// discrete model once T and θ are known.
PlantMatrices parsePlant(const YamlReader& r, bool* continuous) {
  r.rejectUnknownKeys({"A", "B", "continuous", "C", "D", "E1", "E2"});
  PlantMatrices p;
  *continuous = r.has("continuous");
  if (*continuous) {
    if (r.has("A") || r.has("B")) {
      throw ConfigError(r.where(r.has("A") ? "A" : "B"), "(given with plant.continuous)",
                        "give either the discrete pair A, B or plant.continuous: {A, B}, not both");
    }
    const YamlReader c = r.child("continuous");
    c.rejectUnknownKeys({"A", "B"});
    p.A = c.getMatrix("A");
    p.B = c.getMatrix("B");
    validateContinuousPair(p.A, p.B, c.location());
  } else {
    p.A = r.getMatrix("A");
    p.B = r.getMatrix("B");
  }
  p.C = r.getMatrix("C");
  p.D = r.getMatrix("D");
  p.E1 = r.getMatrix("E1");
  p.E2 = r.getMatrix("E2");
  p.validate(r.location());
  return p;
}

// F(k) of eq. (3); a constant F is checked against D and E1.
UncertaintyOptions parseUncertainty(const YamlReader& r, const PlantMatrices& plant) {
  r.rejectUnknownKeys({"kind", "constant", "seed"});
  UncertaintyOptions u;
  u.kind = parseUncertaintyKind(r.getString("kind"), r.where("kind"));
  if (u.kind == UncertaintyKind::kConstant) u.constant = r.getMatrix("constant");
  if (r.has("seed")) u.seed = r.getUnsigned("seed");
  Uncertainty(u, plant.uncertaintyRows(), plant.uncertaintyCols(), r.location());
  return u;
}

// controller.K (or fallback_K): {file: gain.yaml} takes the top-level K of design_gain's output; a
// relative path is relative to the scenario's file (Scenario::source_file), so a scenario and its
// gain move together, also when the nodes read the scenario from the parameter server.
Eigen::MatrixXd parseGain(const YamlReader& c, const std::string& key,
                          const std::string& scenario_file) {
  if (!c.has(key) || !c.node()[key].IsMap()) return c.getMatrix(key);
  const YamlReader k = c.child(key);
  k.rejectUnknownKeys({"file"});
  std::filesystem::path file = k.getString("file");
  if (file.is_relative()) {
    if (scenario_file.empty()) {
      throw ConfigError(k.where("file"), file.string(),
                        "is relative, and the scenario's own file is unknown (read from the "
                        "parameter server without source_file): set scenario/source_file to the "
                        "scenario file's path (the launch files do) or give an absolute path");
    }
    file = std::filesystem::path(scenario_file).parent_path() / file;
  }
  return YamlReader::fromFile(file.string()).getMatrix("K");
}

SetpointSchedule parseSetpoint(const YamlReader& r, int outputs) {
  r.rejectUnknownKeys({"steps"});
  const YAML::Node list = r.node()["steps"];
  if (!list.IsDefined() || !list.IsSequence() || list.size() == 0) {
    throw ConfigError(r.where("steps"), "(missing or not a list)",
                      "must be a list of {k: <sample index>, value: [<one per output>]}");
  }
  std::vector<SetpointStep> steps;
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader item(list[i], r.where("steps") + "[" + std::to_string(i) + "]");
    if (!list[i].IsMap())
      throw ConfigError(item.location(), "(not a mapping)", "must be {k: ..., value: [...]}");
    item.rejectUnknownKeys({"k", "value"});
    steps.push_back({item.getInt("k"), item.getVector("value")});
  }
  return SetpointSchedule(std::move(steps), outputs, r.where("steps"));
}

std::vector<Disturbance> parseDisturbances(const YamlReader& root, int64_t steps, int states,
                                           int model_states) {
  std::vector<Disturbance> out;
  if (!root.has("disturbances")) return out;
  const YAML::Node list = root.node()["disturbances"];
  if (!list.IsSequence()) {
    throw ConfigError(root.where("disturbances"), "(not a list)",
                      "must be a list of {k: <sample index>, x: [<one per state>]}");
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlReader item(list[i], root.where("disturbances") + "[" + std::to_string(i) + "]");
    if (!list[i].IsMap())
      throw ConfigError(item.location(), "(not a mapping)", "must be {k: ..., x: [...]}");
    item.rejectUnknownKeys({"k", "x"});
    Disturbance d;
    d.k = item.getInt("k");
    if (d.k < 0 || d.k >= steps) {
      throw ConfigError(item.where("k"), std::to_string(d.k),
                        "must be in [0, steps - 1 = " + std::to_string(steps - 1) + "]");
    }
    const Eigen::VectorXd x = item.getVector("x");
    if (x.size() != states) {
      throw ConfigError(
          item.where("x"), std::to_string(x.size()) + " entries",
          "must have one entry per state of the plant (" + std::to_string(states) + ")");
    }
    d.x = Eigen::VectorXd::Zero(model_states);
    d.x.head(states) = x;
    out.push_back(std::move(d));
  }
  return out;
}

// operating_point: {x: [n], u: [q]}, physical units, each default zeros.
void parseOperatingPoint(const YamlReader& root, Scenario* s) {
  const int n = s->measuredStates(), q = s->plant.inputSize();
  s->x_op = Eigen::VectorXd::Zero(n);
  s->u_op = Eigen::VectorXd::Zero(q);
  if (!root.has("operating_point")) return;
  const YamlReader r = root.child("operating_point");
  r.rejectUnknownKeys({"x", "u"});
  const auto read = [&](const char* key, int size, const char* what, Eigen::VectorXd* out) {
    if (!r.has(key)) return;
    const Eigen::VectorXd v = r.getVector(key);
    if (v.size() != size) {
      throw ConfigError(
          r.where(key), std::to_string(v.size()) + " entries",
          "must have one entry per " + std::string(what) + " (" + std::to_string(size) + ")");
    }
    if (!v.allFinite()) throw ConfigError(r.where(key), matrixString(v), "must be finite");
    *out = v;
  };
  read("x", n, "measured state of the plant", &s->x_op);
  read("u", q, "input of the plant", &s->u_op);
}

// sampling_period_s, actuator_phase, steps, seed: the run's timing and length.
void parseTiming(const YamlReader& root, Scenario* s) {
  s->sampling_period_s = root.getDouble("sampling_period_s");
  if (!(s->sampling_period_s > 0.0)) {
    throw ConfigError(root.where("sampling_period_s"), std::to_string(s->sampling_period_s),
                      "must be > 0 (seconds)");
  }
  s->actuator_phase = root.getDouble("actuator_phase", s->actuator_phase);
  if (!(s->actuator_phase >= 0.0 && s->actuator_phase < 1.0)) {
    throw ConfigError(root.where("actuator_phase"), std::to_string(s->actuator_phase),
                      "must be in [0, 1): the actuator ticks in [t_k, t_k+1)");
  }
  s->steps = root.getInt("steps");
  if (s->steps <= 0) {
    throw ConfigError(root.where("steps"), std::to_string(s->steps), "must be > 0");
  }
  s->seed = root.getUnsigned("seed");
}

// controller: K as given, m, H and the feed-forward as written (N = auto is resolved with the
// model, Scenario::resolveModel).
// A state feedback as given (K, fallback_K): q x n, or with a continuous plant also q x (n+q) on
// the augmented state [x; u(k-1)].
void checkGainShape(const YamlReader& c, const std::string& key, const Eigen::MatrixXd& K,
                    bool continuous, int n, int q) {
  const bool augmented_k = continuous && K.rows() == q && K.cols() == n + q;
  if (K.rows() == q && (K.cols() == n || augmented_k)) return;
  throw ConfigError(c.where(key), shapeString(K),
                    "must be " + std::to_string(q) + "x" + std::to_string(n) +
                        " (inputs x states)" +
                        (continuous ? " or " + std::to_string(q) + "x" + std::to_string(n + q) +
                                          " (on the augmented state [x; u(k-1)])"
                                    : std::string()) +
                        (key == "K" ? "" : ", like controller.K: it acts on the same state"));
}

void parseController(const YamlReader& c, bool continuous, Scenario* s) {
  c.rejectUnknownKeys({"K", "fallback_K", "feedforward", "m", "horizon"});
  const int n = s->plant.stateSize(), q = s->plant.inputSize();
  s->K = s->K_given = parseGain(c, "K", s->source_file);
  checkGainShape(c, "K", s->K_given, continuous, n, q);
  s->fallback_K_is_K = !c.has("fallback_K");
  s->fallback_K_given =
      s->fallback_K_is_K ? s->K_given : parseGain(c, "fallback_K", s->source_file);
  checkGainShape(c, "fallback_K", s->fallback_K_given, continuous, n, q);
  s->fallback_K = s->fallback_K_given;
  const int64_t m = c.getInt("m");
  if (m < 0) throw ConfigError(c.where("m"), std::to_string(m), "must be >= 0");
  const int64_t horizon = c.getInt("horizon", m);
  if (horizon < m) {
    throw ConfigError(
        c.where("horizon"), std::to_string(horizon),
        "must be >= m = " + std::to_string(m) + " (the packet must cover every normal age)");
  }
  // Sizes are refused before anything of that size exists (docs/testing.md "Resource bounds"):
  // m + 2 packets of (H+1) columns of U and X-hat in flight, at least H + 1 warm-up ages.
  const double horizon_bytes =
      (static_cast<double>(m) + 2.0) * (static_cast<double>(horizon) + 1.0) * (n + q) * 8.0 +
      (static_cast<double>(horizon) + 1.0) * 12.0;
  requireMemoryWithinBound(c.where(c.has("horizon") ? "horizon" : "m"), std::to_string(horizon),
                           horizon_bytes,
                           "(m + 2) packets of H + 1 predicted steps and H + 1 warm-up ages");
  s->m = static_cast<int>(m);
  s->horizon = static_cast<int>(horizon);
  const bool scalar = c.has("feedforward") && c.node()["feedforward"].IsScalar();
  s->feedforward_auto = !c.has("feedforward") || (scalar && c.getString("feedforward") == "auto");
  if (!s->feedforward_auto) s->N = c.getMatrix("feedforward");
}

// The q x p feed-forward as given (auto is computed, and right by construction).
void checkFeedforward(const YamlReader& c, const Scenario& s) {
  const int q = s.plant.inputSize(), p = s.plant.outputSize();
  if (s.feedforward_auto || (s.N.rows() == q && s.N.cols() == p)) return;
  throw ConfigError(c.where("feedforward"), shapeString(s.N),
                    "must be 'auto' or a " + std::to_string(q) + "x" + std::to_string(p) +
                        " matrix (inputs x outputs)");
}

// warmup_steps, and the memory the four variants' rows of a run take.
void parseWarmup(const YamlReader& root, Scenario* s) {
  s->warmup_steps = root.getInt("warmup_steps", s->horizon + 1);
  if (s->warmup_steps < s->horizon + 1) {
    throw ConfigError(root.where("warmup_steps"), std::to_string(s->warmup_steps),
                      "must be >= horizon + 1 = " + std::to_string(s->horizon + 1) +
                          " so the actuator buffer is full at k = 0");
  }
  const int n = s->plant.stateSize(), q = s->plant.inputSize(), p = s->plant.outputSize();
  // Four variants' rows (k, h, X, Y, U per step) kept for the results, and the age path.
  const double row_bytes = sizeof(int64_t) * 4 + 4 * 32.0 + 8.0 * (2 * p + n + q);
  requireMemoryWithinBound(
      root.where("steps") + " + warmup_steps",
      std::to_string(s->steps) + " + " + std::to_string(s->warmup_steps),
      4.0 * static_cast<double>(s->steps) * row_bytes +
          12.0 * (static_cast<double>(s->steps) + static_cast<double>(s->warmup_steps)),
      "4 variants x steps rows of the trajectory and the age path");
}

// delay: the age chain r_k of eq. (6) on ages 0..m, and its initial state.
void parseDelay(const YamlReader& d, Scenario* s) {
  d.rejectUnknownKeys({"states", "transition_matrix", "initial_state"});
  std::vector<int> states;
  for (int64_t v : d.getIntList("states")) {
    if (v < 0 || v > s->m) {
      throw ConfigError(d.where("states"), std::to_string(v),
                        "ages must be in 0..m = 0.." + std::to_string(s->m));
    }
    states.push_back(static_cast<int>(v));
  }
  s->age_chain = MarkovChain(states, d.getMatrix("transition_matrix"), d.location());
  // At θ = 0 the actuator applies at t_k what arrived before t_k: the packet of k itself cannot.
  if (s->actuator_phase == 0.0 && s->age_chain.indexOf(0) >= 0) {
    throw ConfigError(d.where("states"), "0", "ages must be >= 1 with actuator_phase 0");
  }
  std::string violation;
  if (!s->age_chain.respectsAgeStructure(&violation)) {
    throw ConfigError(d.where("transition_matrix"), "(matrix)", violation);
  }
  if (d.has("initial_state")) {
    const int64_t initial = d.getInt("initial_state");
    s->initial_age_index = s->age_chain.indexOf(static_cast<int>(initial));
    if (s->initial_age_index < 0) {
      throw ConfigError(d.where("initial_state"), std::to_string(initial),
                        "must be one of delay.states");
    }
  }
}

// A gain of a continuous plant's scenario (controller.@p key as @p given) on the model state.
Eigen::MatrixXd gainOnModelState(const Scenario& s, const std::string& key,
                                 const Eigen::MatrixXd& given) {
  const int n = s.continuous.stateSize(), q = s.continuous.inputSize();
  if (given.cols() == s.plant.stateSize()) return given;
  if (given.cols() != n) {
    throw ConfigError(s.source + ": controller." + key, shapeString(given),
                      "must be " + std::to_string(q) + "x" + std::to_string(n) + " or " +
                          std::to_string(q) + "x" + std::to_string(s.plant.stateSize()) +
                          " for actuator_phase " + formatDouble(s.actuator_phase));
  }
  // A gain on x alone acts as [K 0] on [x; U(k−1)].
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(q, s.plant.stateSize());
  K.leftCols(n) = given;
  return K;
}

// The discrete model of a continuous s.plant for T and θ, and s.K, s.fallback_K on its state.
void discretizeContinuous(Scenario* scenario) {
  Scenario& s = *scenario;
  const PlantMatrices& continuous = s.continuous;
  const int n = continuous.stateSize(), q = continuous.inputSize();
  const std::string at = s.source + ": plant.continuous (T = " + formatDouble(s.sampling_period_s) +
                         " s, actuator_phase = " + formatDouble(s.actuator_phase) + ")";
  const DelayedInputDiscretization d =
      discretizeDelayedInput(continuous.A, continuous.B, s.sampling_period_s, s.actuator_phase, at);
  s.plant = continuous;
  if (s.actuator_phase == 0.0) {
    s.plant.A = d.Phi;
    s.plant.B = d.Gamma0;
  } else {
    // U(k−1) acts during [t_k, t_k + θT): it becomes part of the state, eq. (1) stays exact.
    const AugmentedPair a = augment(d);
    s.plant.A = a.A;
    s.plant.B = a.B;
    s.plant.C = Eigen::MatrixXd::Zero(continuous.outputSize(), n + q);
    s.plant.C.leftCols(n) = continuous.C;
    s.plant.D = Eigen::MatrixXd::Zero(n + q, continuous.uncertaintyRows());
    s.plant.D.topRows(n) = continuous.D;
    s.plant.E1 = Eigen::MatrixXd::Zero(continuous.uncertaintyCols(), n + q);
    s.plant.E1.leftCols(n) = continuous.E1;
  }
  s.K = gainOnModelState(s, "K", s.K_given);
  s.fallback_K = gainOnModelState(s, "fallback_K", s.fallback_K_given);
}

// The file the scenario came from: source_file when given (the launch files set it when they load
// the scenario onto the parameter server), else the file the reader read; empty for a scenario
// from the parameter server without it, or from text.
std::string scenarioFile(const YamlReader& root) {
  if (!root.has("source_file")) return root.file();
  const std::string file = root.getString("source_file");
  if (file.empty()) throw ConfigError(root.where("source_file"), "''", "must name a file");
  return file;
}

}  // namespace

Scenario parseScenario(const YamlReader& root) {
  root.rejectUnknownKeys({"name", "sampling_period_s", "actuator_phase", "steps", "warmup_steps",
                          "seed", "plant", "uncertainty", "controller", "delay", "setpoint",
                          "disturbances", "estimator", "operating_point", "source_file"});
  Scenario s;
  s.source = root.location();
  s.source_file = scenarioFile(root);
  s.name = root.getString("name");
  parseTiming(root, &s);
  bool continuous = false;
  s.plant = parsePlant(root.child("plant"), &continuous);
  if (continuous) s.continuous = s.plant;
  parseOperatingPoint(root, &s);
  s.uncertainty = parseUncertainty(root.child("uncertainty"), s.plant);
  const YamlReader c = root.child("controller");
  parseController(c, continuous, &s);
  s.resolveModel(c.where("feedforward"));
  checkFeedforward(c, s);
  parseWarmup(root, &s);
  parseDelay(root.child("delay"), &s);
  s.setpoint = parseSetpoint(root.child("setpoint"), s.plant.outputSize());
  // At rest (warm-up, before the first step) the loop holds the operating point's output.
  if (s.hasOperatingPoint()) {
    s.setpoint.setRestValue(s.plant.C * s.modelOperatingPoint(), root.where("operating_point"));
  }
  s.disturbances = parseDisturbances(root, s.steps, s.measuredStates(), s.plant.stateSize());
  if (root.has("estimator")) s.estimator = parseEstimator(root.child("estimator"), s);
  return s;
}

Scenario loadScenario(const std::string& path) {
  return parseScenario(YamlReader::fromFile(path));
}

void Scenario::resolveModel(const std::string& where) {
  if (isContinuous()) {
    discretizeContinuous(this);
  } else {
    K = K_given;
    fallback_K = fallback_K_given;
  }
  if (feedforward_auto) N = computeFeedforward(plant.A, plant.B, plant.C, K, where);
}

void Scenario::setSamplingPeriod(double period_s, const std::string& where) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw ConfigError(where, formatDouble(period_s), "must be > 0 (seconds)");
  }
  sampling_period_s = period_s;
  resolveModel(where);
}

std::vector<int64_t> Scenario::sampleAges(uint64_t age_seed) const {
  Rng rng(age_seed);
  const std::vector<int> path = age_chain.samplePath(warmup_steps + steps, rng, initial_age_index);
  return std::vector<int64_t>(path.begin(), path.end());
}

}  // namespace ncs
