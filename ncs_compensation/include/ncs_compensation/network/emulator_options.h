/**
 * @file emulator_options.h
 * @brief Options of the delay proxy's network emulator (docs/delay_proxy.md) and their YAML parser.
 *
 * config/delay_proxy.yaml is the parameter manual: every key with meaning, unit, range and default.
 * Included by network_emulator.h; the node converts its ROS parameters to YAML and calls
 * parseEmulatorOptions(), so file and parameters share one validation.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ncs_compensation/model/markov_chain.h"

namespace ncs {

class YamlReader;

/// Which channel of the loop a proxy sits on.
enum class Stream { kMeasurement, kControl };
/// "measurement", "control".
std::string toString(Stream stream);
/// Inverse of toString(); throws ConfigError naming @p where.
Stream parseStream(const std::string& text, const std::string& where);

/// Per-packet delay models.
enum class DelayModelKind { kNone, kConstant, kIidTable, kMarkov, kAge, kTrace };
/// "none", "constant", "iid", "markov", "age", "trace".
std::string toString(DelayModelKind kind);
/// Inverse of toString(); throws ConfigError naming @p where.
DelayModelKind parseDelayModelKind(const std::string& text, const std::string& where);

/// Loss models.
enum class LossModelKind { kNone, kBernoulli, kGilbertElliott };
/// "none", "bernoulli", "gilbert_elliott".
std::string toString(LossModelKind kind);
/// Inverse of toString(); throws ConfigError naming @p where.
LossModelKind parseLossModelKind(const std::string& text, const std::string& where);

/// What trace replay does when more packets arrive than the trace has records.
enum class TraceAtEnd {
  kError,  ///< drop every further packet (decision "trace_exhausted"), counted
  kWrap    ///< start again at the first record, counted
};

/// `delay:` — the per-packet delay model. Only the fields of the selected model are used.
struct DelayOptions {
  DelayModelKind model = DelayModelKind::kNone;
  // constant
  double delay_s = 0.0;  ///< seconds, ≥ 0
  // iid
  std::vector<double> delays_s;   ///< table of delays, seconds, each ≥ 0
  Eigen::VectorXd probabilities;  ///< one per delay, in [0, 1], sum 1
  // markov: chain over state indices 0..n−1; the delay of state i is states_periods[i]·T + jitter
  std::vector<double> states_periods;  ///< delay of each state in sampling periods, ≥ 0
  double jitter_s = 0.0;  ///< uniform [0, jitter_s) added to every delay, seconds, ≥ 0
  // markov and age
  MarkovChain chain;       ///< markov: states 0..n−1; age: the ages (paper's P^r, eq. 6)
  int initial_index = -1;  ///< index into chain.states() of the first state; −1 = stationary
  // age
  int64_t first_k = 0;  ///< sample index of the first drawn age (the run's −W)
  /// Scheduled switch: ages r_k for k ≥ switch_at_k are drawn from switch_chain (same states);
  /// switch_chain.size() == 0: no switch.
  int64_t switch_at_k = std::numeric_limits<int64_t>::max();
  MarkovChain switch_chain;
  // trace
  std::string file;                    ///< CSV (delay_s[, lost]) or bag of ProxyEvent (.bag)
  std::string topic = "proxy_events";  ///< topic of the ProxyEvent messages in a bag
  TraceAtEnd at_end = TraceAtEnd::kError;
};

/// `loss:` — Bernoulli or Gilbert–Elliott (two-state Markov) packet loss.
struct LossOptions {
  LossModelKind model = LossModelKind::kNone;
  double probability = 0.0;    ///< bernoulli: loss probability per packet, [0, 1]
  double p_good_to_bad = 0.0;  ///< gilbert_elliott: Pr{bad at next packet | good}, [0, 1]
  double p_bad_to_good =
      1.0;  ///< gilbert_elliott: Pr{good at next packet | bad}, [0, 1]; mean burst 1/p
  double loss_in_good = 0.0;  ///< gilbert_elliott: loss probability in the good state, [0, 1]
  double loss_in_bad = 1.0;   ///< gilbert_elliott: loss probability in the bad state, [0, 1]
};

/// `duplication:` — a second copy released extra_delay_s after the original.
struct DuplicationOptions {
  double probability = 0.0;    ///< per delivered packet, [0, 1]
  double extra_delay_s = 0.0;  ///< seconds after the original's release, ≥ 0
};

/// `reordering:` — the packet is held back by extra_delay_s so later packets overtake it.
struct ReorderingOptions {
  double probability = 0.0;    ///< per delivered packet, [0, 1]
  double extra_delay_s = 0.0;  ///< seconds added to its delay, > 0 when probability > 0
};

/// Everything one proxy needs. Defaults are the in-class values; see config/delay_proxy.yaml.
struct EmulatorOptions {
  Stream stream = Stream::kMeasurement;
  uint64_t seed = 1;  ///< seeds every random mechanism (separate stream per mechanism)
  double sampling_period_s =
      0.5;                      ///< T > 0, seconds (markov states and the age model are in periods)
  double actuator_phase = 0.5;  ///< θ in (0, 1): the actuator ticks at t_k + θT (age model)
  DelayOptions delay;
  LossOptions loss;
  DuplicationOptions duplication;
  ReorderingOptions reordering;
};

/// Maps a key path such as "delay.jitter_s" to the location named in errors.
using WhereFunction = std::function<std::string(const std::string& key)>;

/**
 * @brief Parses and validates the options from a YAML mapping (a file, or the node's ROS
 *        parameters converted to YAML). Unknown keys, and keys of another model than the selected
 *        one, are refused.
 * @throws ConfigError naming r.where(key), the value and the rule
 */
EmulatorOptions parseEmulatorOptions(const YamlReader& r);

/**
 * @brief Checks options built in code (also run by parseEmulatorOptions and NetworkEmulator).
 * @throws ConfigError naming where(key path), the value and the rule
 */
void validateEmulatorOptions(const EmulatorOptions& options, const WhereFunction& where);

}  // namespace ncs
