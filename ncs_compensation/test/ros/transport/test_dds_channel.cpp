// The DDS channel's options and both delivery modes (waitset, listener): a sample written on a
// topic of this process reaches the reader's callback, through Cyclone's in-process delivery.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <string>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/transport/dds_channel.h"
#include "ncs_compensation/ros/transport/loop_channel.h"

namespace ncs {
namespace {

ChannelOptions parse(const std::string& yaml) {
  return parseChannelOptions(YamlReader::fromString(yaml, "test.yaml"));
}

TEST(DdsChannelOptions, DeliveryDefaultsToWaitsetAndAcceptsListener) {
  EXPECT_EQ(parse("transport: dds").dds.delivery, DdsDelivery::kWaitset);
  EXPECT_EQ(parse("{transport: dds, dds: {delivery: waitset}}").dds.delivery,
            DdsDelivery::kWaitset);
  EXPECT_EQ(parse("{transport: dds, dds: {delivery: listener}}").dds.delivery,
            DdsDelivery::kListener);
}

TEST(DdsChannelOptions, UnknownDeliveryIsRefusedNamingTheKey) {
  try {
    parse("{transport: dds, dds: {delivery: polling}}");
    FAIL() << "delivery: polling was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("delivery"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("polling"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("waitset or listener"), std::string::npos) << e.what();
  }
}

class DdsRoundTrip : public ::testing::TestWithParam<DdsDelivery> {};

TEST_P(DdsRoundTrip, WrittenSampleReachesTheCallback) {
  // The repository's unicast configuration: this machine's loopback has no multicast.
  setenv("CYCLONEDDS_URI", "file://" NCS_CONFIG_DIR "/../../launch_scripts/cyclonedds/unicast.xml",
         1);
  DdsOptions o;
  o.delivery = GetParam();
  const std::string topic = "ncs_test/dds_channel_" + std::to_string(getpid()) + "_" +
                            std::to_string(static_cast<int>(GetParam()));
  std::mutex m;
  std::condition_variable cv;
  int64_t got = -1;
  DdsReader<ncs_compensation::ControlPacket> reader(
      topic, o, [&](const boost::shared_ptr<const ncs_compensation::ControlPacket>& p) {
        std::lock_guard<std::mutex> lock(m);
        got = p->source_k;
        cv.notify_all();
      });
  DdsWriter<ncs_compensation::ControlPacket> writer(topic, o);
  ncs_compensation::ControlPacket msg;
  msg.source_k = 42;
  msg.u = {1.0, 2.0};
  std::unique_lock<std::mutex> lock(m);
  // Best effort: write until the reader has matched and received one (at most 5 s).
  for (int i = 0; i < 500 && got < 0; ++i) {
    lock.unlock();
    writer.write(msg);
    lock.lock();
    cv.wait_for(lock, std::chrono::milliseconds(10), [&] { return got >= 0; });
  }
  EXPECT_EQ(got, 42);
  EXPECT_EQ(writer.writeFailures(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Delivery, DdsRoundTrip,
                         ::testing::Values(DdsDelivery::kWaitset, DdsDelivery::kListener));

}  // namespace
}  // namespace ncs
