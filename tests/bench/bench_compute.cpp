// Google Benchmark (prints, asserts nothing): controller compute per measurement
// (Predictor::predict, eq. 7/8) and actuator work per tick (ActuatorBuffer::accept + apply, eq. 9)
// vs the state size n ∈ {2, 8, 20} and the horizon H = m ∈ {3, 10, 50}; q = p = 1 as in the paper.
// actuatorWorstAge: one tick (accept + apply) at the worst age r = H, the compensated mode against
// the consistent one (docs/consistent.md: r products by the n×n A), n ∈ {2, 4, 8, 12, 20} ×
// H ∈ {3, 10, 25, 50}. estimatorStep: one sample of the sensor's steady-state Kalman filter
// (SampleEstimator::sample: predict with u(k−1), update with y(k), the NIS window) for
// (n, p) ∈ {(2, 1), (4, 2), (6, 3), (12, 6)}, q = 1 (issue 26: target ≤ 5 µs for n = 6, p = 3).
//   bench_compute [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "ncs_compensation/estimation/sample_estimator.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/model/predictor.h"
#include "ncs_compensation/model/setpoint_schedule.h"

namespace {

// A stable random plant: A scaled to spectral radius < 1 so the prediction stays finite.
ncs::Predictor makePredictor(int n, int m) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  A *= 0.9 / std::max(1.0, A.eigenvalues().cwiseAbs().maxCoeff());
  ncs::PredictorOptions o;
  o.A = A;
  o.B = Eigen::MatrixXd::Random(n, 1);
  o.K = Eigen::MatrixXd::Random(1, n) * 0.1;
  o.N = Eigen::MatrixXd::Ones(1, 1);
  o.horizon = m;
  return ncs::Predictor(o, "bench_compute");
}

void predict(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const ncs::Predictor predictor = makePredictor(n, m);
  const ncs::SetpointSchedule h = ncs::SetpointSchedule::squareWave(1.0, 1000000);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(n);
  int64_t s = 0;
  for (auto _ : state) {
    ncs::Prediction p = predictor.predict(s++, x, h);
    benchmark::DoNotOptimize(p.u.data());
  }
}

void actuatorTick(benchmark::State& state) {
  const int m = static_cast<int>(state.range(1));
  ncs::ActuatorBuffer buffer(1, m, ncs::ActuatorMode::kCompensated);
  ncs::ControlPacket packet;
  packet.u = Eigen::MatrixXd::Random(1, m + 1);
  int64_t k = 1;
  for (auto _ : state) {
    // One packet per tick, one sample old: the steady state of the loop.
    packet.source_k = k - 1;
    packet.sequence = static_cast<uint64_t>(k);
    ncs::AcceptResult r = buffer.accept(packet, k);
    ncs::AppliedControl a = buffer.apply(k++);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(a.u.data());
  }
}

/// mode 0: compensated, 1: consistent. Every tick a packet computed H samples ago arrives, so the
/// age applied stays r = H and the consistent mode sums H terms over known applied inputs.
void actuatorWorstAge(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int H = static_cast<int>(state.range(1));
  const bool consistent = state.range(2) == 1;
  const ncs::Predictor predictor = makePredictor(n, H);
  const ncs::PredictorOptions& o = predictor.options();
  ncs::ActuatorBuffer buffer(
      1, H, consistent ? ncs::ActuatorMode::kConsistent : ncs::ActuatorMode::kCompensated,
      ncs::ConsistentModel{o.A, o.B, o.K});
  ncs::ControlPacket packet;
  packet.u = Eigen::MatrixXd::Random(1, H + 1);
  int64_t k = H;
  // H + 1 ticks before timing so the history holds every input the sum needs.
  auto tick = [&] {
    packet.source_k = k - H;
    packet.sequence = static_cast<uint64_t>(k);
    ncs::AcceptResult r = buffer.accept(packet, k);
    ncs::AppliedControl a = buffer.apply(k++);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(a.u.data());
  };
  for (int i = 0; i <= H; ++i) tick();
  for (auto _ : state) tick();
  state.counters["unknown_inputs"] = static_cast<double>(buffer.counters().unknown_inputs);
}

void estimatorStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int p = static_cast<int>(state.range(1));
  ncs::KalmanModel m;
  m.A = Eigen::MatrixXd::Random(n, n);
  m.A *= 0.9 / std::max(1.0, m.A.eigenvalues().cwiseAbs().maxCoeff());  // stable: detectable
  m.B = Eigen::MatrixXd::Random(n, 1);
  m.C = Eigen::MatrixXd::Identity(p, n);
  m.W = 1e-4 * Eigen::MatrixXd::Identity(n, n);
  m.V = 1e-4 * Eigen::MatrixXd::Identity(p, p);
  ncs::SampleEstimator estimator(m, 100, "bench_compute", "nis_window");
  const Eigen::VectorXd u = Eigen::VectorXd::Random(1);
  const Eigen::VectorXd y = Eigen::VectorXd::Random(p);
  for (auto _ : state) {
    ncs::EstimatorSample s = estimator.sample(&u, &y);
    benchmark::DoNotOptimize(s.estimate->data());
  }
}

void estimatorSizes(benchmark::internal::Benchmark* b) {
  for (const auto& np : {std::pair<int, int>{2, 1}, {4, 2}, {6, 3}, {12, 6}})
    b->Args({np.first, np.second});
  b->ArgNames({"n", "p"})->Unit(benchmark::kMicrosecond);
}

void worstAgeSizes(benchmark::internal::Benchmark* b) {
  for (int mode : {0, 1}) {
    for (int n : {2, 4, 8, 12, 20}) {
      for (int H : {3, 10, 25, 50}) b->Args({n, H, mode});
    }
  }
  b->ArgNames({"n", "H", "consistent"})->Unit(benchmark::kMicrosecond);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {2, 8, 20}) {
    for (int m : {3, 10, 50}) b->Args({n, m});
  }
  b->ArgNames({"n", "m"})->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK(predict)->Apply(sizes);
BENCHMARK(actuatorTick)->Apply(sizes);
BENCHMARK(actuatorWorstAge)->Apply(worstAgeSizes);
BENCHMARK(estimatorStep)->Apply(estimatorSizes);
BENCHMARK_MAIN();
