#include <gtest/gtest.h>

#include <iostream>

#include "loop/continuous_scenario.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/model/discretization.h"
#include "ncs_compensation/model/markov_chain.h"

namespace ncs {
namespace {

Scenario paper() {
  return loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
}

/// A random age sequence with r_{k+1} <= r_k + 1 and every r <= max_age.
std::vector<int64_t> randomAges(size_t n, int64_t max_age, uint64_t seed) {
  Rng rng(seed);
  std::vector<int64_t> ages(n);
  int64_t r = 0;
  for (auto& a : ages) {
    r = static_cast<int64_t>(rng.uniform() * static_cast<double>(std::min(r + 1, max_age) + 1));
    a = r;
  }
  return ages;
}

TEST(LoopSimulator, CompensatedEqualsDelayFreeExactlyForTheNominalPlant) {
  Scenario s = paper();
  s.uncertainty.kind = UncertaintyKind::kZero;
  for (int H : {3, 5}) {
    s.horizon = H;
    s.warmup_steps = H + 1;
    const PlantModel plant = s.plantModel();
    const Predictor predictor = s.predictor();
    const LoopResult free =
        simulateLoop(Variant::kDelayFree, plant, predictor, s.setpoint, {}, s.loopOptions());
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      const auto ages = randomAges(static_cast<size_t>(s.warmup_steps + s.steps), H, seed);
      const LoopResult comp =
          simulateLoop(Variant::kCompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
      ASSERT_EQ(comp.rows.size(), free.rows.size());
      for (size_t i = 0; i < comp.rows.size(); ++i) {
        // The prediction repeats the plant's own arithmetic (A x + B u with F = 0), so the
        // buffer's U(k|k-r) is bit for bit the delay-free U(k): exact equality, not a tolerance.
        EXPECT_EQ(comp.rows[i].x, free.rows[i].x) << "k=" << i << " seed=" << seed;
        EXPECT_EQ(comp.rows[i].u, free.rows[i].u) << "k=" << i << " seed=" << seed;
        EXPECT_FALSE(comp.rows[i].held);
      }
    }
  }
}

TEST(LoopSimulator, PredictionsEqualTheTrueStatesForTheNominalPlant) {
  Scenario s = paper();
  s.uncertainty.kind = UncertaintyKind::kZero;
  const PlantModel plant = s.plantModel();
  const Predictor predictor = s.predictor();
  const LoopResult free =
      simulateLoop(Variant::kDelayFree, plant, predictor, s.setpoint, {}, s.loopOptions());
  for (int64_t src : {0, 50, 97, 150}) {
    const Prediction p = predictor.predict(src, free.rows[static_cast<size_t>(src)].x, s.setpoint);
    for (int j = 0; j <= s.horizon; ++j) {
      EXPECT_LT((p.x.col(j) - free.rows[static_cast<size_t>(src + j)].x).norm(), 1e-12);
    }
  }
}

TEST(LoopSimulator, UncertainPlantMakesThePredictionInexactAndUncompensatedWorse) {
  const Scenario s = paper();
  const auto ages = s.sampleAges(s.seed);
  const PlantModel plant = s.plantModel();
  const Predictor predictor = s.predictor();
  const LoopResult comp =
      simulateLoop(Variant::kCompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
  const LoopResult unc =
      simulateLoop(Variant::kUncompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
  ASSERT_EQ(comp.rows.size(), 200u);
  EXPECT_EQ(comp.rows.front().k, 0);
  EXPECT_LT(comp.rows.front().source_k, 0);  // warm-up packets are in the buffer at k = 0
  for (size_t i = 0; i < comp.rows.size(); ++i) {
    EXPECT_EQ(comp.rows[i].age, ages[i + static_cast<size_t>(s.warmup_steps)]);
    EXPECT_EQ(comp.rows[i].source_k, comp.rows[i].k - comp.rows[i].age);
    EXPECT_EQ(unc.rows[i].age, comp.rows[i].age);
  }
  double diff = 0.0;
  for (size_t i = 0; i < comp.rows.size(); ++i) diff += (comp.rows[i].u - unc.rows[i].u).norm();
  EXPECT_GT(diff, 1.0);
}

TEST(LoopSimulator, AgesBeyondTheHorizonHoldTheLastValue) {
  Scenario s = paper();
  s.uncertainty.kind = UncertaintyKind::kZero;
  std::vector<int64_t> ages(static_cast<size_t>(s.warmup_steps + s.steps), 1);
  // Network collapse around k = 20: no new packet for 8 steps, the age climbs to 9 > H = 3.
  const size_t k20 = 20 + static_cast<size_t>(s.warmup_steps);
  for (size_t i = 0; i < 9; ++i) ages[k20 + i] = 1 + static_cast<int64_t>(i);
  const LoopResult r = simulateLoop(Variant::kCompensated, s.plantModel(), s.predictor(),
                                    s.setpoint, ages, s.loopOptions());
  int held = 0;
  for (const auto& row : r.rows) {
    if (row.age > s.horizon) {
      EXPECT_TRUE(row.held) << row.k;
      EXPECT_EQ(row.u, r.rows[static_cast<size_t>(row.k - 1)].u);
      ++held;
    } else {
      EXPECT_FALSE(row.held);
    }
  }
  EXPECT_EQ(held, 9 - 3);
  EXPECT_EQ(r.actuator.held, 6u);
}

TEST(LoopSimulator, RejectsImpossibleAgeSequencesAndShortWarmup) {
  Scenario s = paper();
  std::vector<int64_t> ages(static_cast<size_t>(s.warmup_steps + s.steps), 1);
  ages[10] = 3;  // jumps from 1 to 3
  try {
    simulateLoop(Variant::kCompensated, s.plantModel(), s.predictor(), s.setpoint, ages,
                 s.loopOptions());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "ages[10]");
    EXPECT_NE(e.rule().find("at most one"), std::string::npos);
  }
  ages[10] = -1;
  EXPECT_THROW(simulateLoop(Variant::kCompensated, s.plantModel(), s.predictor(), s.setpoint, ages,
                            s.loopOptions()),
               ConfigError);
  LoopOptions o = s.loopOptions();
  o.warmup_steps = s.horizon;
  EXPECT_THROW(simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(), s.setpoint, {}, o),
               ConfigError);
}

TEST(LoopSimulator, VariantNamesRoundTrip) {
  for (Variant v : allVariants()) EXPECT_EQ(parseVariant(toString(v), "v"), v);
  EXPECT_THROW(parseVariant("fast", "v"), ConfigError);
}

Scenario continuousNominal() {
  Scenario s = parseScenario(YamlReader::fromString(continuousScenarioText(), "c.yaml"));
  s.uncertainty.kind = UncertaintyKind::kZero;
  return s;
}

double maxDiff(const LoopResult& a, const LoopResult& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.rows.size(); ++i) {
    d = std::max(d, (a.rows[i].x - b.rows[i].x).cwiseAbs().maxCoeff());
    d = std::max(d, (a.rows[i].u - b.rows[i].u).cwiseAbs().maxCoeff());
  }
  return d;
}

TEST(LoopSimulator, ContinuousPlantWithPhaseHalfCompensatedEqualsDelayFree) {
  const Scenario s = continuousNominal();
  ASSERT_DOUBLE_EQ(s.actuator_phase, 0.5);
  // The loop is a real one: the nominal closed loop is stable and y tracks h = 1.
  const Eigen::MatrixXd closed = s.plant.A - s.plant.B * s.K;
  EXPECT_LT(closed.eigenvalues().cwiseAbs().maxCoeff(), 1.0);
  const PlantModel plant = s.plantModel();    // integrates the continuous plant, u(k-1) then u(k)
  const Predictor predictor = s.predictor();  // predicts on [x; u(k-1)]
  const LoopResult free =
      simulateLoop(Variant::kDelayFree, plant, predictor, s.setpoint, {}, s.loopOptions());
  EXPECT_NEAR(free.rows[99].y(0), 1.0, 1e-3);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const auto ages = randomAges(static_cast<size_t>(s.warmup_steps + s.steps), s.horizon, seed);
    const LoopResult comp =
        simulateLoop(Variant::kCompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
    ASSERT_EQ(comp.rows.size(), free.rows.size());
    // The plant is integrated in two pieces, the prediction uses [[Phi, Gamma1], [0, 0]]: equal
    // to rounding, not bit for bit.
    EXPECT_LE(maxDiff(comp, free), 1e-12) << "seed " << seed;
    std::cout << "continuous plant, theta 0.5, seed " << seed << ": max |compensated - delay-free| "
              << maxDiff(comp, free) << "\n";
    const LoopResult unc =
        simulateLoop(Variant::kUncompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
    EXPECT_GT(maxDiff(unc, free), 1e-2) << "seed " << seed;  // the delay does matter
  }
}

TEST(LoopSimulator, ContinuousPredictionWithoutThePhaseDelayIsNotExact) {
  // Predicting with the plain ZOH pair (as if U(k) acted from t_k) on the same plant breaks the
  // equality: the test above would catch a plant or model that ignored θ.
  const Scenario s = continuousNominal();
  const ZohPair zoh = zeroOrderHold(s.continuous.A, s.continuous.B, s.sampling_period_s, "test");
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3), B = Eigen::MatrixXd::Zero(3, 1);
  A.topLeftCorner(2, 2) = zoh.Ad;
  B.topRows(2) = zoh.Bd;
  B(2, 0) = 1.0;
  const Predictor naive(PredictorOptions{A, B, s.K, s.N, s.horizon}, "naive");
  const PlantModel plant = s.plantModel();
  const auto ages = randomAges(static_cast<size_t>(s.warmup_steps + s.steps), s.horizon, 1);
  const LoopResult free =
      simulateLoop(Variant::kDelayFree, plant, naive, s.setpoint, {}, s.loopOptions());
  const LoopResult comp =
      simulateLoop(Variant::kCompensated, plant, naive, s.setpoint, ages, s.loopOptions());
  EXPECT_GT(maxDiff(comp, free), 1e-4);
}

TEST(LoopSimulator, AugmentedPredictionEqualsTheContinuousPlantsStates) {
  const Scenario s = continuousNominal();
  const PlantModel plant = s.plantModel();
  const Predictor predictor = s.predictor();
  const LoopResult free =
      simulateLoop(Variant::kDelayFree, plant, predictor, s.setpoint, {}, s.loopOptions());
  for (int64_t src : {0, 50, 97, 150}) {
    // X(s) = [x(s); u(s-1)], as the controller builds it from a Measurement's x and u_prev.
    const StepRecord& row = free.rows[static_cast<size_t>(src)];
    const Eigen::VectorXd X = s.modelState(row.x.head(2), row.x.tail(1));
    const Prediction p = predictor.predict(src, X, s.setpoint);
    for (int j = 0; j <= s.horizon; ++j) {
      const StepRecord& later = free.rows[static_cast<size_t>(src + j)];
      EXPECT_LE((p.x.col(j) - later.x).cwiseAbs().maxCoeff(), 1e-12) << "s=" << src << " j=" << j;
      EXPECT_LE((p.u.col(j) - later.u).cwiseAbs().maxCoeff(), 1e-12) << "s=" << src << " j=" << j;
    }
  }
}

/// Σ_k ‖X_a(k) − X_b(k)‖_1 over the run: how far a loop's trajectory strays from another's.
double stateDistance(const LoopResult& a, const LoopResult& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.rows.size(); ++i) d += (a.rows[i].x - b.rows[i].x).cwiseAbs().sum();
  return d;
}

TEST(LoopSimulator, ConsistentEqualsCompensatedForTheNominalPlantWithItsAgeChain) {
  // F = 0, warm start, the paper's age chain: every applied input is the delay-free one, so the
  // correction d is a sum of rounding differences (here exactly 0) and the two loops agree.
  Scenario s = paper();
  s.uncertainty.kind = UncertaintyKind::kZero;
  const PlantModel plant = s.plantModel();
  const Predictor predictor = s.predictor();
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const auto ages = s.sampleAges(seed);
    const LoopResult comp =
        simulateLoop(Variant::kCompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
    const LoopResult cons =
        simulateLoop(Variant::kConsistent, plant, predictor, s.setpoint, ages, s.loopOptions());
    ASSERT_EQ(cons.rows.size(), comp.rows.size());
    EXPECT_LE(maxDiff(cons, comp), 1e-12) << "seed " << seed;
    std::cout << "F = 0, seed " << seed << ": max |consistent - compensated| "
              << maxDiff(cons, comp) << "\n";
    for (size_t i = 0; i < cons.rows.size(); ++i) {
      EXPECT_EQ(cons.rows[i].age, comp.rows[i].age);
      EXPECT_EQ(cons.rows[i].source_k, comp.rows[i].source_k);
    }
    EXPECT_GT(cons.actuator.applied, 0u);
  }
}

TEST(LoopSimulator, AfterADisturbanceConsistentDiffersAndStaysCloserToDelayFree) {
  // A state impulse at k = 50 is unknown to every packet computed before it: the compensated
  // actuator keeps applying predictions that assumed the packet's own inputs, the consistent one
  // corrects them for the inputs it really applied, and once every packet in use was computed
  // after the impulse (s >= 50) it is the delay-free loop again (F = 0).
  Scenario s = paper();
  s.uncertainty.kind = UncertaintyKind::kZero;
  s.disturbances = {Disturbance{50, (Eigen::VectorXd(2) << 0.5, -0.3).finished()}};
  const PlantModel plant = s.plantModel();
  const Predictor predictor = s.predictor();
  const LoopResult free =
      simulateLoop(Variant::kDelayFree, plant, predictor, s.setpoint, {}, s.loopOptions());
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const auto ages = s.sampleAges(seed);
    const LoopResult comp =
        simulateLoop(Variant::kCompensated, plant, predictor, s.setpoint, ages, s.loopOptions());
    const LoopResult cons =
        simulateLoop(Variant::kConsistent, plant, predictor, s.setpoint, ages, s.loopOptions());
    for (size_t i = 0; i < 50; ++i) {
      EXPECT_EQ(cons.rows[i].x, comp.rows[i].x) << "k=" << i << " seed=" << seed;
      EXPECT_EQ(cons.rows[i].u, comp.rows[i].u) << "k=" << i << " seed=" << seed;
    }
    EXPECT_GT(maxDiff(cons, comp), 1e-3) << "seed " << seed;
    // Once the packet in use was computed after the impulse, the consistent actuator applies the
    // delay-free law on the true state, N h(k) − K X(k); the compensated one does not.
    double law_cons = 0.0, law_comp = 0.0;
    for (size_t i = 50; i < cons.rows.size(); ++i) {
      const StepRecord& c = cons.rows[i];
      if (c.source_k < 50) continue;
      law_cons = std::max(law_cons, (c.u - (s.N * c.setpoint - s.K * c.x)).cwiseAbs().maxCoeff());
      const StepRecord& p = comp.rows[i];
      law_comp = std::max(law_comp, (p.u - (s.N * p.setpoint - s.K * p.x)).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(law_cons, 1e-12) << "seed " << seed;
    EXPECT_GT(law_comp, 1e-3) << "seed " << seed;
    const double d_comp = stateDistance(comp, free), d_cons = stateDistance(cons, free);
    EXPECT_LT(d_cons, d_comp) << "seed " << seed;
    std::cout << "disturbance at k=50, seed " << seed << ": sum |X - X_delay_free| compensated "
              << d_comp << ", consistent " << d_cons << "; max |u - (N h - K X)| after s >= 50: "
              << "compensated " << law_comp << ", consistent " << law_cons << "\n";
  }
  // The impulse acts: without it the delay-free loop is another one.
  EXPECT_NE(free.rows[51].x, simulateLoop(Variant::kDelayFree, plant, predictor, s.setpoint, {},
                                          LoopOptions{s.steps, s.warmup_steps})
                                 .rows[51]
                                 .x);
}

TEST(LoopSimulator, DisturbancesOutsideTheRunOrOfTheWrongSizeAreRefused) {
  const Scenario s = paper();
  LoopOptions o = s.loopOptions();
  o.disturbances = {Disturbance{200, Eigen::VectorXd::Ones(2)}};
  EXPECT_THROW(simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(), s.setpoint, {}, o),
               ConfigError);
  o.disturbances = {Disturbance{10, Eigen::VectorXd::Ones(3)}};
  EXPECT_THROW(simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(), s.setpoint, {}, o),
               ConfigError);
}

}  // namespace
}  // namespace ncs

namespace ncs {
namespace {

TEST(LoopSimulator, ProcessNoiseIsAddedFromKZeroOnAndIsTheSameInEveryVariant) {
  Scenario s = paper();
  s.uncertainty.kind = UncertaintyKind::kZero;
  LoopOptions options = s.loopOptions();
  options.process_noise =
      ProcessNoise::fromCovariance(1e-4 * Eigen::MatrixXd::Identity(2, 2), 9, "W");
  const std::vector<int64_t> ages = s.sampleAges(s.seed);
  const LoopResult quiet = simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(),
                                        s.setpoint, ages, s.loopOptions());
  const LoopResult noisy =
      simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(), s.setpoint, ages, options);
  // X(0) is the warm-up's rest state in both; X(1) differs by w(0) exactly.
  EXPECT_EQ(quiet.rows[0].x, noisy.rows[0].x);
  EXPECT_TRUE((noisy.rows[1].x - quiet.rows[1].x).isApprox(options.process_noise.at(0, 2), 1e-12));
  // The draws depend on (seed, k) alone: a second run is the same, and the compensated loop
  // (another path through the code) sees the same w(k): with the nominal plant and ages all 0
  // its prediction error is exactly the noise it cannot know.
  const LoopResult again =
      simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(), s.setpoint, ages, options);
  for (size_t i = 0; i < noisy.rows.size(); ++i) EXPECT_EQ(noisy.rows[i].x, again.rows[i].x);
  const std::vector<int64_t> zero_ages(ages.size(), 0);
  const LoopResult comp = simulateLoop(Variant::kCompensated, s.plantModel(), s.predictor(),
                                       s.setpoint, zero_ages, options);
  for (size_t i = 0; i < noisy.rows.size(); ++i)
    EXPECT_TRUE(comp.rows[i].x.isApprox(noisy.rows[i].x, 1e-12)) << i;
  options.process_noise.G = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(
      simulateLoop(Variant::kDelayFree, s.plantModel(), s.predictor(), s.setpoint, ages, options),
      ConfigError);
}

}  // namespace
}  // namespace ncs
