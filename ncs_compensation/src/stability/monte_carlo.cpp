#include "ncs_compensation/stability/monte_carlo.h"

#include <algorithm>
#include <cmath>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/rng.h"

namespace ncs {

MonteCarloResult monteCarloMeanSquare(const ExtendedModel& model, const Uncertainty& uncertainty,
                                      const MarkovChain& chain, const MonteCarloOptions& o) {
  if (o.paths < 1) throw ConfigError("--mc-paths", std::to_string(o.paths), "must be >= 1");
  if (o.steps < 1) throw ConfigError("--mc-steps", std::to_string(o.steps), "must be >= 1");
  const int N = model.extendedSize(), s = chain.size();
  // F(k) depends on k only, so Π(r, F(k)) is tabulated once for all paths.
  std::vector<Eigen::MatrixXd> table(static_cast<size_t>(o.steps * s));
  for (int64_t k = 0; k < o.steps; ++k) {
    const Eigen::MatrixXd F = uncertainty.at(k);
    for (int i = 0; i < s; ++i)
      table[static_cast<size_t>(k * s + i)] = model.Pi(chain.states()[static_cast<size_t>(i)], F);
  }
  const std::vector<int64_t> marks = {std::max<int64_t>(1, o.steps / 4),
                                      std::max<int64_t>(1, o.steps / 2),
                                      std::max<int64_t>(1, 3 * o.steps / 4), o.steps};
  std::vector<double> sums(marks.size(), 0.0);
  MonteCarloResult out;
  out.paths = o.paths;
  out.steps = o.steps;
  out.seed = o.seed;
  const Eigen::VectorXd stationary = chain.stationary();
  const Eigen::VectorXd z0 = Eigen::VectorXd::Constant(N, 1.0 / std::sqrt(static_cast<double>(N)));
  for (int64_t p = 0; p < o.paths; ++p) {
    Rng rng = rngFor(o.seed, static_cast<uint64_t>(p));
    int index = o.initial_index >= 0 ? o.initial_index : MarkovChain::sampleIndex(stationary, rng);
    Eigen::VectorXd z = z0;
    for (int64_t k = 0; k < o.steps; ++k) {
      z = table[static_cast<size_t>(k * s + index)] * z;
      index = chain.sampleNextIndex(index, rng);
      for (size_t c = 0; c < marks.size(); ++c)
        if (k + 1 == marks[c]) sums[c] += z.squaredNorm();
    }
    out.final_max_sq = std::max(out.final_max_sq, z.squaredNorm());
  }
  for (size_t c = 0; c < marks.size(); ++c)
    out.checkpoints.push_back({marks[c], sums[c] / static_cast<double>(o.paths)});
  out.final_mean_sq = out.checkpoints.back().second;
  return out;
}

}  // namespace ncs
