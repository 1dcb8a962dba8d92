// Proves Z(k+1) = Π(r_k) Z(k) against a direct simulation of the compensated loop (simulateLoop,
// Predictor, PlantModel), and shows where the paper's printed matrices fail that simulation; the
// same for the consistent actuator's loop (Formulation::kConsistent, Variant::kConsistent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/extended_model.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {
namespace {

Eigen::MatrixXd randomMatrix(int rows, int cols, Rng& rng, double scale = 1.0) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = scale * rng.uniform(-1.0, 1.0);
  return m;
}

/// Ages r_{k+1} ∈ lo..min(r_k + 1, m), the structure of the newest-packet buffer.
std::vector<int64_t> admissibleAges(size_t count, int lo, int m, Rng& rng) {
  std::vector<int64_t> ages(count);
  int64_t r = lo;
  for (auto& a : ages) {
    const int64_t hi = std::min<int64_t>(r + 1, m);
    r = lo + static_cast<int64_t>(rng.uniform() * static_cast<double>(hi - lo + 1));
    a = r;
  }
  return ages;
}

/// A compensated loop with a set-point pulse that leaves a non-zero state once h is back at 0.
struct Loop {
  PlantModel plant;
  Predictor predictor;
  SetpointSchedule setpoint;
  LoopOptions options;
  std::vector<int64_t> ages;  // k = −W..N−1
  LoopResult result;
  int64_t pulse_end = 0;  // h(t) = 0 for t >= pulse_end

  int64_t age(int64_t k) const { return ages[static_cast<size_t>(k + options.warmup_steps)]; }
  const Eigen::VectorXd& x(int64_t k) const { return result.rows[static_cast<size_t>(k)].x; }
  const Eigen::VectorXd& u(int64_t k) const { return result.rows[static_cast<size_t>(k)].u; }

  /// The prediction the loop's errors are taken against: the controller's own X̂(k|k−i)
  /// (Predictor::predict), or for the consistent loop X̃(k|k−i), integrated here from X(k−i) by
  /// the nominal model with the inputs the simulation really applied (needs k − i ≥ 0).
  Eigen::VectorXd prediction(int64_t k, int i) const {
    if (result.variant != Variant::kConsistent)
      return predictor.predict(k - i, x(k - i), setpoint).x.col(i);
    const PredictorOptions& o = predictor.options();
    Eigen::VectorXd xt = x(k - i);
    for (int64_t t = k - i; t < k; ++t) xt = o.A * xt + o.B * u(t);
    return xt;
  }

  /// Z(k) from the simulation: X(k) and the errors against prediction(k, i), i = 1..m.
  Eigen::VectorXd z(int64_t k, int m) const {
    std::vector<Eigen::VectorXd> predictions;
    for (int i = 1; i <= m; ++i) predictions.push_back(prediction(k, i));
    return extendedState(x(k), predictions);
  }
};

Loop makeLoop(const PlantMatrices& pm, const UncertaintyOptions& uo, const Eigen::MatrixXd& K,
              int m, std::vector<int64_t> ages, int64_t steps, Rng& rng,
              Variant variant = Variant::kCompensated) {
  Loop loop;
  loop.plant = PlantModel(pm, Uncertainty(uo, pm.uncertaintyRows(), pm.uncertaintyCols(), "test"));
  const Eigen::MatrixXd N = randomMatrix(pm.inputSize(), pm.outputSize(), rng);
  loop.predictor = Predictor(PredictorOptions{pm.A, pm.B, K, N, m}, "test");
  loop.pulse_end = 3;
  loop.setpoint = SetpointSchedule({{0, Eigen::VectorXd::Constant(pm.outputSize(), 1.0)},
                                    {loop.pulse_end, Eigen::VectorXd::Zero(pm.outputSize())}},
                                   pm.outputSize(), "test");
  loop.options = LoopOptions{steps, m + 1};
  loop.ages = std::move(ages);
  loop.result =
      simulateLoop(variant, loop.plant, loop.predictor, loop.setpoint, loop.ages, loop.options);
  return loop;
}

PlantMatrices randomPlant(int n, int q, Rng& rng) {
  PlantMatrices p;
  p.A = randomMatrix(n, n, rng, 0.8);
  p.B = randomMatrix(n, q, rng);
  p.C = randomMatrix(1 + static_cast<int>(rng.uniform() * 2.0), n, rng);
  const int s1 = 1 + static_cast<int>(rng.uniform() * 2.0),
            s2 = 1 + static_cast<int>(rng.uniform() * 2.0);
  p.D = randomMatrix(n, s1, rng, 0.5);
  p.E1 = randomMatrix(s2, n, rng, 0.5);
  p.E2 = randomMatrix(s2, q, rng, 0.5);
  return p;
}

struct Residuals {
  double one_step = 0.0;  ///< max_k ‖Z(k+1) − Π(r_k) Z(k)‖ / ‖Z(k+1)‖ (Z from the simulation)
  double propagated = 0.0;  ///< max_k ‖Z_sim(k) − Π…Π Z_sim(k0)‖ / max_k ‖Z_sim(k)‖
  Eigen::VectorXd worst;    ///< the one-step residual with the largest norm
};

Residuals compare(const Loop& loop, const ExtendedModel& model, int64_t k0, int64_t k1) {
  Residuals out;
  const int m = model.m();
  Eigen::VectorXd propagated = loop.z(k0, m);
  double scale = 0.0;
  std::vector<Eigen::VectorXd> sim;
  for (int64_t k = k0; k <= k1; ++k) sim.push_back(loop.z(k, m));
  for (const auto& z : sim) scale = std::max(scale, z.norm());
  for (int64_t k = k0; k < k1; ++k) {
    const Eigen::MatrixXd Pi =
        model.Pi(static_cast<int>(loop.age(k)), loop.plant.uncertainty().at(k));
    const Eigen::VectorXd& zk = sim[static_cast<size_t>(k - k0)];
    const Eigen::VectorXd& znext = sim[static_cast<size_t>(k + 1 - k0)];
    const Eigen::VectorXd residual = znext - Pi * zk;
    // Relative to the step's own size: |Z(k+1)| or |Π||Z(k)|, whichever is larger.
    const double rel = residual.norm() / std::max({znext.norm(), Pi.norm() * zk.norm(), 1e-300});
    if (rel > out.one_step) {
      out.one_step = rel;
      out.worst = residual;
    }
    propagated = Pi * propagated;
    out.propagated = std::max(out.propagated, (znext - propagated).norm() / scale);
  }
  return out;
}

TEST(ExtendedModel, DerivedModelReproducesTheSimulatedLoopForRandomPlants) {
  Rng rng(20240611);
  int cases = 0;
  for (int n = 1; n <= 3; ++n) {
    for (int q = 1; q <= 2; ++q) {
      for (int m = 1; m <= 4; ++m) {
        for (int repeat = 0; repeat < 2; ++repeat) {
          const PlantMatrices pm = randomPlant(n, q, rng);
          const Eigen::MatrixXd K = randomMatrix(q, n, rng, 0.5);
          UncertaintyOptions uo;
          uo.kind = repeat == 0 ? UncertaintyKind::kRandom : UncertaintyKind::kSin;
          uo.seed = static_cast<uint64_t>(cases + 1);
          const int64_t steps = 40;
          // Ages 1..m as the paper's P^r; every other case also lets age 0 (a fresh packet) in.
          const int lo = (cases % 2 == 0) ? 1 : 0;
          const Loop loop =
              makeLoop(pm, uo, K, m, admissibleAges(static_cast<size_t>(steps + m + 1), lo, m, rng),
                       steps, rng);
          const ExtendedModel model(pm, K, m, Formulation::kDerived, "test");
          // From k0 on every packet in Z (sources k−m .. k) was computed with h = 0.
          const Residuals r = compare(loop, model, loop.pulse_end + m, steps - 1);
          EXPECT_LT(r.one_step, 1e-12) << "n=" << n << " q=" << q << " m=" << m;
          EXPECT_LT(r.propagated, 1e-12) << "n=" << n << " q=" << q << " m=" << m;
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 48);
}

TEST(ExtendedModel, PaperScenarioZIsNonTrivialAndMatchesTheDerivedModel) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  Rng rng(5);
  const int m = s.m;
  const Loop loop = makeLoop(s.plant, s.uncertainty, s.K, m,
                             admissibleAges(static_cast<size_t>(60 + m + 1), 1, m, rng), 60, rng);
  const ExtendedModel derived(s.plant, s.K, m, Formulation::kDerived, "paper");
  const Residuals r = compare(loop, derived, loop.pulse_end + m, 59);
  EXPECT_LT(r.one_step, 1e-12);
  EXPECT_LT(r.propagated, 1e-12);
  // The errors are not trivially zero: F(k) = sin(k) makes the prediction inexact.
  const Eigen::VectorXd z = loop.z(20, m);
  EXPECT_GT(z.tail(m * 2).norm(), 1e-4 * z.head(2).norm());
}

// Erratum: the printed Γ(r_k) of eq. (14) has a zero last block row (and eq. (13), line 1,
// e(k+1|k) = (ΔA − ΔBK)X + ΔBK e(k|k−r)). The simulation disagrees, by exactly B K e(k|k−r_k)
// in the last block (the e(k+1|k) row).
TEST(ExtendedModel, PrintedGammaFailsTheSimulationByBKeInTheLastBlock) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  Rng rng(9);
  const int m = s.m, n = 2;
  const Loop loop = makeLoop(s.plant, s.uncertainty, s.K, m,
                             admissibleAges(static_cast<size_t>(60 + m + 1), 1, m, rng), 60, rng);
  const ExtendedModel paper(s.plant, s.K, m, Formulation::kPaper, "paper");
  const Residuals r = compare(loop, paper, loop.pulse_end + m, 59);
  EXPECT_GT(r.one_step, 1e-3);
  for (int64_t k = loop.pulse_end + m; k < 59; ++k) {
    const Eigen::VectorXd zk = loop.z(k, m), znext = loop.z(k + 1, m);
    const int age = static_cast<int>(loop.age(k));
    const Eigen::VectorXd residual = znext - paper.Pi(age, loop.plant.uncertainty().at(k)) * zk;
    const Eigen::VectorXd e_r = zk.segment((m + 1 - age) * n, n);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(zk.size());
    expected.tail(n) = s.plant.B * s.K * e_r;
    EXPECT_LT((residual - expected).norm(), 1e-12 * (1.0 + zk.norm())) << "k=" << k;
  }
}

// Erratum: §5 prints Ê1 with four block rows [E1 0 0] (three block columns: 8×6 with E1 2×2)
// and labels it 8×4, the size of Ê2(r_k) printed below it. Z has m+1 = 4 blocks of n = 2, so
// D̂F̂Ê1 Z = [ΔA X; …; ΔA X] needs 8×8: the code's Ê1 is the printed matrix, entry for entry, with
// one more zero block column, as the general §4 form [E1 0 … 0] (m+1 block columns) reads.
TEST(ExtendedModel, E1hatHasOneBlockColumnPerBlockOfZ) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const ExtendedModel model(s.plant, s.K, 3, Formulation::kDerived, "paper");
  // §5 as printed: E1 = [0.02 0.17; 0.15 0.12], Ê1 = [E1 0 0] in each of the four block rows.
  Eigen::MatrixXd E1(2, 2);
  E1 << 0.02, 0.17, 0.15, 0.12;
  ASSERT_EQ(s.plant.E1, E1);  // the scenario carries the printed E1
  Eigen::MatrixXd printed = Eigen::MatrixXd::Zero(8, 6);
  for (int b = 0; b < 4; ++b) printed.block(2 * b, 0, 2, 2) = E1;
  const Eigen::MatrixXd& E1hat = model.E1hat();
  ASSERT_EQ(E1hat.rows(), printed.rows());
  ASSERT_EQ(E1hat.cols(), printed.cols() + 2);
  EXPECT_EQ(Eigen::MatrixXd(E1hat.leftCols(6)), printed);
  EXPECT_TRUE(E1hat.rightCols(2).isZero());
  EXPECT_EQ(E1hat.cols(), model.extendedSize());
  Rng rng(3);
  const Eigen::VectorXd z = randomMatrix(8, 1, rng);
  const Eigen::MatrixXd F = s.plantModel().uncertainty().at(1);
  const Eigen::VectorXd dA_x = s.plant.D * F * s.plant.E1 * z.head(2);
  const Eigen::VectorXd got = model.Dhat() * model.Fhat(F) * model.E1hat() * z;
  for (int b = 0; b < 4; ++b) EXPECT_LT((got.segment(2 * b, 2) - dA_x).norm(), 1e-15);
}

TEST(ExtendedModel, LambdaAndE2hatMatchThePrint) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const ExtendedModel model(s.plant, s.K, 3, Formulation::kPaper, "paper");
  const Eigen::MatrixXd& A = s.plant.A;
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(8, 8);
  lambda.block(0, 0, 2, 2) = A;
  lambda.block(2, 4, 2, 2) = A;
  lambda.block(4, 6, 2, 2) = A;
  EXPECT_EQ(model.Lambda(), lambda);
  // Ê2(2): [−E2 δ(r−3)E2 δ(r−2)E2 δ(r−1)E2] = [−E2 0 E2 0] in every block row.
  const Eigen::MatrixXd E2 = model.E2hat(2);
  for (int b = 0; b < 4; ++b) {
    EXPECT_EQ(Eigen::MatrixXd(E2.block(2 * b, 0, 2, 1)), Eigen::MatrixXd(-s.plant.E2));
    EXPECT_EQ(Eigen::MatrixXd(E2.block(2 * b, 2, 2, 1)), s.plant.E2);
    EXPECT_TRUE(E2.block(2 * b, 1, 2, 1).isZero());
    EXPECT_TRUE(E2.block(2 * b, 3, 2, 1).isZero());
  }
}

// The consistent actuator's loop: ẽ(k|s) = X(k) − X̃(k|s), X̃ integrated with the applied inputs,
// on a plant that differs from the model (F(k) random or sin(k)), with ages 0..m or 1..m.
TEST(ExtendedModel, ConsistentModelReproducesTheConsistentLoopForRandomPlants) {
  Rng rng(20261215);
  int cases = 0;
  double paper_model_miss = INFINITY, error_size = INFINITY;
  for (int n = 1; n <= 3; ++n) {
    for (int q = 1; q <= 2; ++q) {
      for (int m = 1; m <= 4; ++m) {
        for (int repeat = 0; repeat < 2; ++repeat) {
          const PlantMatrices pm = randomPlant(n, q, rng);
          const Eigen::MatrixXd K = randomMatrix(q, n, rng, 0.5);
          UncertaintyOptions uo;
          uo.kind = repeat == 0 ? UncertaintyKind::kRandom : UncertaintyKind::kSin;
          uo.seed = static_cast<uint64_t>(cases + 1);
          const int64_t steps = 40;
          const int lo = (cases % 2 == 0) ? 1 : 0;
          const Loop loop =
              makeLoop(pm, uo, K, m, admissibleAges(static_cast<size_t>(steps + m + 1), lo, m, rng),
                       steps, rng, Variant::kConsistent);
          const ExtendedModel model(pm, K, m, Formulation::kConsistent, "test");
          const int64_t k0 = loop.pulse_end + m;
          const Residuals r = compare(loop, model, k0, steps - 1);
          EXPECT_LT(r.one_step, 1e-12) << "n=" << n << " q=" << q << " m=" << m;
          EXPECT_LT(r.propagated, 1e-12) << "n=" << n << " q=" << q << " m=" << m;
          // Not trivially so: the errors are non-zero and the compensated loop's model misses.
          const Eigen::VectorXd z = loop.z(k0 + 5, m);
          error_size = std::min(error_size, z.tail(m * n).norm() / z.head(n).norm());
          const ExtendedModel derived(pm, K, m, Formulation::kDerived, "test");
          paper_model_miss =
              std::min(paper_model_miss, compare(loop, derived, k0, steps - 1).one_step);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 48);
  EXPECT_GT(error_size, 1e-6);
  EXPECT_GT(paper_model_miss, 1e-6);
}

// On the paper's plant: the consistent model matches the consistent loop; the compensated loop's
// (derived) model misses it by exactly the nominal feedback it puts into the error rows,
// −(Γ_derived(r) − Γ_consistent(r)) L Z: B K (ẽ(k|k−(m−b)) − ẽ(k|k−r_k)) in block row b = 1..m−1
// and −B K ẽ(k|k−r_k) in the last; and the consistent model does not fit the compensated loop.
TEST(ExtendedModel, PaperScenarioConsistentLoopMatchesOnlyTheConsistentModel) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  Rng rng(7);
  const int m = s.m, n = 2;
  const std::vector<int64_t> ages = admissibleAges(static_cast<size_t>(60 + m + 1), 1, m, rng);
  Rng rng_a(11), rng_b(11);  // the same N for both loops
  const Loop loop = makeLoop(s.plant, s.uncertainty, s.K, m, ages, 60, rng_a, Variant::kConsistent);
  const Loop compensated = makeLoop(s.plant, s.uncertainty, s.K, m, ages, 60, rng_b);
  const ExtendedModel consistent(s.plant, s.K, m, Formulation::kConsistent, "paper");
  const ExtendedModel derived(s.plant, s.K, m, Formulation::kDerived, "paper");
  const int64_t k0 = loop.pulse_end + m;
  const Residuals r = compare(loop, consistent, k0, 59);
  EXPECT_LT(r.one_step, 1e-12);
  EXPECT_LT(r.propagated, 1e-12);
  const Eigen::VectorXd z20 = loop.z(20, m);
  EXPECT_GT(z20.tail(m * n).norm(), 1e-4 * z20.head(n).norm());
  EXPECT_GT(compare(compensated, consistent, k0, 59).one_step, 1e-3);
  EXPECT_GT(compare(loop, derived, k0, 59).one_step, 1e-3);
  const Eigen::MatrixXd BK = s.plant.B * s.K;
  for (int64_t k = k0; k < 59; ++k) {
    const Eigen::VectorXd zk = loop.z(k, m), znext = loop.z(k + 1, m);
    const int age = static_cast<int>(loop.age(k));
    const Eigen::VectorXd residual = znext - derived.Pi(age, loop.plant.uncertainty().at(k)) * zk;
    const Eigen::VectorXd e_r = zk.segment((m + 1 - age) * n, n);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(zk.size());
    for (int b = 1; b < m; ++b)
      expected.segment(b * n, n) = BK * (zk.segment((b + 1) * n, n) - e_r);
    expected.tail(n) = -BK * e_r;
    EXPECT_LT((residual - expected).norm(), 1e-12 * (1.0 + zk.norm())) << "k=" << k;
  }
}

// With F = 0 the consistent loop's errors vanish after m steps whatever the ages (they are a pure
// shift, ẽ(k+1|s) = A ẽ(k|s), independent of the mode): every product of m nominal modes has zero
// error rows and (A − BK)^m in the X block, so from then on the loop is the delay-free one.
TEST(ExtendedModel, ConsistentNominalLoopIsDelayFreeAfterMSteps) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  const int m = s.m, n = 2;
  const ExtendedModel model(s.plant, s.K, m, Formulation::kConsistent, "paper");
  const ExtendedModel derived(s.plant, s.K, m, Formulation::kDerived, "paper");
  const Eigen::MatrixXd closed = s.plant.A - s.plant.B * s.K;
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < m; ++i) power = closed * power;
  Rng rng(13);
  double derived_error_rows = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const int N = model.extendedSize();
    Eigen::MatrixXd product = Eigen::MatrixXd::Identity(N, N), other = product;
    for (int64_t r : admissibleAges(static_cast<size_t>(m), 0, m, rng)) {
      product = model.nominal(static_cast<int>(r)) * product;
      other = derived.nominal(static_cast<int>(r)) * other;
    }
    EXPECT_LT(product.bottomRows(m * n).norm(), 1e-15) << "trial " << trial;
    EXPECT_LT((product.topLeftCorner(n, n) - power).norm(), 1e-12) << "trial " << trial;
    derived_error_rows = std::max(derived_error_rows, other.bottomRows(m * n).norm());
  }
  // The compensated loop's errors can feed each other through B K e(k|k−r) (not for all-0 ages).
  EXPECT_GT(derived_error_rows, 1e-3);
}

// Hence the mean-square test works on the consistent model unchanged and gives ρ(T) = ρ(A − BK)²
// for any K and chain (the error block has radius 0), also where the compensated loop's error
// block dominates (MeanSquare.RadiusIsNotAlwaysTheClosedLoopRadiusSquared: K = [30 10]).
TEST(ExtendedModel, ConsistentMeanSquareRadiusIsTheClosedLoopRadiusSquared) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  Eigen::MatrixXd fast(1, 2);
  fast << 30.0, 10.0;
  for (const Eigen::MatrixXd& K : {s.K, fast}) {
    const ExtendedModel model(s.plant, K, s.m, Formulation::kConsistent, "consistent");
    const double closed = spectralRadius(s.plant.A - s.plant.B * K);
    for (MsMethod method : {MsMethod::kKrylov, MsMethod::kDense}) {
      const MeanSquareResult r =
          meanSquareStability(nominalModes(model, s.age_chain), s.age_chain, method);
      EXPECT_NEAR(r.radius, closed * closed, 1e-9) << toString(method);
    }
  }
  const ExtendedModel derived(s.plant, fast, s.m, Formulation::kDerived, "derived");
  EXPECT_GT(meanSquareStability(nominalModes(derived, s.age_chain), s.age_chain).radius, 0.8);
}

TEST(ExtendedModel, BadInputIsRefusedWithClearErrors) {
  const Scenario s = loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
  PlantMatrices bad = s.plant;
  bad.A = Eigen::MatrixXd::Ones(2, 3);
  try {
    ExtendedModel(bad, s.K, 3, Formulation::kDerived, "scn");
    FAIL() << "non-square A accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "scn.plant.A");
    EXPECT_NE(std::string(e.what()).find("square"), std::string::npos);
  }
  EXPECT_THROW(ExtendedModel(s.plant, Eigen::MatrixXd::Ones(2, 2), 3, Formulation::kDerived, "scn"),
               ConfigError);
  EXPECT_THROW(ExtendedModel(s.plant, s.K, 0, Formulation::kDerived, "scn"), ConfigError);
  const ExtendedModel model(s.plant, s.K, 3, Formulation::kDerived, "scn");
  EXPECT_THROW(model.nominal(4), ConfigError);
  EXPECT_THROW(model.nominal(-1), ConfigError);
  EXPECT_THROW(model.Fhat(Eigen::MatrixXd::Ones(3, 3)), ConfigError);
  EXPECT_THROW(parseFormulation("printed", "--formulation"), ConfigError);
  for (Formulation f : {Formulation::kDerived, Formulation::kPaper, Formulation::kConsistent})
    EXPECT_EQ(parseFormulation(toString(f), "--formulation"), f);
  EXPECT_EQ(simulatedFormulation(Formulation::kPaper), Formulation::kDerived);
  EXPECT_EQ(simulatedFormulation(Formulation::kConsistent), Formulation::kConsistent);
}

}  // namespace
}  // namespace ncs
