// The layout check run before roscpp deserializes a loop message (finding F1): exact on valid
// messages of every type, refuses oversized, wrapped, truncated and padded length prefixes, and
// whatever it passes deserializes without overrun.
#include <gtest/gtest.h>

#include <random>

#include "ncs_compensation/AppliedControl.h"
#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/Counters.h"
#include "ncs_compensation/Measurement.h"
#include "ncs_compensation/PacketReceipt.h"
#include "ncs_compensation/ProxyEvent.h"
#include "ncs_compensation/ros/transport/serialized_layout.h"

namespace ncs {
namespace {

template <class M>
std::vector<uint8_t> bytesOf(const M& msg) {
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> bytes(n);
  ros::serialization::OStream stream(bytes.data(), n);
  ros::serialization::serialize(stream, msg);
  return bytes;
}

template <class M>
bool fits(const std::vector<uint8_t>& b) {
  return serializedLayoutFits<M>(b.data(), static_cast<uint32_t>(b.size()));
}

void setU32(std::vector<uint8_t>* b, size_t at, uint32_t v) {
  std::memcpy(b->data() + at, &v, 4);
}

ncs_compensation::ControlPacket controlPacket() {
  ncs_compensation::ControlPacket c;
  c.header.frame_id = "frame";
  c.inputs = 1;
  c.horizon = 3;
  c.u = {1.0, 2.0, 3.0, 4.0};
  return c;
}

TEST(SerializedLayout, EveryLoopMessageFitsExactly) {
  ncs_compensation::Measurement m;
  m.x = {1.0, 2.0};
  m.u_prev = {0.5};
  EXPECT_TRUE(fits<ncs_compensation::Measurement>(bytesOf(m)));
  EXPECT_TRUE(fits<ncs_compensation::ControlPacket>(bytesOf(controlPacket())));
  ncs_compensation::AppliedControl a;
  a.u = {0.25};
  EXPECT_TRUE(fits<ncs_compensation::AppliedControl>(bytesOf(a)));
  ncs_compensation::ProxyEvent e;
  e.stream = "control";
  e.decision = "forward";
  EXPECT_TRUE(fits<ncs_compensation::ProxyEvent>(bytesOf(e)));
  ncs_compensation::Counters c;
  c.node = "/compensated/actuator";
  c.names = {"accepted", "dropped_older"};
  c.values = {3, 4};
  EXPECT_TRUE(fits<ncs_compensation::Counters>(bytesOf(c)));
  ncs_compensation::PacketReceipt r;
  r.stream = "control";
  r.verdict = "accepted";
  EXPECT_TRUE(fits<ncs_compensation::PacketReceipt>(bytesOf(r)));
  EXPECT_TRUE(fits<ncs_compensation::Measurement>(
      bytesOf(ncs_compensation::Measurement())));  // empty arrays
}

TEST(SerializedLayout, OversizedAndWrappingLengthPrefixesAreRefused) {
  const std::vector<uint8_t> good = bytesOf(controlPacket());
  const size_t u_at = good.size() - 4 - 4 * sizeof(double);  // u is the last field
  for (uint32_t claim :
       {0xFFFFFFFFu, 0x80000000u, 0x20000001u, 5u}) {  // 2^29+1 doubles wrap 32 bits
    std::vector<uint8_t> b = good;
    setU32(&b, u_at, claim);
    EXPECT_FALSE(fits<ncs_compensation::ControlPacket>(b)) << claim;
  }
  std::vector<uint8_t> frame = good;
  setU32(&frame, 12, 0xFFFFFFF0u);  // header.frame_id's length
  EXPECT_FALSE(fits<ncs_compensation::ControlPacket>(frame));
  ncs_compensation::Counters c;
  c.names = {"a"};
  c.values = {1};
  std::vector<uint8_t> cb = bytesOf(c);
  setU32(&cb, 4 + 8 + 4 + 4 + 0 + 8,
         0xFFFFFFFFu);  // seq, stamp, frame_id "", node "", session, names
  EXPECT_FALSE(fits<ncs_compensation::Counters>(cb)) << "string[] claiming 2^32 strings";
}

TEST(SerializedLayout, TruncatedOrPaddedBytesAreRefused) {
  const std::vector<uint8_t> good = bytesOf(controlPacket());
  for (size_t n = 0; n < good.size(); ++n) {
    const std::vector<uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_FALSE(fits<ncs_compensation::ControlPacket>(cut)) << n << " bytes";
  }
  std::vector<uint8_t> padded = good;
  padded.push_back(0);
  EXPECT_FALSE(fits<ncs_compensation::ControlPacket>(padded));
}

TEST(SerializedLayout, WhatPassesDeserializesWithinItsBytes) {
  ncs_compensation::Measurement m;
  m.header.frame_id = "f";
  m.x = {1.0, 2.0};
  m.u_prev = {0.5};
  const std::vector<uint8_t> good = bytesOf(m);
  std::mt19937 rng(1);
  size_t passed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> b = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e)
      b[rng() % b.size()] = static_cast<uint8_t>(rng() % 8 == 0 ? 0xFF : rng() % 4);
    if (rng() % 3 == 0) b.resize(rng() % (b.size() + 8), 0);
    if (!fits<ncs_compensation::Measurement>(b)) continue;
    ++passed;
    ncs_compensation::Measurement out;
    ros::serialization::IStream stream(b.data(), static_cast<uint32_t>(b.size()));
    EXPECT_NO_THROW(ros::serialization::deserialize(stream, out));
    EXPECT_EQ(stream.getLength(), 0u) << "the message ends at the last byte";
    EXPECT_LE((out.x.size() + out.u_prev.size()) * sizeof(double), b.size());
  }
  EXPECT_GT(passed, 100u) << "the mutations must also produce valid layouts";
}

}  // namespace
}  // namespace ncs
