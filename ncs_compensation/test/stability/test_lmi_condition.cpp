// LMI (18): the SDP's assembly, known answers (scalar S-procedure, nominal = exact MS test), the
// meaning of a certificate (robust Lyapunov decrease), the paper's printed certificate, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/rng.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/stability/lmi_condition.h"
#include "ncs_compensation/stability/lmi_reference.h"
#include "ncs_compensation/stability/lmi_robustness.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {
namespace {

Scenario paper() {
  return loadScenario(NCS_CONFIG_DIR "/paper_scenario.yaml");
}

LmiData paperData(double gamma, Formulation f = Formulation::kDerived) {
  const Scenario s = paper();
  return makeLmiData(ExtendedModel(scaleUncertainty(s.plant, gamma), s.K, s.m, f, "paper"),
                     s.age_chain);
}

Eigen::MatrixXd randomMatrix(int rows, int cols, Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = rng.uniform(-1.0, 1.0);
  return m;
}

/// Verdict options that always solve the SDP (no exactLmiVerdict() shortcut), in form @p f.
LmiVerdictOptions sdpOnly(LmiForm f = LmiForm::kReduced) {
  LmiVerdictOptions o;
  o.form = f;
  o.exact_when_decidable = false;
  return o;
}

/// One mode, x+ = (a + d f e) x with |f| ≤ 1: (18) reduces to the S-procedure, which is lossless
/// for one scalar uncertainty: feasible iff |a| + |d e| < 1.
LmiData scalarData(double a, double d, double e) {
  LmiData data;
  data.states = {1};
  data.P = Eigen::MatrixXd::Ones(1, 1);
  data.nominal = {Eigen::MatrixXd::Constant(1, 1, a)};
  data.output = {Eigen::MatrixXd::Constant(1, 1, e)};
  data.Dhat = Eigen::MatrixXd::Constant(1, 1, d);
  return data;
}

/// Dense value of block b of F(y) = Σ y_v A_v − C.
Eigen::MatrixXd evaluateBlock(const SdpProblem& p, int b, const Eigen::VectorXd& y) {
  const int n = p.blocks[static_cast<size_t>(b)].size;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  auto put = [&](const SdpEntry& e, double scale) {
    if (e.block != b) return;
    F(e.i, e.j) += scale * e.value;
    if (e.i != e.j) F(e.j, e.i) += scale * e.value;
  };
  for (int v = 0; v < p.variables(); ++v)
    for (const SdpEntry& e : p.A[static_cast<size_t>(v)]) put(e, y(v));
  for (const SdpEntry& e : p.C) put(e, -1.0);
  return F;
}

TEST(LmiCondition, SdpBlocksAreTIMinusMiAtAnyPoint) {
  const LmiData d = paperData(1.0);
  const SdpProblem p = buildMarginSdp(d);
  p.validate();
  Rng rng(4);
  Eigen::VectorXd y(p.variables());
  for (int v = 0; v < p.variables(); ++v) y(v) = rng.uniform(-1.0, 1.0);
  double t = 0.0;
  const Certificate c = decodeMarginPoint(d, y, &t);
  double trace = 0.0;
  for (const auto& P : c.P) trace += P.trace();
  EXPECT_NEAR(trace, 1.0, 1e-12);  // the eliminated entry carries the normalization
  for (int i = 0; i < d.modes(); ++i) {
    const Eigen::MatrixXd expected = t * Eigen::MatrixXd::Identity(d.blockSize(), d.blockSize()) -
                                     lmiMatrix(d, i, c.P, c.epsilon(i));
    EXPECT_LT((evaluateBlock(p, i, y) - expected).cwiseAbs().maxCoeff(), 1e-12) << "mode " << i;
    EXPECT_LT(
        (evaluateBlock(p, d.modes() + i, y) - c.P[static_cast<size_t>(i)]).cwiseAbs().maxCoeff(),
        1e-12);
  }
  EXPECT_LT((evaluateBlock(p, 2 * d.modes(), y).diagonal() - c.epsilon).norm(), 1e-15);
}

TEST(LmiCondition, ScalarCaseMatchesTheSProcedureAnswer) {
  EXPECT_EQ(solveLmiMargin(scalarData(0.5, 0.4, 1.0), SdpSettings{}).status, LmiVerdict::kFeasible);
  EXPECT_EQ(solveLmiMargin(scalarData(-0.5, 1.0, 0.45), SdpSettings{}).status,
            LmiVerdict::kFeasible);
  EXPECT_EQ(solveLmiMargin(scalarData(0.5, 0.6, 1.0), SdpSettings{}).status,
            LmiVerdict::kInfeasible);
  // Scaling d and e by γ: |a| + γ²|de| < 1, so γ* = sqrt((1 − |a|)/|de|).
  RobustnessOptions options;
  options.relative_tol = 1e-4;
  const RobustnessResult r = robustnessMargin(
      [](double g) { return scalarData(0.5, 0.4 * g, 1.0 * g); }, SdpSettings{}, options);
  const double expected = std::sqrt(0.5 / 0.4);
  EXPECT_TRUE(r.nominal_feasible);
  EXPECT_FALSE(r.capped);
  EXPECT_LE(r.gamma, expected);
  EXPECT_NEAR(r.gamma, expected, 2e-3);
  EXPECT_GT(r.gamma_infeasible, r.gamma);
}

TEST(LmiCondition, NominalLmiIsFeasibleExactlyWhenTheJumpSystemIsMeanSquareStable) {
  // With no uncertainty (18) is the coupled Lyapunov inequality, necessary and sufficient for
  // mean-square stability of a Markov jump system: it must agree with ρ(T) < 1.
  Rng rng(11);
  Eigen::MatrixXd P(2, 2);
  P << 0.3, 0.7, 0.6, 0.4;
  const MarkovChain chain({1, 2}, P, "test");
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<Eigen::MatrixXd> modes = {randomMatrix(2, 2, rng), randomMatrix(2, 2, rng)};
    const double radius = meanSquareStability(modes, chain).radius;
    for (double target : {0.8, 1.25}) {
      const double c = std::sqrt(target / radius);  // ρ(T) scales with the square of Π
      LmiData d;
      d.states = {1, 2};
      d.P = P;
      d.nominal = {c * modes[0], c * modes[1]};
      d.output = {Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 2)};
      d.Dhat = Eigen::MatrixXd::Zero(2, 1);
      EXPECT_NEAR(meanSquareStability(d.nominal, chain).radius, target, 1e-9);
      EXPECT_EQ(solveLmiMargin(d, SdpSettings{}, sdpOnly()).status,
                target < 1.0 ? LmiVerdict::kFeasible : LmiVerdict::kInfeasible)
          << "trial " << trial << " target " << target;
    }
  }
}

TEST(LmiCondition, CompactFormGivesTheVerdictOfTheReferenceForm) {
  // Both SDPs decide the same robust decrease (lmi_compact.h): same verdict at every γ, and the
  // compact point, mapped to P_i = S_i⁻¹, ε_i = 1/λ_i, satisfies (18) itself.
  const LmiVerdictOptions reference = sdpOnly(LmiForm::kReference);
  const LmiVerdictOptions compact_form = sdpOnly(LmiForm::kCompact);
  for (Formulation f : {Formulation::kDerived, Formulation::kPaper, Formulation::kConsistent}) {
    for (double gamma : {0.0, 0.3, 0.6, 0.7, 0.718, 0.73, 1.0}) {
      const LmiData d = paperData(gamma, f);
      const LmiSolution compact = solveLmiMargin(d, SdpSettings{}, compact_form);
      const LmiSolution full = solveLmiMargin(d, SdpSettings{}, reference);
      EXPECT_EQ(compact.status, full.status) << toString(f) << " gamma " << gamma;
      if (compact.status == LmiVerdict::kFeasible) {
        EXPECT_TRUE(compact.check.satisfied) << toString(f) << " gamma " << gamma;
      }
    }
  }
  // Random modes and chains without uncertainty: both equal the exact mean-square verdict.
  Rng rng(3);
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::MatrixXd P(3, 3);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) P(i, j) = rng.uniform(0.0, 1.0);
      P.row(i) /= P.row(i).sum();
    }
    const MarkovChain chain({1, 2, 3}, P, "test");
    std::vector<Eigen::MatrixXd> modes = {randomMatrix(3, 3, rng), randomMatrix(3, 3, rng),
                                          randomMatrix(3, 3, rng)};
    const double c = std::sqrt((trial % 2 ? 1.2 : 0.85) / meanSquareStability(modes, chain).radius);
    LmiData d;
    d.states = {1, 2, 3};
    d.P = P;
    for (const auto& M : modes) d.nominal.push_back(c * M);
    d.output.assign(3, 0.1 * randomMatrix(2, 3, rng));
    d.Dhat = Eigen::MatrixXd::Zero(3, 2);
    const LmiVerdict expected = trial % 2 ? LmiVerdict::kInfeasible : LmiVerdict::kFeasible;
    EXPECT_EQ(solveLmiMargin(d, SdpSettings{}, compact_form).status, expected) << "trial " << trial;
    EXPECT_EQ(solveLmiMargin(d, SdpSettings{}, reference).status, expected) << "trial " << trial;
  }
}

TEST(LmiCondition, CompactFormRobustnessMarginEqualsTheReference) {
  const Scenario s = paper();
  RobustnessOptions options;
  options.gamma_max = 4.0;
  options.verdict.form = LmiForm::kCompact;
  const RobustnessResult compact = robustnessMargin(s.plant, s.K, s.m, Formulation::kDerived,
                                                    s.age_chain, SdpSettings{}, options);
  options.verdict.form = LmiForm::kReference;
  const RobustnessResult full = robustnessMargin(s.plant, s.K, s.m, Formulation::kDerived,
                                                 s.age_chain, SdpSettings{}, options);
  EXPECT_NEAR(compact.gamma, full.gamma, 1e-3);
  EXPECT_NEAR(compact.gamma, 0.714, 1e-3);
}

TEST(LmiCondition, PaperPlantIsFeasibleWithSmallUncertaintyNotWithScaledUpUncertainty) {
  for (Formulation f : {Formulation::kDerived, Formulation::kPaper, Formulation::kConsistent}) {
    const LmiSolution nominal = solveLmiMargin(paperData(0.0, f), SdpSettings{}, sdpOnly());
    EXPECT_EQ(nominal.status, LmiVerdict::kFeasible) << toString(f);
    EXPECT_LT(nominal.margin, -1e-4);
    EXPECT_EQ(solveLmiMargin(paperData(0.5, f), SdpSettings{}).status, LmiVerdict::kFeasible)
        << toString(f);
    const LmiSolution big = solveLmiMargin(paperData(3.0, f), SdpSettings{});
    EXPECT_EQ(big.status, LmiVerdict::kInfeasible) << toString(f);
    EXPECT_NEAR(big.margin, 0.0, 1e-7);  // t* ≤ 0 always here: infeasible shows as t* = 0
    // The paper's own plant (γ = 1) is already beyond what (18) can certify.
    EXPECT_EQ(solveLmiMargin(paperData(1.0, f), SdpSettings{}).status, LmiVerdict::kInfeasible)
        << toString(f);
  }
}

TEST(LmiCondition, AFeasibleCertificateGivesARobustLyapunovDecrease) {
  const Scenario s = paper();
  const double gamma = 0.5;
  const ExtendedModel model(scaleUncertainty(s.plant, gamma), s.K, s.m, Formulation::kDerived, "p");
  const LmiData d = makeLmiData(model, s.age_chain);
  const LmiSolution sol = solveLmiMargin(d, SdpSettings{});
  ASSERT_EQ(sol.status, LmiVerdict::kFeasible);
  EXPECT_TRUE(checkCertificate(d, sol.certificate, "solution").satisfied);
  // (18) with P_i = S_i⁻¹ means Π_i(F)ᵀ (Σ_j P_ij S_j) Π_i(F) − S_i < 0 for every ‖F‖ ≤ 1.
  std::vector<Eigen::MatrixXd> S;
  for (const auto& P : sol.certificate.P) S.push_back(P.inverse());
  Rng rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::MatrixXd F = randomMatrix(2, 2, rng);
    F /= std::max(1.0, Eigen::JacobiSVD<Eigen::MatrixXd>(F).singularValues()(0));
    for (int i = 0; i < d.modes(); ++i) {
      Eigen::MatrixXd Sbar = Eigen::MatrixXd::Zero(8, 8);
      for (int j = 0; j < d.modes(); ++j) Sbar += d.P(i, j) * S[static_cast<size_t>(j)];
      const Eigen::MatrixXd Pi = model.Pi(d.states[static_cast<size_t>(i)], F);
      const Eigen::MatrixXd decrease = Pi.transpose() * Sbar * Pi - S[static_cast<size_t>(i)];
      EXPECT_LT(
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (decrease + decrease.transpose()))
              .eigenvalues()
              .maxCoeff(),
          0.0);
    }
  }
  // Homogeneity: any positive multiple is a certificate too.
  Certificate scaled = sol.certificate;
  for (auto& P : scaled.P) P *= 250.0;
  scaled.epsilon *= 250.0;
  EXPECT_TRUE(checkCertificate(d, scaled, "scaled").satisfied);
}

TEST(LmiCondition, ThePapersPrintedCertificateDoesNotSatisfyEighteen) {
  const Certificate c =
      readCertificate(YamlReader::fromFile(NCS_CONFIG_DIR "/paper_certificate.yaml"));
  ASSERT_EQ(c.states, (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(c.P[0](2, 3), -51.1510);
  EXPECT_DOUBLE_EQ(c.P[2](7, 7), 186.2531);
  EXPECT_DOUBLE_EQ(c.epsilon(1), 0.0776);
  for (Formulation f : {Formulation::kDerived, Formulation::kPaper}) {
    const LmiData d = paperData(1.0, f);
    const CertificateCheck check = checkCertificate(d, c, "paper_certificate.yaml", true);
    EXPECT_FALSE(check.satisfied);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(check.asymmetry[static_cast<size_t>(i)], 0.0);           // symmetric as printed
      EXPECT_GT(check.min_eigenvalues_P[static_cast<size_t>(i)], 0.03);  // and positive definite
      EXPECT_GT(check.max_eigenvalues[static_cast<size_t>(i)], 0.25)
          << toString(f) << " mode " << i;
      // Not even the best ε_i rescues the printed P_i.
      EXPECT_GT(check.best_max_eigenvalues[static_cast<size_t>(i)], 1e-3)
          << toString(f) << " mode " << i;
      EXPECT_LE(check.best_max_eigenvalues[static_cast<size_t>(i)],
                check.max_eigenvalues[static_cast<size_t>(i)]);
    }
    // They do certify the nominal jump system: Π̄_iᵀ (Σ_j P_ij P_j⁻¹) Π̄_i − P_i⁻¹ < 0.
    for (int i = 0; i < 3; ++i) {
      Eigen::MatrixXd Sbar = Eigen::MatrixXd::Zero(8, 8);
      for (int j = 0; j < 3; ++j) Sbar += d.P(i, j) * c.P[static_cast<size_t>(j)].inverse();
      const Eigen::MatrixXd& Pi = d.nominal[static_cast<size_t>(i)];
      const Eigen::MatrixXd L = Pi.transpose() * Sbar * Pi - c.P[static_cast<size_t>(i)].inverse();
      EXPECT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (L + L.transpose()))
                    .eigenvalues()
                    .maxCoeff(),
                0.0);
    }
  }
}

TEST(LmiCondition, BadCertificatesAreRefusedNamingFileKeyAndRule) {
  const LmiData d = paperData(1.0);
  Certificate c = readCertificate(YamlReader::fromFile(NCS_CONFIG_DIR "/paper_certificate.yaml"));
  Certificate wrong_ages = c;
  wrong_ages.states = {1, 2, 4};
  EXPECT_THROW(checkCertificate(d, wrong_ages, "cert.yaml"), ConfigError);
  Certificate small = c;
  small.P[1] = Eigen::MatrixXd::Identity(6, 6);  // m = 2 sized
  try {
    checkCertificate(d, small, "cert.yaml");
    FAIL() << "6x6 P accepted for N = 8";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "cert.yaml.modes[1].P");
    EXPECT_NE(e.rule().find("N = n(m+1) = 8"), std::string::npos);
  }
  try {
    readCertificate(YamlReader::fromString(
        "modes:\n  - {age: 1, epsilon: 0.1, P: [[1, 2, 3], [4, 5, 6]]}\n", "c.yaml"));
    FAIL() << "non-square P accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos) << e.what();
    EXPECT_NE(e.rule().find("square"), std::string::npos);
  }
  EXPECT_THROW(readCertificate(YamlReader::fromString("P1: [[1]]\n", "c.yaml")), ConfigError);
  EXPECT_THROW(readCertificate(YamlReader::fromString("modes: []\n", "c.yaml")), ConfigError);
}

TEST(LmiCondition, TheExactTestDecidesEighteenWithoutUncertaintyOrForAnUnstableNominalLoop) {
  // No uncertainty reaching the loop (D^ = 0 or E^ = 0): (18) is the coupled Lyapunov
  // inequality, decided by ρ(T) without an SDP, and the SDP agrees.
  Rng rng(5);
  Eigen::MatrixXd P(2, 2);
  P << 0.5, 0.5, 0.2, 0.8;
  const MarkovChain chain({1, 2}, P, "test");
  for (int trial = 0; trial < 4; ++trial) {
    const std::vector<Eigen::MatrixXd> modes = {randomMatrix(3, 3, rng), randomMatrix(3, 3, rng)};
    const double radius = meanSquareStability(modes, chain).radius;
    for (double target : {0.85, 1.2}) {
      const double c = std::sqrt(target / radius);
      LmiData d;
      d.states = {1, 2};
      d.P = P;
      d.nominal = {c * modes[0], c * modes[1]};
      d.output = {randomMatrix(1, 3, rng), randomMatrix(1, 3, rng)};
      d.Dhat = randomMatrix(3, 1, rng);
      if (trial % 2) {
        d.Dhat.setZero();
      } else {
        for (Eigen::MatrixXd& E : d.output) E.setZero();
      }
      ASSERT_TRUE(uncertaintyFree(d));
      const LmiSolution exact = solveLmiMargin(d, SdpSettings{});
      const std::string at = "trial " + std::to_string(trial) + " target " + std::to_string(target);
      EXPECT_TRUE(exact.exact) << at;
      EXPECT_EQ(exact.variables, 0) << at;
      EXPECT_NEAR(exact.margin, target - 1.0, 1e-9) << at;
      EXPECT_EQ(exact.status, target < 1.0 ? LmiVerdict::kFeasible : LmiVerdict::kInfeasible) << at;
      EXPECT_EQ(solveLmiMargin(d, SdpSettings{}, sdpOnly()).status, exact.status) << at;
    }
  }
  // With uncertainty, ρ(T) ≥ 1 alone proves (18) infeasible; ρ(T) < 1 leaves it to the SDP.
  const LmiData unstable = scalarData(1.05, 0.1, 0.1);
  EXPECT_FALSE(uncertaintyFree(unstable));
  const LmiSolution u = solveLmiMargin(unstable, SdpSettings{});
  EXPECT_TRUE(u.exact);
  EXPECT_EQ(u.status, LmiVerdict::kInfeasible);
  EXPECT_EQ(solveLmiMargin(unstable, SdpSettings{}, sdpOnly()).status, LmiVerdict::kInfeasible);
  EXPECT_FALSE(exactLmiVerdict(scalarData(0.5, 0.4, 1.0)).has_value());
}

TEST(LmiCondition, RobustnessMarginOfAnUncertaintyThatDoesNotReachTheLoopIsTheLimit) {
  Scenario s = paper();
  s.plant.D.setZero();
  RobustnessOptions options;
  options.gamma_max = 8.0;
  const RobustnessResult exact = robustnessMargin(s.plant, s.K, s.m, Formulation::kDerived,
                                                  s.age_chain, SdpSettings{}, options);
  EXPECT_TRUE(exact.capped);
  EXPECT_EQ(exact.gamma, 8.0);
  EXPECT_EQ(exact.solves, 0);
  options.verdict = sdpOnly();
  const RobustnessResult sdp = robustnessMargin(s.plant, s.K, s.m, Formulation::kDerived,
                                                s.age_chain, SdpSettings{}, options);
  EXPECT_TRUE(sdp.capped);
  EXPECT_EQ(sdp.gamma, exact.gamma);
  EXPECT_GT(sdp.solves, 0);
}
}  // namespace
}  // namespace ncs
