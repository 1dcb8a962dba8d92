// libFuzzer harness: serialized ControlPacket bytes -> the subscriptions' layout check
// (serialized_layout.h, finding F1) -> ros deserialization -> fromMsg ->
// ActuatorBuffer::accept/apply. Bytes the layout check refuses are what every loop subscription
// drops (counted); bytes it passes must deserialize without overrun, and then be accepted only when
// well formed.
#include <ros/serialization.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "ncs_compensation/ControlPacket.h"
#include "ncs_compensation/loop/actuator_buffer.h"
#include "ncs_compensation/ros/convert/msg_conversions.h"
#include "ncs_compensation/ros/transport/serialized_layout.h"

namespace {
constexpr int kInputs = 1;
constexpr int kHorizon = 3;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The first 8 bytes choose the current sample index, the rest is the message.
  if (size < 8) return 0;
  int64_t current_k = 0;
  for (int i = 0; i < 8; ++i) current_k = (current_k << 8) | data[i];
  ncs_compensation::ControlPacket msg;
  // roscpp's vector deserializer resizes to the uint32 length prefix before it checks that the
  // bytes are there (F1): the subscriptions check the layout first, exactly as here.
  const uint32_t length = static_cast<uint32_t>(size - 8);
  if (!ncs::serializedLayoutFits<ncs_compensation::ControlPacket>(data + 8, length)) return 0;
  try {
    ros::serialization::IStream stream(const_cast<uint8_t*>(data + 8), length);
    ros::serialization::deserialize(stream, msg);
    if (stream.getLength() != 0) abort();  // the check passed a message with bytes left over
  } catch (const ros::serialization::StreamOverrunException&) {
    abort();  // the check passed bytes that do not hold the message
  }
  if (msg.u.size() * sizeof(double) > length) abort();
  ncs::ActuatorBuffer buffer(kInputs, kHorizon, ncs::ActuatorMode::kCompensated);
  const ncs::ControlPacket packet = ncs::fromMsg(msg, kInputs, kHorizon);
  const ncs::AcceptResult result = buffer.accept(packet, current_k);
  if (result.accepted) {
    if (packet.u.rows() != kInputs || packet.u.cols() != kHorizon + 1 || !packet.u.allFinite())
      abort();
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
