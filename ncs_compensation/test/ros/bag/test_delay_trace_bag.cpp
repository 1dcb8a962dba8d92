// The bag side of trace replay: a recorded ProxyEvent topic read back as a delay trace.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>

#include <cmath>
#include <fstream>

#include "ncs_compensation/ProxyEvent.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/network/network_emulator.h"
#include "ncs_compensation/ros/bag/delay_trace_bag.h"

namespace ncs {
namespace {

using ncs_compensation::ProxyEvent;

ProxyEvent event(const std::string& stream, double t_in, const std::string& decision,
                 double delay) {
  ProxyEvent e;
  e.stream = stream;
  e.t_in = ros::Time(t_in);
  e.decision = decision;
  e.intended_delay_s = delay;
  if (std::isfinite(delay)) e.t_out = ros::Time(t_in + delay);
  return e;
}

std::string bagPath(const std::string& name) {
  return ::testing::TempDir() + name;
}

/// Writes @p events to @p topic, in the given (publication) order.
std::string writeBag(const std::string& name, const std::string& topic,
                     const std::vector<ProxyEvent>& events) {
  const std::string path = bagPath(name);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  double stamp = 1.0;
  for (const auto& e : events) bag.write(topic, ros::Time(stamp += 0.01), e);
  bag.write("/other/proxy_events", ros::Time(stamp + 1.0), event("control", 5.0, "forward", 9.0));
  bag.close();
  return path;
}

TEST(DelayTraceBag, ReadsARecordedProxyBackInArrivalOrder) {
  // Published at release: packet 11 (delay 0.05) is released before packet 10 (delay 0.3).
  const std::string path = writeBag(
      "trace_ok.bag", "/proxy_meas/events",
      {event("measurement", 11.0, "forward", 0.05), event("measurement", 10.0, "reordered", 0.3),
       event("measurement", 10.0, "duplicate", 0.35),
       event("measurement", 12.0, "lost_bernoulli", NAN),
       event("measurement", 13.0, "lost_burst", NAN), event("measurement", 14.0, "late", 0.0)});
  const std::vector<TraceRecord> trace = loadDelayTraceBag(path, "/proxy_meas/events");
  ASSERT_EQ(trace.size(), 5u);
  EXPECT_DOUBLE_EQ(trace[0].delay_s, 0.3);
  EXPECT_FALSE(trace[0].lost);
  EXPECT_DOUBLE_EQ(trace[1].delay_s, 0.05);
  EXPECT_TRUE(trace[2].lost);
  EXPECT_TRUE(trace[3].lost);
  EXPECT_DOUBLE_EQ(trace[4].delay_s, 0.0);

  // Through the options of delay model trace, and replayed by the emulator.
  EmulatorOptions o;
  o.sampling_period_s = 0.5;
  o.delay.model = DelayModelKind::kTrace;
  o.delay.file = path;
  o.delay.topic = "/proxy_meas/events";
  const std::vector<TraceRecord> via_options = loadDelayTrace(o.delay);
  ASSERT_EQ(via_options.size(), trace.size());
  NetworkEmulator emulator(o, via_options);
  ArrivingPacket p;
  p.t_in_s = 100.0;
  EXPECT_DOUBLE_EQ(emulator.onArrival(p).at(0).intended_delay_s, 0.3);
  EXPECT_DOUBLE_EQ(emulator.onArrival(p).at(0).intended_delay_s, 0.05);
  EXPECT_EQ(emulator.onArrival(p).at(0).decision, decision::kLostTrace);

  o.delay.model = DelayModelKind::kConstant;
  EXPECT_TRUE(loadDelayTrace(o.delay).empty());
}

TEST(DelayTraceBag, ACsvFileIsReadAsCsv) {
  const std::string path = bagPath("trace.csv");
  std::ofstream(path) << "delay_s\n0.25\n";
  DelayOptions d;
  d.model = DelayModelKind::kTrace;
  d.file = path;
  const auto trace = loadDelayTrace(d);
  ASSERT_EQ(trace.size(), 1u);
  EXPECT_DOUBLE_EQ(trace[0].delay_s, 0.25);
}

/// The ConfigError of reading @p topic from @p path.
ConfigError errorOf(const std::string& path, const std::string& topic) {
  try {
    loadDelayTraceBag(path, topic);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted " << path << " " << topic;
  return ConfigError("", "", "");
}

TEST(DelayTraceBag, BadBagsAreRefusedWithFileTopicValueAndRule) {
  ConfigError e = errorOf(bagPath("missing.bag"), "/events");
  EXPECT_EQ(e.where(), bagPath("missing.bag"));
  EXPECT_NE(e.rule().find("cannot be read as a bag"), std::string::npos);

  const std::string ok =
      writeBag("trace_topics.bag", "/events", {event("control", 1.0, "forward", 0.1)});
  e = errorOf(ok, "/nope");
  EXPECT_EQ(e.where(), ok + " topic /nope");
  EXPECT_NE(e.rule().find("/events"), std::string::npos) << e.what();
  EXPECT_NE(e.rule().find("/other/proxy_events"), std::string::npos) << e.what();

  const std::string wrong_type = bagPath("trace_type.bag");
  {
    rosbag::Bag bag(wrong_type, rosbag::bagmode::Write);
    std_msgs::String text;
    text.data = "0.1";
    bag.write("/events", ros::Time(1.0), text);
  }
  e = errorOf(wrong_type, "/events");
  EXPECT_EQ(e.where(), wrong_type + " topic /events message 0");
  EXPECT_EQ(e.value(), "std_msgs/String");

  const std::string mixed =
      writeBag("trace_mixed.bag", "/events",
               {event("control", 1.0, "forward", 0.1), event("measurement", 2.0, "forward", 0.1)});
  e = errorOf(mixed, "/events");
  EXPECT_EQ(e.where(), mixed + " topic /events message 1");
  EXPECT_NE(e.rule().find("one stream"), std::string::npos);

  const std::string nan_delay =
      writeBag("trace_nan.bag", "/events",
               {event("control", 1.0, "forward", 0.1), event("control", 2.0, "forward", NAN)});
  e = errorOf(nan_delay, "/events");
  EXPECT_EQ(e.where(), nan_delay + " topic /events message 1 intended_delay_s");
  EXPECT_EQ(e.value(), "nan");

  const std::string only_copies =
      writeBag("trace_copies.bag", "/events", {event("control", 1.0, "duplicate", 0.1)});
  e = errorOf(only_copies, "/events");
  EXPECT_NE(e.rule().find("at least one packet"), std::string::npos);
}

}  // namespace
}  // namespace ncs
