// Proves Z(k+1) = Π(r_k) Z(k) against a direct simulation of the compensated loop (simulateLoop,
// Predictor, PlantModel), and shows where the paper's printed matrices fail that simulation.
#include <gtest/gtest.h>

#include <algorithm>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/loop/loop_simulator.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/extended_model.h"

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

  /// Z(k) from the simulation: X(k) and the controller's own X̂(k|k−i) (Predictor::predict).
  Eigen::VectorXd z(int64_t k, int m) const {
    std::vector<Eigen::VectorXd> predictions;
    for (int i = 1; i <= m; ++i)
      predictions.push_back(predictor.predict(k - i, x(k - i), setpoint).x.col(i));
    return extendedState(x(k), predictions);
  }
};

Loop makeLoop(const PlantMatrices& pm, const UncertaintyOptions& uo, const Eigen::MatrixXd& K,
              int m, std::vector<int64_t> ages, int64_t steps, Rng& rng) {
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
  loop.result = simulateLoop(Variant::kCompensated, loop.plant, loop.predictor, loop.setpoint,
                             loop.ages, loop.options);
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
}

}  // namespace
}  // namespace ncs
