// libFuzzer harness: serialized ControlPacket bytes -> ros deserialization -> fromMsg ->
// ActuatorBuffer::accept/apply. Bytes that do not deserialize are what the TCPROS layer
// refuses; everything that does must be accepted only when well formed.
#include <ros/serialization.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/actuator_buffer.h"
#include "ncs_compensation/ros/msg_conversions.h"

namespace {
constexpr int kInputs = 1;
constexpr int kHorizon = 3;

uint32_t readU32(const uint8_t* p) { return p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24; }

// True when the u[] length prefix of the serialized ControlPacket fits in the bytes left:
// header (seq 4, stamp 8, frame_id 4+n), 3 uint64 + int64, 2 time, 2 uint32, then u's length.
bool arrayFits(const uint8_t* p, size_t size) {
  if (size < 16) return true;  // the deserializer refuses it
  const size_t u_at = 16 + static_cast<size_t>(readU32(p + 12)) + 32 + 16 + 8;
  if (u_at + 4 > size) return true;
  return static_cast<uint64_t>(readU32(p + u_at)) * sizeof(double) <= size - u_at - 4;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The first 8 bytes choose the current sample index, the rest is the message.
  if (size < 8) return 0;
  int64_t current_k = 0;
  for (int i = 0; i < 8; ++i) current_k = (current_k << 8) | data[i];
  ncs_compensation::ControlPacket msg;
  // roscpp's vector deserializer resizes to the uint32 length prefix before it checks that the
  // bytes are there: 100 bytes declaring 2^32 doubles allocate 32 GiB (finding F1 in README
  // "Reliability", open: it is roscpp's, before any node code runs). Skip such inputs here so the
  // fuzzer explores the validator behind it.
  if (!arrayFits(data + 8, size - 8)) return 0;
  try {
    ros::serialization::IStream stream(const_cast<uint8_t*>(data + 8), static_cast<uint32_t>(size - 8));
    ros::serialization::deserialize(stream, msg);
  } catch (const ros::serialization::StreamOverrunException&) {
    return 0;
  }
  ncs::ActuatorBuffer buffer(kInputs, kHorizon, ncs::ActuatorMode::kCompensated);
  const ncs::ControlPacket packet = ncs::fromMsg(msg, kInputs, kHorizon);
  const ncs::AcceptResult result = buffer.accept(packet, current_k);
  if (result.accepted) {
    if (packet.u.rows() != kInputs || packet.u.cols() != kHorizon + 1 || !packet.u.allFinite()) abort();
    if (packet.source_k > current_k) abort();
  } else if (buffer.counters().droppedTotal() != 1) {
    abort();  // every refusal is counted once
  }
  if (current_k < INT64_MAX) {
    const ncs::AppliedControl applied = buffer.apply(current_k);
    if (applied.u.size() == kInputs && !applied.u.allFinite()) abort();
  }
  return 0;
}
