#include "ncs_compensation/ros/bag/delay_trace_bag.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cmath>

#include "ncs_compensation/ProxyEvent.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {
namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool isDropDecision(const std::string& decision) {
  return decision.rfind("lost_", 0) == 0 || decision == "trace_exhausted" || decision == "rejected";
}

struct Entry {
  double t_in_s;
  TraceRecord record;
};

}  // namespace

std::vector<TraceRecord> loadDelayTraceBag(const std::string& path, const std::string& topic) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw ConfigError(path, "(file)", std::string("cannot be read as a bag: ") + e.what());
  }
  const std::string where = path + " topic " + topic;
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  if (view.size() == 0) {
    std::string topics;
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      topics += (topics.empty() ? "" : ", ") + c->topic;
    }
    throw ConfigError(where, "(no messages)",
                      "the bag has no ProxyEvent messages on this topic; its topics: " +
                          (topics.empty() ? std::string("none") : topics));
  }
  std::vector<Entry> entries;
  std::string stream;
  size_t index = 0;
  for (const rosbag::MessageInstance& m : view) {
    const std::string at = where + " message " + std::to_string(index++);
    // instantiate() compares MD5 sums only: any type with ProxyEvent's fields is accepted.
    const ncs_compensation::ProxyEvent::ConstPtr event =
        m.instantiate<ncs_compensation::ProxyEvent>();
    if (!event) {
      throw ConfigError(at, m.getDataType(),
                        "must be ncs_compensation/ProxyEvent or a type with the same fields");
    }
    if (stream.empty()) stream = event->stream;
    if (event->stream != stream) {
      throw ConfigError(at, "stream '" + event->stream + "'",
                        "every event of a trace must be of one stream (first was '" + stream +
                            "'); record each proxy on its own topic");
    }
    if (event->decision == "duplicate") continue;
    Entry entry{event->t_in.toSec(), TraceRecord{}};
    if (isDropDecision(event->decision)) {
      entry.record.lost = true;
    } else if (!std::isfinite(event->intended_delay_s) || event->intended_delay_s < 0.0) {
      throw ConfigError(
          at + " intended_delay_s", formatDouble(event->intended_delay_s),
          "a delivered packet (decision '" + event->decision + "') needs a finite delay >= 0");
    } else {
      entry.record.delay_s = event->intended_delay_s;
    }
    entries.push_back(entry);
  }
  // The node may publish an event at release rather than at arrival: restore arrival order.
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.t_in_s < b.t_in_s; });
  std::vector<TraceRecord> trace;
  trace.reserve(entries.size());
  for (const Entry& e : entries) trace.push_back(e.record);
  if (trace.empty())
    throw ConfigError(where, "(only duplicates)", "a delay trace needs at least one packet");
  return trace;
}

std::vector<TraceRecord> loadDelayTrace(const DelayOptions& delay) {
  if (delay.model != DelayModelKind::kTrace) return {};
  return endsWith(delay.file, ".bag") ? loadDelayTraceBag(delay.file, delay.topic)
                                      : loadDelayTraceCsv(delay.file);
}

}  // namespace ncs
