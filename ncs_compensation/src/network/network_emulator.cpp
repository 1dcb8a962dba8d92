#include "ncs_compensation/network/network_emulator.h"

#include <algorithm>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/stamp_check.h"

namespace ncs {
namespace {

// One generator per mechanism: the index is part of the reproducibility contract (changing it
// changes every seeded run).
enum RngStream : uint64_t {
  kDelayRng = 0,
  kJitterRng = 1,
  kLossRng = 2,
  kReorderRng = 3,
  kDuplicateRng = 4
};

}  // namespace

uint64_t EmulatorCounters::lost() const {
  return lost_bernoulli + lost_burst + lost_trace + lost_trace_end + rejected;
}

uint64_t EmulatorCounters::inFlight() const {
  return arrived + duplicated - lost() - released;
}

NetworkEmulator::NetworkEmulator(EmulatorOptions options, std::vector<TraceRecord> trace)
    : options_(std::move(options)),
      trace_(std::move(trace)),
      delay_rng_(rngFor(options_.seed, kDelayRng)),
      jitter_rng_(rngFor(options_.seed, kJitterRng)),
      loss_rng_(rngFor(options_.seed, kLossRng)),
      reorder_rng_(rngFor(options_.seed, kReorderRng)),
      duplicate_rng_(rngFor(options_.seed, kDuplicateRng)) {
  validateEmulatorOptions(options_,
                          [](const std::string& key) { return "EmulatorOptions." + key; });
  const DelayOptions& d = options_.delay;
  if (d.model == DelayModelKind::kTrace) validateTrace(trace_, "delay trace " + d.file);
  if (d.model == DelayModelKind::kMarkov) stationary_ = d.chain.stationary();
  if (d.model == DelayModelKind::kAge) {
    age_ = std::make_unique<AgeSchedule>(d.chain, d.initial_index, options_.seed, d.first_k,
                                         options_.sampling_period_s, options_.actuator_phase);
    if (d.switch_chain.size() > 0) age_->scheduleSwitch(d.switch_at_k, d.switch_chain);
  }
}

std::vector<int64_t> NetworkEmulator::drawnAges() const {
  return age_ ? age_->drawnAges() : std::vector<int64_t>{};
}

NetworkEmulator::DelayDraw NetworkEmulator::drawDelay() {
  const DelayOptions& d = options_.delay;
  DelayDraw draw;
  switch (d.model) {
    case DelayModelKind::kNone:
    case DelayModelKind::kAge:
      break;
    case DelayModelKind::kConstant:
      draw.delay_s = d.delay_s;
      break;
    case DelayModelKind::kIidTable:
      draw.state = MarkovChain::sampleIndex(d.probabilities, delay_rng_);
      draw.delay_s = d.delays_s[static_cast<size_t>(draw.state)];
      break;
    case DelayModelKind::kMarkov: {
      markov_index_ = markov_index_ < 0 ? (d.initial_index >= 0
                                               ? d.initial_index
                                               : MarkovChain::sampleIndex(stationary_, delay_rng_))
                                        : d.chain.sampleNextIndex(markov_index_, delay_rng_);
      draw.state = markov_index_;
      // Drawn even when jitter_s = 0 so that the jitter stream stays aligned with the packets.
      const double jitter = d.jitter_s * jitter_rng_.uniform();
      draw.delay_s =
          d.states_periods[static_cast<size_t>(markov_index_)] * options_.sampling_period_s +
          jitter;
      break;
    }
    case DelayModelKind::kTrace: {
      if (trace_position_ >= trace_.size()) {
        if (d.at_end == TraceAtEnd::kError) {
          ++counters_.trace_exhausted;
          draw.drop = decision::kTraceExhausted;
          return draw;
        }
        trace_position_ = 0;
        ++counters_.trace_wraps;
      }
      if (counters_.trace_wraps > 0) ++counters_.trace_exhausted;
      draw.state = static_cast<int>(trace_position_);
      const TraceRecord& record = trace_[trace_position_++];
      draw.delay_s = record.delay_s;
      if (record.lost) draw.drop = decision::kLostTrace;
      break;
    }
  }
  return draw;
}

int NetworkEmulator::stepLossState() {
  const LossOptions& l = options_.loss;
  if (l.model != LossModelKind::kGilbertElliott) return -1;
  if (loss_state_ < 0) {
    loss_state_ = 0;  // a run starts in the good state
  } else {
    const double u = loss_rng_.uniform();
    loss_state_ = loss_state_ == 0 ? (u < l.p_good_to_bad ? 1 : 0) : (u < l.p_bad_to_good ? 0 : 1);
  }
  return loss_state_;
}

const char* NetworkEmulator::drawLoss(int loss_state) {
  const LossOptions& l = options_.loss;
  switch (l.model) {
    case LossModelKind::kNone:
      return nullptr;
    case LossModelKind::kBernoulli:
      return loss_rng_.uniform() < l.probability ? decision::kLostBernoulli : nullptr;
    case LossModelKind::kGilbertElliott: {
      const double p = loss_state == 1 ? l.loss_in_bad : l.loss_in_good;
      return loss_rng_.uniform() < p ? decision::kLostBurst : nullptr;
    }
  }
  return nullptr;
}

EmulatorEvent NetworkEmulator::drop(EmulatorEvent event, const char* why) {
  const std::string d = why;
  if (d == decision::kLostBernoulli)
    ++counters_.lost_bernoulli;
  else if (d == decision::kLostBurst)
    ++counters_.lost_burst;
  else if (d == decision::kLostTrace)
    ++counters_.lost_trace;
  else if (d == decision::kTraceExhausted)
    ++counters_.lost_trace_end;
  else
    ++counters_.rejected;
  event.handle = 0;
  event.decision = d;
  event.intended_delay_s = NAN;
  event.t_out_s = NAN;
  return event;
}

void NetworkEmulator::schedule(EmulatorEvent& event, double t_out_s, double delay_s) {
  event.handle = next_handle_++;
  event.t_out_s = t_out_s;
  // Kept as drawn rather than t_out − t_in, which loses digits on a clock counting since boot:
  // a recorded trace must replay the same delays.
  event.intended_delay_s = delay_s;
  pending_.emplace(std::make_pair(t_out_s, event.handle), event);
}

std::vector<EmulatorEvent> NetworkEmulator::scheduleCopies(EmulatorEvent event, double t_out_s,
                                                           double delay_s, double u_duplicate) {
  ++counters_.forwarded;
  schedule(event, t_out_s, delay_s);
  std::vector<EmulatorEvent> events{event};
  if (u_duplicate < options_.duplication.probability) {
    EmulatorEvent copy = event;
    copy.decision = decision::kDuplicate;
    const double extra = options_.duplication.extra_delay_s;
    schedule(copy, t_out_s + extra, delay_s + extra);
    ++counters_.duplicated;
    events.push_back(copy);
  }
  return events;
}

std::vector<EmulatorEvent> NetworkEmulator::onArrival(const ArrivingPacket& packet) {
  ++counters_.arrived;
  EmulatorEvent event;
  event.stream = options_.stream;
  event.session = packet.session;
  event.sequence = packet.sequence;
  event.source_k = packet.source_k;
  event.t_in_s = packet.t_in_s;
  if (!std::isfinite(packet.t_in_s)) return {drop(event, decision::kRejected)};
  // Drawn for every arrival, whatever becomes of it, so one mechanism never shifts another's draws.
  const double u_reorder = reorder_rng_.uniform();
  const double u_duplicate = duplicate_rng_.uniform();
  if (age_) return arriveAgeModel(packet, event, u_duplicate);

  const DelayDraw draw = drawDelay();
  const int loss_state = stepLossState();
  const char* lost = drawLoss(loss_state);
  event.loss_state = loss_state;
  event.state = draw.state >= 0 ? draw.state : loss_state;
  if (draw.drop) return {drop(event, draw.drop)};
  if (lost) return {drop(event, lost)};

  double delay = draw.delay_s;
  event.decision = decision::kForward;
  if (u_reorder < options_.reordering.probability) {
    delay += options_.reordering.extra_delay_s;
    event.decision = decision::kReordered;
    ++counters_.reordered;
  }
  return scheduleCopies(event, packet.t_in_s + delay, delay, u_duplicate);
}

std::vector<EmulatorEvent> NetworkEmulator::arriveAgeModel(const ArrivingPacket& packet,
                                                           EmulatorEvent event,
                                                           double u_duplicate) {
  if (!std::isfinite(packet.sample_stamp_s)) return {drop(event, decision::kRejected)};
  // t_s sets the release: a stamp ahead of the arrival by more than the hosts' clocks can
  // disagree (stamp_check.h) would hold the packet for ever.
  if (packet.sample_stamp_s > packet.t_in_s + StampLimits().max_lead_s)
    return {drop(event, decision::kRejected)};
  // The schedule draws one age per sample up to s: an index far ahead (a corrupt or foreign
  // packet) would make it draw for ever.
  const int64_t reference = largest_source_ ? *largest_source_ : options_.delay.first_k;
  if (packet.source_k > reference + kMaxSourceJump) return {drop(event, decision::kRejected)};
  largest_source_ = std::max(reference, packet.source_k);

  const AgePlan plan = age_->plan(packet.source_k, packet.sample_stamp_s);
  event.state = static_cast<int>(plan.applied_age);
  event.target_k = plan.target_k;
  double t_out = plan.release_s;
  event.decision = decision::kForward;
  if (plan.superseded) {
    event.decision = decision::kSuperseded;
    ++counters_.superseded;
  }
  if (packet.t_in_s > t_out) {
    t_out = packet.t_in_s;
    if (!plan.superseded) {
      event.decision = decision::kLate;
      ++counters_.late;
    }
  }
  return scheduleCopies(event, t_out, t_out - packet.t_in_s, u_duplicate);
}

std::vector<EmulatorEvent> NetworkEmulator::popDue(double now_s) {
  std::vector<EmulatorEvent> due;
  while (!pending_.empty() && pending_.begin()->first.first <= now_s) {
    due.push_back(std::move(pending_.begin()->second));
    pending_.erase(pending_.begin());
    ++counters_.released;
  }
  return due;
}

std::optional<double> NetworkEmulator::nextDue() const {
  if (pending_.empty()) return std::nullopt;
  return pending_.begin()->first.first;
}

}  // namespace ncs
